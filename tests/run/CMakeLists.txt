tsp_add_test(run_test
  SOURCES config_toml_test.cpp run_folder_test.cpp
  LIBS tsp::run)
