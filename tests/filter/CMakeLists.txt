tsp_add_test(filter_test
  SOURCES ekf_test.cpp tracker_test.cpp settings_test.cpp real_data_test.cpp models_test.cpp
          model_bank_test.cpp smoother_test.cpp measurement_noise_test.cpp
          process_noise_test.cpp gate_test.cpp
  LIBS tsp::filter tsp::io tsp::simulate Ceres::ceres GTest::gmock)
