tsp_add_test(pipeline_test
  SOURCES filter_run_test.cpp smooth_run_test.cpp
  LIBS tsp::pipeline tsp::run tsp::simulate)
