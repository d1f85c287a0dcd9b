tsp_add_test(tuning_test
  SOURCES replay_test.cpp tuner_test.cpp tune_report_test.cpp
  LIBS tsp::tuning tsp::pipeline tsp::simulate Ceres::ceres)
