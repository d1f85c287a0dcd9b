#pragma once
// The third stage of tsp-ingest: each sighting placed through the camera
// into a row of the measurement log (measurements.csv, the position log
// tsp-filter reads): on a plane of known height, or at the range the
// target's known size gives, with the covariance of the placement.
//
//   const PlacementNoise noise = placement_noise(projection, estimated, "clip.avi");
//   CsvWriter csv;
//   csv.header(measurement_columns(projection.by_size()));
//   for (const Sighting& s : sightings)
//     write_measurement_row(csv, s.t, place(projection, s, noise).fix, projection.by_size());
//
// A moving camera takes its pose from the own UAV's pose log at each
// frame's time. The common mistake is a pose log that does not cover the
// whole video: refused (check_pose_log_covers), never extrapolated.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "io/csv_writer.hpp"
#include "vision/camera.hpp"
#include "vision/detection_noise.hpp"
#include "vision/pose_log.hpp"
#include "vision/sightings.hpp"

namespace tsp::vision {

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
  /// Take the centre's and the size's noise from the data (the
  /// DetectionNoise estimated) instead of noise.pixel and noise.size.
  bool auto_pixel = false, auto_size = false;
  bool by_size() const { return target_size.has_value(); }
};

/// The camera at time `t`: the fixed pose, or the pose log's then composed
/// with the mount (nothing outside the log).
std::optional<CameraPose> camera_at(const Projection& projection, double t);

/// Throws InputError naming the pose log when it does not cover the frame
/// times t_first..t_last (increasing, so the ends decide); nothing to check
/// for a fixed camera.
void check_pose_log_covers(const Projection& projection, double t_first, double t_last);

/// The covariance's detection noise: as given, or (auto) the estimate, kept
/// above 0.01 px. Throws InputError naming `video` when an auto noise has no
/// estimate (too few consecutive detections).
PlacementNoise placement_noise(const Projection& projection, const DetectionNoise& estimated,
                               const std::string& video);

/// Where one sighting puts the target.
struct Placement {
  std::optional<Fix> fix;  ///< nothing: a gap row
  bool seen = false;       ///< a detection with a camera pose: placed, or not placed
  bool clipped = false;    ///< by size: at the frame's edge or a mask (not placed)
};

/// Places `s`: nothing without a detection or a camera pose, for a ray that
/// misses the plane, or by size for a clipped detection (a size cut short
/// would place it too far).
Placement place(const Projection& projection, const Sighting& s, const PlacementNoise& noise);

/// Counts of the placements of a video.
struct PlacementStats {
  std::size_t placed = 0, not_placed = 0;  ///< detections placed / not (missed the plane, clipped)
  std::size_t clipped = 0;                 ///< by size: detections at the frame's edge or a mask
  std::vector<double> ranges;              ///< camera to each placed target [m]
  void add(const Placement& p);
  /// The median of `ranges` [m]; 0 when none was placed.
  double median_range() const;
};

/// The header of measurements.csv: t,pe,pn then, placed by size, pu, then
/// r_ee,r_en,r_nn.
const char* measurement_columns(bool by_size);

/// Appends the row of time `t` to `w`: the position with 4 decimals and the
/// horizontal covariance exactly, or a gap row (empty cells) without a fix.
void write_measurement_row(CsvWriter& w, double t, const std::optional<Fix>& fix, bool by_size);

}  // namespace tsp::vision
