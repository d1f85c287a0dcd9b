tsp_add_test(pipeline_test
  SOURCES filter_run_test.cpp smooth_run_test.cpp properties_test.cpp
  LIBS tsp::pipeline tsp::run tsp::simulate)

# Ten million rows: labelled so that a slow build (the sanitizers) can skip it.
tsp_add_test(large_run_test SOURCES large_run_test.cpp LIBS tsp::pipeline LABELS large)
