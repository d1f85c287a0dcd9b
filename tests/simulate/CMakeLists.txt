tsp_add_test(simulate_test
  SOURCES simulate_test.cpp camera_flight_test.cpp
  LIBS tsp::simulate tsp::io)
# The end-to-end tests run the tool.
add_dependencies(simulate_test tsp-simulate)
tsp_add_test(simulate_video_test
  SOURCES video_test.cpp
  LIBS tsp::simulate_video)
