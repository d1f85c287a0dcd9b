#pragma once
// A moving camera: the own-UAV pose log (position and attitude over time),
// interpolated to each frame's time, and the camera's mounting on the body.
//
//   const PoseLog log = read_pose_log("own.csv");
//   if (auto body = interpolate(log, t))                        // nothing outside the log
//     place_on_plane(cam, camera_pose(*body, mount), h, uv, noise);
//
// The log: CSV with a header; t [s]; position pe,pn,pu (or x,y,z) [m]
// east-north-up; attitude body to world either as qw,qx,qy,qz or as
// roll,pitch,yaw [deg] (ZYX as yaw_pitch_roll: yaw about up counter-clockwise
// from east, pitch nose up, roll right side down). Body axes: forward, left,
// up. Other columns are skipped; '#' lines and blank lines too.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vision/camera.hpp"

namespace tsp::vision {

/// The own UAV at one time.
struct BodyPose {
  double t = 0.0;                                                ///< [s]
  Eigen::Vector3d position = Eigen::Vector3d::Zero();            ///< [m] ENU
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  ///< body to world, unit
};

struct PoseLog {
  std::string name;  ///< the file (for messages)
  std::vector<BodyPose> rows;
  double t_first() const { return rows.front().t; }
  double t_last() const { return rows.back().t; }
};

/// Parses `text` (the content of the file `name`). Throws InputError
/// "name:line:col: ..." for a missing or duplicated column, both or neither
/// attitude form, a row with the wrong number of fields, a malformed or
/// non-finite number, a quaternion that is not of unit length, times that do
/// not increase, no rows.
PoseLog parse_pose_log(std::string_view text, const std::string& name);

/// Reads and parses the file at `path` (InputError if it cannot be read).
PoseLog read_pose_log(const std::filesystem::path& path);

/// The pose at time `t`: position linear, attitude by slerp between the
/// rows around it. Nothing when `t` is outside the log's time span.
std::optional<BodyPose> interpolate(const PoseLog& log, double t);

/// How the camera sits on the body: its forward-left-up frame turned from
/// the body's by yaw, pitch, roll (yaw_pitch_roll; all zero: looking along
/// body +x, image up along body +z) and its position in the body frame.
struct CameraMount {
  double yaw_deg = 0.0, pitch_deg = 0.0, roll_deg = 0.0;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< [m] body frame
};

/// The camera's pose in the world: body pose composed with the mount.
CameraPose camera_pose(const BodyPose& body, const CameraMount& mount);

}  // namespace tsp::vision
