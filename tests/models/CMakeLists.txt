tsp_add_test(models_test
  SOURCES motion_model_test.cpp circle_fit_test.cpp
  LIBS tsp::models Ceres::ceres)
