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
/// lines and lines starting with '#' skipped; numbers in the grammar of
/// tsp::parse_number. Throws InputError with the line for a malformed,
/// non-finite or non-increasing time.
std::vector<double> read_frame_times(const std::filesystem::path& path);

/// A camera placing the target along the ray through its detection: on the
/// plane up = plane_height, or, with a target_size, at the range its
/// apparent size gives. The camera is fixed at `pose` or, with `pose_log`,
/// moves with the own UAV (`pose_log` interpolated to each frame's time,
/// then `mount`).
struct Projection {
  CameraModel camera;
  CameraPose pose;
  std::optional<PoseLog> pose_log;
  CameraMount mount;
  double plane_height = 0.0;          ///< [m]
  std::optional<double> target_size;  ///< [m]: place by size, not on the plane
  PlacementNoise noise;               ///< what the covariance of each position comes from
  /// Take the centre's and the size's noise from the data (IngestSummary's
  /// estimates) instead of noise.pixel and noise.size.
  bool auto_pixel = false, auto_size = false;
  bool by_size() const { return target_size.has_value(); }
};

/// One frame and what ingest made of it.
struct FrameView {
  const cv::Mat& image;
  const Detection* detection;  ///< nullptr in a gap
  double fps;                  ///< the container's frame rate, else --fps, else 25
  double t;                    ///< the frame's time [s]
  const CameraPose* pose;  ///< with a projection, the camera then (nullptr outside the pose log)
};

struct IngestSinks {
  std::function<void(std::string_view)> detections;    ///< detections.csv, in chunks
  std::function<void(std::string_view)> measurements;  ///< measurements.csv (with a projection)
  std::function<void(std::size_t done, std::size_t total)> progress;  ///< total 0 when unknown
  /// Each frame as it was read, for an overlay video.
  std::function<void(const FrameView& view)> frame;
};

struct IngestSummary {
  std::size_t frames = 0, detections = 0, gaps = 0;
  std::size_t full_searches = 0;
  std::size_t placed = 0, not_placed = 0;  ///< detections placed / not (missed the plane, clipped)
  std::vector<double> ranges;              ///< camera to each placed target [m]
  std::size_t clipped = 0;  ///< by size: detections at the frame's edge or a mask, not placed
  /// The detections' own noise, estimated from the data (difference_noise
  /// of the u, v and size series); NaN with too few consecutive detections.
  double noise_u = 0.0, noise_v = 0.0, noise_size = 0.0;
  PlacementNoise noise_used;         ///< with a projection: what the covariance used
  std::size_t container_frames = 0;  ///< the count the container states (0: unknown)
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
/// time. With a projection it writes the measurement log: t,pe,pn then,
/// placed by size, pu, then r_ee,r_en,r_nn.
IngestSummary ingest(const std::filesystem::path& video, Detector& detector,
                     const FrameTiming& timing, const Projection* projection,
                     const IngestSinks& sinks);

/// The standard deviation of the white noise on a smooth series `x` (NaN
/// marks a gap), from its fourth differences over five consecutive values:
/// they cancel any cubic, so slow motion drops out, and of noise sigma they
/// have variance 70 sigma^2. Robust: 1.4826 median |d4| / sqrt(70), so a
/// few jumps (a wrong detection) do not count. NaN with fewer than 10.
double difference_noise(const std::vector<double>& x);

/// Frames per second of decoding alone (the reference for ingest speed).
double decode_fps(const std::filesystem::path& video, std::size_t* frames = nullptr);

}  // namespace tsp::vision
