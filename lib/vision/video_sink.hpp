#pragma once
// A video file written frame by frame through OpenCV's FFmpeg backend, in
// a codec chosen for what reads it back: lossless for round trips, Motion
// JPEG or MPEG-4 as cameras give.
//
//   VideoSink video("out.avi", 25.0, {640, 480}, VideoCodec::ffv1);  // throws OutputError
//   video.write(frame);                                              // BGR, that size
//   video.close();                                                   // before renaming it
//
// The common mistake is a frame of another size than the sink's: OpenCV
// drops it without a word.

#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

namespace tsp::vision {

/// How a VideoSink encodes, through OpenCV's FFmpeg backend.
enum class VideoCodec {
  ffv1,   ///< lossless (.avi, .mkv): round trips see the detector's error alone
  mjpg,   ///< Motion JPEG at full quality: every frame a key frame
  mpeg4,  ///< MPEG-4 part 2 ('mp4v'): lossy, as cameras and transcoders give
};

/// A video file written frame by frame. Throws OutputError naming the file
/// when it cannot be written in that codec.
class VideoSink {
 public:
  VideoSink(const std::filesystem::path& path, double fps, cv::Size size,
            VideoCodec codec = VideoCodec::ffv1);
  /// `lossless`: FFV1, or MJPG when this FFmpeg has no FFV1; else MJPG.
  VideoSink(const std::filesystem::path& path, double fps, cv::Size size, bool lossless);
  void write(const cv::Mat& frame);
  void close() { writer_.release(); }

 private:
  bool open(VideoCodec codec, double fps, cv::Size size);
  cv::VideoWriter writer_;
  std::filesystem::path path_;
};

}  // namespace tsp::vision
