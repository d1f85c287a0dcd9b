# Synthetic logs (tsp-simulate) and the flight of the camera that films
# them: no OpenCV here.
add_library(tsp_simulate scenario.cpp camera_flight.cpp)
target_link_libraries(tsp_simulate PUBLIC tsp::core PRIVATE tsp::io tsp_warnings)
add_library(tsp::simulate ALIAS tsp_simulate)

# The video of a simulated flight (tsp-simulate --video): rendering and the
# video file, so OpenCV through lib/vision, in a target of its own.
add_library(tsp_simulate_video video.cpp)
target_link_libraries(tsp_simulate_video PUBLIC tsp::simulate tsp::vision tsp::io
                                         PRIVATE tsp_warnings)
add_library(tsp::simulate_video ALIAS tsp_simulate_video)
