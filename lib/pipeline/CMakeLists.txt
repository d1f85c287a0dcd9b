# A whole filter run, as tsp-filter does it: filter, predictor, output text.
add_library(tsp_pipeline filter_run.cpp)
target_link_libraries(tsp_pipeline PUBLIC tsp::core tsp::filter
                                   PRIVATE tsp::prediction tsp::io tsp_warnings)
add_library(tsp::pipeline ALIAS tsp_pipeline)
