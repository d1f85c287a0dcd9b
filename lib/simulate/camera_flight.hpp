#pragma once
// The own UAV that carries the camera of a simulated video (tsp-simulate
// --video): where it is and how it is turned at each frame's time. The
// camera is mounted at 0,0,0 on it, so the body is the camera's
// forward-left-up frame; angles as vision::yaw_pitch_roll (yaw about up,
// counter-clockwise from east; pitch nose up; roll right side down).
//
//   still  p(t) = p0,                              angles fixed
//   line   p(t) = p0 + v t e,                      angles fixed (flies east)
//   orbit  p(t) = p0 + r (cos phi - 1, sin phi, 0), phi = v t / r
//          yaw(t) = yaw0 + 8 sin phi, roll(t) = roll0 + 4 sin 2 phi  [deg]
//   pan    p(t) = p0, yaw(t) = yaw0 + 12 sin(2 pi t / 20 s)         [deg]
//
// The orbit circles its start (p(0) = p0) and sways in yaw and roll as it
// goes, so that the attitude changes every frame too. The pan stands still
// and sweeps across the scene as an operator following a target does: the
// background slides through the image by up to 3.8 deg/s (40 px/s at the
// default 600 px focal length).
//
//   CameraFlight flight{.motion = CameraMotion::Orbit, .speed = 2, .radius = 5};
//   if (const std::string p = flight.problem(); !p.empty()) throw ConfigError(p);
//   const CameraState c = camera_at(flight, k / rate);   // frame k
//
// Common mistake: reading the state's angles as the camera's optical axis
// in OpenCV's x right, y down frame; they turn the forward-left-up body.

#include <Eigen/Core>
#include <string>
#include <string_view>

namespace tsp::sim {

enum class CameraMotion {
  Still,  ///< fixed at the start pose
  Line,   ///< east at `speed`, attitude fixed
  Orbit,  ///< around the start at `radius` and `speed`, swaying in yaw and roll
  Pan,    ///< at the start, sweeping in yaw (kPanDegrees either way, every kPanPeriod)
};

inline constexpr double kPanDegrees = 12.0;  ///< pan: yaw amplitude [deg]
inline constexpr double kPanPeriod = 20.0;   ///< pan: one sweep there and back [s]

/// The name used on the command line: "still", "line", "orbit", "pan".
std::string_view camera_motion_name(CameraMotion motion);
/// The inverse of camera_motion_name; throws ConfigError naming
/// --camera-motion otherwise.
CameraMotion parse_camera_motion(std::string_view name);

struct CameraFlight {
  CameraMotion motion = CameraMotion::Still;
  Eigen::Vector3d start{0.0, -60.0, 0.0};                  ///< p0 [m] ENU, at t = 0
  double yaw_deg = 90.0, pitch_deg = 9.5, roll_deg = 0.0;  ///< at t = 0
  double speed = 2.0;                                      ///< line, orbit [m/s], >= 0
  double radius = 5.0;                                     ///< orbit [m], > 0
  /// Empty when valid, else what is wrong, naming the option
  /// (camera-speed, camera-radius). A still camera has nothing to check.
  std::string problem() const;
};

/// The body at one time.
struct CameraState {
  double t = 0.0;                                      ///< [s]
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< [m] ENU
  double yaw_deg = 0.0, pitch_deg = 0.0, roll_deg = 0.0;
};

/// Where `flight` is at time `t` [s] (the equations above).
CameraState camera_at(const CameraFlight& flight, double t);

}  // namespace tsp::sim
