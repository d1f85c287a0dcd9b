tsp_add_test(pipeline_test
  SOURCES filter_run_test.cpp smooth_run_test.cpp properties_test.cpp
  LIBS tsp::pipeline tsp::run tsp::simulate)

# Ten million rows: labelled so that a slow build (the sanitizers) can skip it.
add_executable(large_run_test large_run_test.cpp)
target_link_libraries(large_run_test PRIVATE tsp::pipeline GTest::gtest_main tsp_warnings)
gtest_discover_tests(large_run_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS large TIMEOUT 900)
