#pragma once
// Synthetic video for round trips: a sphere of known radius and colour seen
// by a camera of known calibration and pose (set per frame for a moving
// camera), drawn exactly (each pixel's coverage by the sphere from its
// sub-pixel rays), so the detector's error is its own and not the drawing's.
//
//   SphereScene scene{read_calibration("cam.yaml"), {{0, -60, 0}, 90, 9.5, 0}};
//   VideoSink video("sim.avi", 25.0, scene.camera.size);     // video_sink.hpp
//   cv::Mat frame;
//   render_sphere(scene, {x, y, 10.0}, frame);                // the pixel of the centre
//   video.write(frame);
//
// The common mistake is a supersample of 1: the edge pixels are then all or
// nothing, and the detector's sub-pixel size is measured against a staircase.

#include <Eigen/Core>
#include <filesystem>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "vision/camera.hpp"
#include "vision/video_sink.hpp"  // tsp-simulate writes what it renders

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
/// background only). `drawn`, when given, gets the box of the pixels the
/// sphere covers (empty when none).
std::optional<Eigen::Vector2d> render_sphere(const SphereScene& scene,
                                             const Eigen::Vector3d& centre_w, cv::Mat& frame,
                                             cv::Rect* drawn = nullptr);

/// The same over what `frame` already shows (a Backdrop's drawing): each
/// pixel the sphere covers is blended with the pixel that is there.
std::optional<Eigen::Vector2d> render_sphere_over(const SphereScene& scene,
                                                  const Eigen::Vector3d& centre_w, cv::Mat& frame,
                                                  cv::Rect* drawn = nullptr);

/// Clutter behind and in front of the target, for detection in clutter
/// (tsp-simulate --background clutter): a far scene drawn by each pixel's
/// viewing direction, so that it is fixed in the world and slides through
/// the image as the camera turns (a panning camera's background), and the
/// camera's own overlays, fixed in the image.
///   far:  sky brightening towards the horizon with soft clouds; ground below
///         the horizon; a tree line along it (dark, textured, its top
///         ragged); a lattice tower at azimuth `tower_azimuth_deg` with two
///         bright lamps, small warm blobs like the target
///   near: on-screen text at the top left, a clock at the bottom right that
///         changes every second, and a reticle at the image centre
///
///   Backdrop backdrop(scene.camera);
///   backdrop.draw(pose, t, frame);             // CV_8UC3, the calibration's size
///   render_sphere_over(scene, centre_w, frame);
///
/// Same camera, pose, time and seed: the same pixels.
struct BackdropSettings {
  double tower_azimuth_deg = 95.0;  ///< counter-clockwise from east (north is 90)
  double tower_height_deg = 14.0;   ///< top of the tower above the horizon
  double tree_height_deg = 5.0;     ///< mean height of the tree line above the horizon
  unsigned seed = 1;                ///< texture of the sky, trees and ground
  bool overlays = true;             ///< the text, clock and reticle
};

class Backdrop {
 public:
  explicit Backdrop(const CameraModel& camera, BackdropSettings settings = {});
  /// Draws the far scene seen from `pose` and the overlays at time `t` [s].
  void draw(const CameraPose& pose, double t, cv::Mat& frame) const;
  /// The far scene only, in the direction `d_w` (a unit vector, world ENU).
  cv::Vec3b far(const Eigen::Vector3d& d_w) const;

 private:
  CameraModel camera_;
  BackdropSettings settings_;
  std::vector<cv::Vec3f> rays_;  ///< per pixel, row by row: the unit ray in the camera frame
};

}  // namespace tsp::vision
