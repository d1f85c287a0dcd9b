tsp_add_test(vision_test
  SOURCES detection_test.cpp clutter_test.cpp camera_test.cpp ingest_test.cpp pose_test.cpp
          external_detections_test.cpp
  LIBS tsp::vision tsp::io)
