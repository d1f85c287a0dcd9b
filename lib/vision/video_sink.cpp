#include "vision/video_sink.hpp"

#include "core/error.hpp"

namespace tsp::vision {

namespace {

const char* codec_name(VideoCodec codec) {
  switch (codec) {
    case VideoCodec::ffv1:
      return "FFV1";
    case VideoCodec::mjpg:
      return "MJPG";
    case VideoCodec::mpeg4:
      return "MPEG-4";
  }
  return "?";
}

int fourcc(VideoCodec codec) {
  switch (codec) {
    case VideoCodec::ffv1:
      return cv::VideoWriter::fourcc('F', 'F', 'V', '1');
    case VideoCodec::mjpg:
      return cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
    case VideoCodec::mpeg4:
      // 'mp4v', not FFmpeg's own 'FMP4': the one tag that .avi, .mkv and .mp4
      // all take without FFmpeg falling back (OpenCV 4.6).
      return cv::VideoWriter::fourcc('m', 'p', '4', 'v');
  }
  return 0;
}

}  // namespace

VideoSink::VideoSink(const std::filesystem::path& path, double fps, cv::Size size, VideoCodec codec)
    : path_(path) {
  if (!open(codec, fps, size))
    throw OutputError(path.string() + ": cannot write a video in " + codec_name(codec) +
                      " (FFmpeg)");
}

VideoSink::VideoSink(const std::filesystem::path& path, double fps, cv::Size size, bool lossless)
    : path_(path) {
  if (!(lossless && open(VideoCodec::ffv1, fps, size)) && !open(VideoCodec::mjpg, fps, size))
    throw OutputError(path.string() + ": cannot write a video (FFmpeg)");
}

bool VideoSink::open(VideoCodec codec, double fps, cv::Size size) {
  try {
    writer_.open(path_.string(), cv::CAP_FFMPEG, fourcc(codec), fps, size);
    if (writer_.isOpened() && codec == VideoCodec::mjpg)
      writer_.set(cv::VIDEOWRITER_PROP_QUALITY, 100);
  } catch (const cv::Exception& e) {
    throw OutputError(path_.string() + ": cannot write a video: " + e.err);
  }
  return writer_.isOpened();
}

void VideoSink::write(const cv::Mat& frame) {
  writer_.write(frame);
}

}  // namespace tsp::vision
