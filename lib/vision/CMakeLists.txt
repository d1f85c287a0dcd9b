# Video front end of tsp-ingest, in stages: sightings from the frames, the
# detection noise, placement into a measurement log; the camera model, a
# run's options and summary, the synthetic renderer and the video writer.
# Its headers take cv::Mat, so OpenCV is public (lib/overlay, above it,
# draws with it), and CsvWriter, the writers' type, makes tsp::io public.
add_library(tsp_vision detection.cpp contrast_detector.cpp external_detections.cpp camera.cpp
                       pose_log.cpp sightings.cpp detection_noise.cpp
                       placement.cpp ingest.cpp ingest_options.cpp ingest_summary.cpp
                       video_sink.cpp render.cpp)
target_include_directories(tsp_vision SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(tsp_vision PUBLIC tsp::core tsp::io opencv_core opencv_imgproc opencv_videoio
                                        opencv_calib3d opencv_video
                             PRIVATE nlohmann_json::nlohmann_json yaml-cpp tinyxml2::tinyxml2 tsp_warnings)
add_library(tsp::vision ALIAS tsp_vision)
