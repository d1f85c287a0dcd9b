# Header-only templates over the scalar; an interface target for the deps.
add_library(tsp_prediction INTERFACE)
target_link_libraries(tsp_prediction INTERFACE tsp::core tsp::models tsp::filter)
add_library(tsp::prediction ALIAS tsp_prediction)
