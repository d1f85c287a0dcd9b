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
/// background only).
std::optional<Eigen::Vector2d> render_sphere(const SphereScene& scene,
                                             const Eigen::Vector3d& centre_w, cv::Mat& frame);

}  // namespace tsp::vision
