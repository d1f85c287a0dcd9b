tsp_add_test(vision_test
  SOURCES detection_test.cpp camera_test.cpp ingest_test.cpp pose_test.cpp
  LIBS tsp::vision nlohmann_json::nlohmann_json)
# The end-to-end cases run the tools.
add_dependencies(vision_test tsp-ingest tsp-simulate tsp-filter tsp-report)
