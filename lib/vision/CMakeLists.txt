# Video front end of tsp-ingest: detection in frames, the camera model, the
# synthetic renderer and the video writer. Its headers take cv::Mat, so
# OpenCV is public (lib/overlay, above it, draws with it).
add_library(tsp_vision detection.cpp camera.cpp ingest.cpp pose_log.cpp video_sink.cpp render.cpp)
target_include_directories(tsp_vision SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(tsp_vision PUBLIC tsp::core opencv_core opencv_imgproc opencv_videoio
                                        opencv_calib3d opencv_video
                             PRIVATE tsp::io tsp_warnings)
add_library(tsp::vision ALIAS tsp_vision)
