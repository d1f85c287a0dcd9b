tsp_add_test(filter_test
  SOURCES ekf_test.cpp tracker_test.cpp settings_test.cpp
  LIBS tsp::filter tsp::simulate Ceres::ceres GTest::gmock)
