#pragma once
// From a pixel to a place: the camera's calibration (OpenCV's own format),
// its pose in the world, the ray through the pixel and where the target is
// along it: on a horizontal plane of known height, or at the range its known
// size gives.
//
//   const CameraModel cam = read_calibration("calib.yaml");   // K, distortion, size
//   CameraPose pose{{0, 0, 1.5}, 90, 10, 0};                  // ENU m; yaw, pitch, roll deg
//   if (auto fix = place_on_plane(cam, pose, 30.0, {u, v}, {.pixel = 0.5}))
//     log(fix->p, fix->R());                                   // pe,pn,pu; r_ee,r_en,r_nn
//
// World: east-north-up metres. Camera body: forward, left, up; yaw turns
// the optical axis counter-clockwise from east, pitch raises it, roll turns
// the image about it. Pixels: OpenCV's (u right, v down).

#include <Eigen/Core>
#include <filesystem>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace tsp::vision {

struct CameraModel {
  cv::Matx33d K = cv::Matx33d::eye();  ///< camera_matrix
  std::vector<double> distortion;      ///< distortion_coefficients (OpenCV's order)
  cv::Size size;                       ///< image_width, image_height
};

/// Reads a calibration as OpenCV writes it (YAML, JSON or XML) or as ROS's
/// camera_info YAML: camera_matrix, distortion_coefficients, image_width,
/// image_height. Throws InputError naming the file, the line and column
/// where known, and the missing or bad field.
CameraModel read_calibration(const std::filesystem::path& path);

/// `cam` as YAML text in the same format (for tsp-simulate's videos).
std::string calibration_yaml(const CameraModel& cam);

/// Rotation from a forward-left-up frame turned by yaw (about up,
/// counter-clockwise from east), pitch (nose up) and roll (about forward,
/// right side down), applied in that order (ZYX), to the frame it turned
/// from. The one convention for --camera-pose, the pose log's
/// roll,pitch,yaw and the camera mount.
Eigen::Matrix3d yaw_pitch_roll(double yaw_deg, double pitch_deg, double roll_deg);

/// Columns: the camera's x (right), y (down), z (forward) in its own
/// forward-left-up frame.
Eigen::Matrix3d camera_axes_in_forward_left_up();

struct CameraPose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< [m] ENU
  double yaw_deg = 0.0, pitch_deg = 0.0, roll_deg = 0.0;
  /// A moving camera's rotation camera to world for this frame (from the
  /// pose log and the mount); when set the angles are not used.
  std::optional<Eigen::Matrix3d> rotation = std::nullopt;
  /// Rotation from camera (x right, y down, z forward) to world (ENU).
  Eigen::Matrix3d R_w_c() const;
};

/// The pixel where world point `p_w` is seen, with distortion; nothing when
/// it is behind the camera.
std::optional<Eigen::Vector2d> project(const CameraModel& cam, const CameraPose& pose,
                                       const Eigen::Vector3d& p_w);

/// The unit ray through pixel `uv` in the world frame (distortion removed).
Eigen::Vector3d ray(const CameraModel& cam, const CameraPose& pose, const Eigen::Vector2d& uv);

/// One-sigma uncertainties of what places the target, each independent;
/// a placement's covariance is J diag(sigma^2) J^T with J the Jacobian of
/// the whole chain (undistortion, rotation, intersection or range) by
/// central differences.
struct PlacementNoise {
  double pixel = 0.5;         ///< the detected centre, per axis [px]
  double size = 0.5;          ///< the apparent size (placing by size) [px]
  double attitude_deg = 0.0;  ///< the camera's attitude, about each world axis [deg]
  double position = 0.0;      ///< the camera's position, per axis [m]
  double height = 0.0;        ///< the plane's height (placing on a plane) [m]
};

/// Where the target is placed, with its covariance.
struct Fix {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  ///< the target's centre [pe, pn, pu] [m]
  Eigen::Matrix3d P = Eigen::Matrix3d::Zero();  ///< its covariance [m^2]
  double range = 0.0;                           ///< camera to the centre [m]
  /// The horizontal block, what the measurement log carries as r_ee,r_en,r_nn.
  Mat2 R() const { return P.topLeftCorner<2, 2>(); }
};

/// Where the ray through `uv` meets the plane up = `height`, with the
/// covariance from `noise`. Nothing when the ray does not reach the plane
/// (parallel, or the plane behind the camera).
std::optional<Fix> place_on_plane(const CameraModel& cam, const CameraPose& pose, double height,
                                  const Eigen::Vector2d& uv, const PlacementNoise& noise);

/// Where a target of diameter `target_size` [m] is when it is seen centred
/// at `uv` and `size_px` across: on the ray through `uv`, at the range where
/// its angular radius a = atan(size_px / (2 f)), f the focal length the
/// undistorted image has at `uv` (1 / sqrt of the solid angle of a pixel
/// there), is asin(target_size / 2 / range). Exact on the optical axis of a
/// pinhole camera, first order in a elsewhere. The covariance comes from
/// `noise`. Nothing for a size that is not positive.
std::optional<Fix> place_by_size(const CameraModel& cam, const CameraPose& pose, double target_size,
                                 const Eigen::Vector2d& uv, double size_px,
                                 const PlacementNoise& noise);

}  // namespace tsp::vision
