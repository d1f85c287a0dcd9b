# A whole filter run, as tsp-filter does it: tracker, predictor, scores; its
# rows go to whoever writes them (lib/run). The smoothed track beside it.
add_library(tsp_pipeline filter_run.cpp smooth_run.cpp)
target_link_libraries(tsp_pipeline PUBLIC tsp::core tsp::filter tsp::prediction
                                   PRIVATE tsp_warnings)
add_library(tsp::pipeline ALIAS tsp_pipeline)
