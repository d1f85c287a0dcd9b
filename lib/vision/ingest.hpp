#pragma once
// One tsp-ingest run: read a video frame by frame, detect the target in
// each, time the frames, and write the detections (and, with a camera
// model and pose, the positions on a plane) as CSV text.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vision/camera.hpp"
#include "vision/detection.hpp"
#include "vision/pose_log.hpp"

namespace tsp::vision {

/// Where frame times come from: a per-frame timestamp file, frame k at
/// start + k / fps, or the container's timestamps (in that order of
/// precedence); any of them plus `offset` (video clock to log clock).
struct FrameTiming {
  std::vector<double> times;  ///< non-empty: time of frame k is times[k] (read_frame_times)
  std::string times_file;     ///< where `times` came from (for messages)
  double fps = 0.0;           ///< > 0: times from the frame index; 0: from the container
  double start = 0.0;         ///< [s] time of frame 0 with fps
  double offset = 0.0;        ///< [s] added to every frame time
};

/// A timestamp file: one time in seconds per line, frame 0 first; blank
/// lines and lines starting with '#' skipped. Throws InputError with the
/// line for a malformed, non-finite or non-increasing time.
std::vector<double> read_frame_times(const std::filesystem::path& path);

/// A camera placing the target on the plane up = plane_height: fixed at
/// `pose`, or, with `pose_log`, moving with the own UAV (`pose_log`
/// interpolated to each frame's time, then `mount`).
struct PlaneProjection {
  CameraModel camera;
  CameraPose pose;
  std::optional<PoseLog> pose_log;
  CameraMount mount;
  double plane_height = 0.0;  ///< [m]
  double pixel_sigma = 0.5;   ///< detection noise per axis [px]
};

struct IngestSinks {
  std::function<void(std::string_view)> detections;    ///< detections.csv, in chunks
  std::function<void(std::string_view)> measurements;  ///< measurements.csv (with a projection)
  std::function<void(std::size_t done, std::size_t total)> progress;  ///< total 0 when unknown
  /// Each frame with its detection (nullptr in a gap), the video's frame
  /// rate (the container's, else --fps, else 25), the frame's time and,
  /// with a projection, the camera's pose then (nullptr outside the pose
  /// log), e.g. for an overlay video.
  std::function<void(const cv::Mat& frame, const Detection* detection, double fps, double t,
                     const CameraPose* pose)>
      frame;
};

struct IngestSummary {
  std::size_t frames = 0, detections = 0, gaps = 0;
  std::size_t full_searches = 0;
  std::size_t placed = 0, not_placed = 0;  ///< detections whose ray met / missed the plane
  std::size_t container_frames = 0;        ///< the count the container states (0: unknown)
  double t_first = 0.0, t_last = 0.0;
  double container_fps = 0.0;
  int width = 0, height = 0;
  std::string time_source;  ///< "container" or "fps"
  double seconds = 0.0;     ///< wall time of the read and detect loop
};

/// Runs `detector` over every frame of `video`. Throws InputError for a
/// video that cannot be opened, has no frames, stops short of the frame
/// count its container states, changes size, or whose container times do
/// not increase; when the projection's calibration size is not the frame
/// size; and when the projection's pose log does not cover every frame's
/// time.
IngestSummary ingest(const std::filesystem::path& video, Detector& detector,
                     const FrameTiming& timing, const PlaneProjection* projection,
                     const IngestSinks& sinks);

/// Frames per second of decoding alone (the reference for ingest speed).
double decode_fps(const std::filesystem::path& video, std::size_t* frames = nullptr);

}  // namespace tsp::vision
