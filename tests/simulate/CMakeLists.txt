tsp_add_test(simulate_test
  SOURCES simulate_test.cpp camera_flight_test.cpp
  LIBS tsp::simulate tsp::io)
tsp_add_test(simulate_video_test
  SOURCES video_test.cpp
  LIBS tsp::simulate_video)
