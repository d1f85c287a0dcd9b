#pragma once
// Synthetic video for round trips: a sphere of known radius and colour seen
// by a camera of known calibration and pose (set per frame for a moving
// camera), drawn exactly (each pixel's coverage by the sphere from its
// sub-pixel rays), so the detector's error is its own and not the drawing's.

#include <Eigen/Core>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <optional>
#include <vector>

#include "vision/camera.hpp"
#include "vision/detection.hpp"

namespace tsp::vision {

struct SphereScene {
  CameraModel camera;
  CameraPose pose;
  double radius = 0.5;                 ///< sphere radius [m]
  cv::Scalar color{40, 140, 255};      ///< BGR of the sphere (orange: bright and saturated)
  cv::Scalar background{120, 90, 60};  ///< BGR of the sky
  int supersample = 4;                 ///< rays per pixel side
};

/// Draws `scene` with the sphere centred at `centre_w` into `frame`
/// (CV_8UC3, the calibration's size). Returns the pixel where the centre
/// projects, or nothing when it is behind the camera (then the frame is
/// background only).
std::optional<Eigen::Vector2d> render_sphere(const SphereScene& scene,
                                             const Eigen::Vector3d& centre_w, cv::Mat& frame);

/// Marks `detection` on `frame` (a circle of its size and a cross at its
/// centre, with the score), or "no detection" in a gap.
void draw_detection(cv::Mat& frame, const Detection* detection);

/// A tsp-filter run read back for drawing: its filtered track (track.csv)
/// and its predicted paths (predictions.csv, long form).
struct FilteredRun {
  struct TrackPoint {
    double t = 0.0;
    std::optional<Eigen::Vector2d> p;  ///< [pe, pn] [m]; nothing on a lost row
  };
  struct Prediction {
    double t = 0.0, horizon = 0.0;  ///< made at t, for t + horizon [s]
    Eigen::Vector2d p = Eigen::Vector2d::Zero();
  };
  std::vector<TrackPoint> track;        ///< by time
  std::vector<Prediction> predictions;  ///< by time, then horizon
};

/// Reads RUN_DIR/track.csv and RUN_DIR/predictions.csv. Throws InputError
/// naming the file for a folder without them, a missing column (t,pe,pn,
/// status; t,horizon,pe,pn), a malformed number or times that go back.
FilteredRun read_filtered_run(const std::filesystem::path& dir);

/// Draws on `frame` (seen from `pose` through `cam`) the run at time `t` on
/// the plane up = `plane_height`: the filtered track over `tail` seconds up
/// to `t` as a polyline (broken at lost rows), and as dots the predicted
/// path made at the last row at or before `t` that has one (none when that
/// is older than `tail`). Points behind the camera are left out.
void draw_track(cv::Mat& frame, const CameraModel& cam, const CameraPose& pose, double plane_height,
                const FilteredRun& run, double t, double tail = 3.0);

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
