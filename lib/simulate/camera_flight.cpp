#include "simulate/camera_flight.hpp"

#include <cmath>

#include "core/error.hpp"

namespace tsp::sim {

std::string_view camera_motion_name(CameraMotion motion) {
  switch (motion) {
    case CameraMotion::Still:
      return "still";
    case CameraMotion::Line:
      return "line";
    case CameraMotion::Orbit:
      return "orbit";
    case CameraMotion::Pan:
      return "pan";
  }
  return "?";
}

CameraMotion parse_camera_motion(std::string_view name) {
  for (CameraMotion m :
       {CameraMotion::Still, CameraMotion::Line, CameraMotion::Orbit, CameraMotion::Pan})
    if (name == camera_motion_name(m)) return m;
  throw ConfigError("--camera-motion must be one of still, line, orbit, pan, got " +
                    std::string(name));
}

std::string CameraFlight::problem() const {
  if (motion == CameraMotion::Still || motion == CameraMotion::Pan) return "";
  if (!(speed >= 0 && std::isfinite(speed))) return "camera-speed: must be 0 or positive";
  if (!(radius > 0)) return "camera-radius: must be positive";
  return "";
}

CameraState camera_at(const CameraFlight& flight, double t) {
  CameraState c;
  c.t = t;
  c.position = flight.start;
  c.yaw_deg = flight.yaw_deg;
  c.pitch_deg = flight.pitch_deg;
  c.roll_deg = flight.roll_deg;
  if (flight.motion == CameraMotion::Line) {
    c.position.x() += flight.speed * t;
  } else if (flight.motion == CameraMotion::Orbit) {
    const double phi = flight.speed * t / flight.radius;
    c.position += flight.radius * Eigen::Vector3d(std::cos(phi) - 1, std::sin(phi), 0);
    c.yaw_deg += 8.0 * std::sin(phi);
    c.roll_deg += 4.0 * std::sin(2 * phi);
  } else if (flight.motion == CameraMotion::Pan) {
    c.yaw_deg += kPanDegrees * std::sin(2 * M_PI * t / kPanPeriod);
  }
  return c;
}

}  // namespace tsp::sim
