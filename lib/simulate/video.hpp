#pragma once
// The video of a simulated flight (tsp-simulate --video): a sphere flying
// the scenario's true path at a fixed height, seen by a camera that stands
// still or flies (CameraFlight), frame k at t = k / rate, written with the
// camera's calibration (OpenCV YAML) and, for a moving camera, the own
// UAV's pose log (t,pe,pn,pu,qw,qx,qy,qz), which tsp-ingest reads back.
//
//   VideoOptions video{.path = "flight.avi", .codec = vision::VideoCodec::mjpg};
//   video.camera.motion = CameraMotion::Orbit;
//   OutputSet out = OutputSet::in_existing_folders();
//   write_video(scenario, video, out);   // flight.avi, flight.yaml, flight.pose.csv
//   out.commit();                        // appear together or not at all
//
// Apart from the pinhole's principal point (at the image centre) the camera
// is the one in the calibration file, distortion included, so a round trip
// through tsp-ingest sees the detector's error and not the model's.
// Common mistake: a lossy codec (mjpg, mpeg4) for a test of the detector's
// accuracy; ffv1 is lossless.
//
// This is the one part of lib/simulate that links OpenCV (through
// lib/vision), as its own target, so that the logs alone do not need it.

#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "io/atomic_output.hpp"
#include "simulate/camera_flight.hpp"
#include "simulate/scenario.hpp"
#include "vision/render.hpp"

namespace tsp::sim {

/// What the sphere is seen against: a flat sky, or the clutter of
/// vision::Backdrop (trees, a lattice tower with lamps, clouds, the
/// camera's text and reticle).
enum class Background { Sky, Clutter };
/// "sky", "clutter"; parse_background throws ConfigError naming --background.
std::string_view background_name(Background b);
Background parse_background(std::string_view name);

struct VideoOptions {
  std::filesystem::path path;         ///< the video (.avi, .mkv)
  std::filesystem::path calibration;  ///< its calibration YAML; empty: the video's name .yaml
  int width = 640, height = 480;      ///< [px], 16..8192 each
  double focal = 600.0;               ///< [px]; the principal point is the image centre
  std::vector<double> distortion{-0.05, 0.01, 0.0, 0.0, 0.0};  ///< k1,k2,p1,p2,k3 (OpenCV's)
  vision::VideoCodec codec = vision::VideoCodec::ffv1;
  CameraFlight camera;          ///< the own UAV carrying the camera
  double target_height = 10.0;  ///< the sphere flies at up = this [m]
  double target_radius = 0.5;   ///< [m]
  Background background = Background::Sky;
  /// Also write the target's box in each frame beside the video
  /// (truth_boxes_path()), as the Anti-UAV clips' truth has it.
  bool truth_boxes = false;

  /// Empty when valid, else what is wrong, naming the option (video-size,
  /// focal, target-radius, distortion, camera-speed, camera-radius).
  std::string problem() const;
  /// The calibration file: `calibration`, or the video's name .yaml.
  std::filesystem::path calibration_path() const;
  /// A moving camera's pose log: the video's name .pose.csv.
  std::filesystem::path pose_log_path() const;
  /// The truth boxes: the video's name .truth_boxes.txt, a line a frame,
  /// `x y w h` [px] tab-separated: the box of the pixels the sphere covers,
  /// its top-left corner at x, y in tsp's pixel convention (the centre of the
  /// top-left pixel at 0,0, so its corner at -0.5,-0.5); 0 0 0 0 where it is
  /// not in view.
  std::filesystem::path truth_boxes_path() const;
};

/// The codecs by their --codec names: ffv1, mjpg, mpeg4.
const std::map<std::string, vision::VideoCodec>& video_codecs();

/// Renders the video of `s` into `out` (reserved under its own path) with
/// its calibration and, for a moving camera, its pose log; they appear at
/// out.commit(). Every name is claimed before the first frame, so that a
/// clash with an input or another output does not wait for the render.
/// The pose log has one row past the last frame, so that it covers the
/// video whatever the rounding of the container's last time. Throws
/// ConfigError for options with a problem(), OutputError naming the video
/// when FFmpeg cannot write it in that codec with that extension.
void write_video(const Scenario& s, const VideoOptions& o, OutputSet& out);

}  // namespace tsp::sim
