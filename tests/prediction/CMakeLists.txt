tsp_add_test(prediction_test
  SOURCES predictor_test.cpp predictors_test.cpp
  LIBS tsp::prediction tsp::filter tsp::simulate)
