# The overlay video of tsp-ingest, downstream of the filter: the frames
# with their detections and a tsp-filter run (read with lib/run) drawn on.
add_library(tsp_overlay overlay.cpp)
target_link_libraries(tsp_overlay PUBLIC tsp::vision tsp::run PRIVATE tsp_warnings)
add_library(tsp::overlay ALIAS tsp_overlay)
