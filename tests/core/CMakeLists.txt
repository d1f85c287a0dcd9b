tsp_add_test(core_test
  SOURCES interpolation_test.cpp batch_worker_test.cpp
  LIBS tsp::core)
