#include "vision/camera.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <stdexcept>
#include <string>

#include "core/error.hpp"
#include "vision/input_text.hpp"

namespace tsp::vision {

namespace {

double radians(double deg) {
  return deg * M_PI / 180.0;
}

constexpr double kMaxDistortion = 1e6;

std::string short_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string field_error(const std::string& name, const std::string& what) {
  return "calibration field " + name + ": " + what;
}

}  // namespace

CameraModel read_calibration(const std::filesystem::path& path) {
  const std::string file = path.string();
  if (!std::filesystem::is_regular_file(path)) throw InputError(file, 0, 0, "cannot be read");
  // YAML, XML and JSON are text; OpenCV's parsers read lines as C strings
  // and crashed (a null pointer) on a NUL byte in an XML declaration.
  const std::string text = read_input_text(path);
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos)
    throw InputError(file, 0, 0,
                     "not a FileStorage file (YAML, XML or JSON): a NUL byte at byte " +
                         std::to_string(nul + 1));
  // A calibration is one document, its %YAML directive first; OpenCV 4.6's
  // YAML parser loops for ever on a directive after a "---" (found by
  // fuzzing: "%YAML:1.0\n---%YAML:1.0\n--\n-\n", and "---%YA;L:1.0").
  if (const std::size_t again = text.find("%YAML", 1); again != std::string::npos)
    throw InputError(file, 0, 0,
                     "not a FileStorage file: a second %YAML directive at byte " +
                         std::to_string(again + 1) + " (one document expected)");
  // ... and on other text after a "---" marker ("---)YAML:1.0"): a marker
  // that starts a line must end it.
  for (std::size_t at = text.find("---"); at != std::string::npos; at = text.find("---", at + 3)) {
    if (at > 0 && text[at - 1] != '\n') continue;
    const std::size_t end = text.find('\n', at);
    const std::string rest = text.substr(at + 3, end == std::string::npos ? end : end - at - 3);
    if (rest.find_first_not_of(" \t\r") != std::string::npos)
      throw InputError(file, 0, 0,
                       "not a FileStorage file: text after the document marker \"---\" at byte " +
                           std::to_string(at + 4) + " (one document expected)");
  }
  cv::FileStorage fs;
  try {
    if (!fs.open(file, cv::FileStorage::READ))
      throw InputError(file, 0, 0, "not a FileStorage file (YAML, XML or JSON)");
  } catch (const cv::Exception&) {
    throw InputError(file, 0, 0, "not a FileStorage file (YAML, XML or JSON)");
  } catch (const std::logic_error&) {
    // OpenCV's parser lets std::string's length_error out on some garbled headers.
    throw InputError(file, 0, 0, "not a FileStorage file (YAML, XML or JSON)");
  }
  CameraModel cam;
  auto node = [&](const char* name) {
    cv::FileNode n = fs[name];
    if (n.empty()) throw InputError(file, 0, 0, field_error(name, "missing"));
    return n;
  };
  // A matrix's rows and cols as written, before OpenCV allocates for them:
  // a garbled size had a 300-byte file ask for 48 GB.
  const auto matrix = [&](const char* name, int max_values, const char* expected) {
    cv::FileNode n = node(name);
    const cv::FileNode rows = n["rows"], cols = n["cols"];
    if (!rows.isInt() || !cols.isInt() || int(rows) < 0 || int(cols) < 0 ||
        std::int64_t(int(rows)) * int(cols) > max_values)
      throw InputError(file, 0, 0, field_error(name, expected));
    return n;
  };
  try {
    cv::Mat K, d;
    matrix("camera_matrix", 9, "expected a 3x3 matrix") >> K;
    if (K.rows != 3 || K.cols != 3)
      throw InputError(file, 0, 0, field_error("camera_matrix", "expected a 3x3 matrix"));
    K.convertTo(K, CV_64F);
    cam.K = cv::Matx33d(K);
    matrix("distortion_coefficients", 14, "expected 4, 5, 8, 12 or 14 values") >> d;
    const int n = int(d.total());
    if (!(n == 0 || n == 4 || n == 5 || n == 8 || n == 12 || n == 14))
      throw InputError(file, 0, 0,
                       field_error("distortion_coefficients", "expected 4, 5, 8, 12 or 14 values"));
    d.convertTo(d, CV_64F);
    cam.distortion.assign(d.begin<double>(), d.end<double>());
    // OpenCV's fits give coefficients of order 1 (rational models some
    // hundreds); 1e308 is a broken file, and undistorting by it gives NaN.
    for (double k : cam.distortion)
      if (!(std::abs(k) <= kMaxDistortion))
        throw InputError(file, 0, 0,
                         field_error("distortion_coefficients",
                                     "expected finite values within +-1e6, got " + short_text(k)));
    int w = 0, h = 0;
    node("image_width") >> w;
    node("image_height") >> h;
    if (w <= 0 || h <= 0)
      throw InputError(file, 0, 0, field_error("image_width/image_height", "must be positive"));
    cam.size = {w, h};
  } catch (const cv::Exception& e) {
    throw InputError(file, 0, 0,
                     "malformed calibration: expected camera_matrix and distortion_coefficients "
                     "as opencv-matrix of plain numbers, image_width and image_height as integers "
                     "(OpenCV: " +
                         e.err + ")");
  }
  const bool finite = std::isfinite(cam.K(0, 0)) && std::isfinite(cam.K(1, 1)) &&
                      std::isfinite(cam.K(0, 2)) && std::isfinite(cam.K(1, 2));
  if (!finite || cam.K(0, 0) <= 0 || cam.K(1, 1) <= 0 || cam.K(2, 2) != 1.0)
    throw InputError(
        file, 0, 0, field_error("camera_matrix", "expected positive focal lengths and K(2,2) = 1"));
  return cam;
}

std::string calibration_yaml(const CameraModel& cam) {
  cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs << "image_width" << cam.size.width << "image_height" << cam.size.height;
  fs << "camera_matrix" << cv::Mat(cam.K);
  fs << "distortion_coefficients" << cv::Mat(cam.distortion, true).reshape(1, 1);
  return fs.releaseAndGetString();
}

Eigen::Matrix3d yaw_pitch_roll(double yaw_deg, double pitch_deg, double roll_deg) {
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  // Yaw about up, then pitch (nose up is a negative turn about left), then
  // roll about forward.
  return (AngleAxisd(radians(yaw_deg), Vector3d::UnitZ()) *
          AngleAxisd(-radians(pitch_deg), Vector3d::UnitY()) *
          AngleAxisd(radians(roll_deg), Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Matrix3d camera_axes_in_forward_left_up() {
  Eigen::Matrix3d R_b_c;
  R_b_c << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return R_b_c;
}

Eigen::Matrix3d CameraPose::R_w_c() const {
  if (rotation) return *rotation;
  return yaw_pitch_roll(yaw_deg, pitch_deg, roll_deg) * camera_axes_in_forward_left_up();
}

std::optional<Eigen::Vector2d> project(const CameraModel& cam, const CameraPose& pose,
                                       const Eigen::Vector3d& p_w) {
  const Eigen::Vector3d p_c = pose.R_w_c().transpose() * (p_w - pose.position);
  if (p_c.z() <= 1e-9) return std::nullopt;
  std::vector<cv::Point3d> in{{p_c.x(), p_c.y(), p_c.z()}};
  std::vector<cv::Point2d> out;
  cv::projectPoints(in, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cv::Mat(cam.K),
                    cv::Mat(cam.distortion), out);
  return Eigen::Vector2d(out[0].x, out[0].y);
}

namespace {

// The undistorted image point of pixel `uv` on the plane z = 1 of the camera.
Eigen::Vector2d normalized(const CameraModel& cam, const Eigen::Vector2d& uv) {
  std::vector<cv::Point2d> in{{uv.x(), uv.y()}}, out;
  cv::undistortPoints(in, out, cv::Mat(cam.K), cv::Mat(cam.distortion), cv::noArray(),
                      cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-12));
  return {out[0].x, out[0].y};
}

}  // namespace

Eigen::Vector3d ray(const CameraModel& cam, const CameraPose& pose, const Eigen::Vector2d& uv) {
  return (pose.R_w_c() * normalized(cam, uv).homogeneous()).normalized();
}

namespace {

// The ray through `uv` meets up = height at distance s along it.
std::optional<Eigen::Vector3d> hit(const CameraModel& cam, const CameraPose& pose, double height,
                                   const Eigen::Vector2d& uv) {
  const Eigen::Vector3d d = ray(cam, pose, uv);
  if (std::fabs(d.z()) < 1e-9) return std::nullopt;
  const double s = (height - pose.position.z()) / d.z();
  if (!(s > 0.0)) return std::nullopt;
  return Eigen::Vector3d(pose.position + s * d);
}

// The target's centre from its apparent size: the range at which its
// angular radius is what `size_px` spans at `uv`.
std::optional<Eigen::Vector3d> sized(const CameraModel& cam, const CameraPose& pose,
                                     double target_size, const Eigen::Vector2d& uv,
                                     double size_px) {
  if (!(size_px > 0.0)) return std::nullopt;
  // The solid angle of one pixel at uv: the area it covers on the plane
  // z = 1 (the undistortion's Jacobian), foreshortened by cos^3 of the
  // angle off the axis. Distortion and the off-axis view both show in it.
  constexpr double h = 0.5;
  const Eigen::Vector2d x = normalized(cam, uv);
  Eigen::Matrix2d dx;
  dx.col(0) =
      normalized(cam, uv + Eigen::Vector2d(h, 0)) - normalized(cam, uv - Eigen::Vector2d(h, 0));
  dx.col(1) =
      normalized(cam, uv + Eigen::Vector2d(0, h)) - normalized(cam, uv - Eigen::Vector2d(0, h));
  const double pixel_solid_angle =
      std::fabs(dx.determinant()) / (4 * h * h) / std::pow(1.0 + x.squaredNorm(), 1.5);
  // A sphere of angular radius a on the axis of a pinhole camera of focal
  // length f images as a disc 2 f tan(a) across.
  const double alpha = std::atan(0.5 * size_px * std::sqrt(pixel_solid_angle));
  if (!(alpha > 0.0 && alpha < M_PI / 2)) return std::nullopt;
  const double range = 0.5 * target_size / std::sin(alpha);
  return Eigen::Vector3d(pose.position + range * (pose.R_w_c() * x.homogeneous()).normalized());
}

// What a placement takes in that is uncertain, as offsets from the
// measured values: the centre, the size, a turn of the camera about the
// world's axes, a shift of it, and the plane's height.
enum Input { kU, kV, kSize, kTiltE, kTiltN, kTiltU, kShiftE, kShiftN, kShiftU, kHeight, kInputs };
using Offsets = Eigen::Matrix<double, kInputs, 1>;

CameraPose moved(const CameraPose& pose, const Offsets& x) {
  CameraPose p = pose;
  const Eigen::Vector3d tilt(x[kTiltE], x[kTiltN], x[kTiltU]);
  if (!tilt.isZero())
    p.rotation = Eigen::Matrix3d(Eigen::AngleAxisd(tilt.norm(), tilt.normalized()) * pose.R_w_c());
  p.position += Eigen::Vector3d(x[kShiftE], x[kShiftN], x[kShiftU]);
  return p;
}

// The covariance of `place(offsets)` at zero, J diag(sigma^2) J^T, with J by
// central differences over `step` for each input whose sigma is not zero.
// Nothing when a step leaves where the placement is defined (the horizon).
template <class Place>
std::optional<Eigen::Matrix3d> propagate(const Place& place, const Offsets& sigma,
                                         const Offsets& step) {
  Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
  for (int k = 0; k < kInputs; ++k) {
    if (sigma[k] == 0.0) continue;
    const Offsets dx = Offsets::Unit(k) * step[k];
    const std::optional<Eigen::Vector3d> a = place(dx), b = place(-dx);
    if (!a || !b) return std::nullopt;
    const Eigen::Vector3d column = (*a - *b) / (2 * step[k]);
    P += sigma[k] * sigma[k] * column * column.transpose();
  }
  return P;
}

Offsets sigmas(const PlacementNoise& noise, bool by_size) {
  Offsets s = Offsets::Zero();
  s[kU] = s[kV] = noise.pixel;
  s[kSize] = by_size ? noise.size : 0.0;
  s[kTiltE] = s[kTiltN] = s[kTiltU] = noise.attitude_deg * M_PI / 180.0;
  s[kShiftE] = s[kShiftN] = s[kShiftU] = noise.position;
  s[kHeight] = by_size ? 0.0 : noise.height;
  return s;
}

// Steps: half a pixel for the centre (the chain is smooth at that scale,
// and undistortPoints is iterative, so an analytic form would not be exact
// either); a thousandth of the size, where the range goes as 1 / size and a
// wider step would overstate the slope by (step / size)^2; the pose and
// the plane in small turns and shifts, where the chain is nearly linear.
// The placement with its covariance, kept exactly symmetric.
Fix fix(const Eigen::Vector3d& p, const Eigen::Matrix3d& P, const CameraPose& pose) {
  Fix f;
  f.p = p;
  f.P = 0.5 * (P + P.transpose());
  f.range = (p - pose.position).norm();
  return f;
}

Offsets steps(double size_px) {
  Offsets h;
  h << 0.5, 0.5, 1e-3 * size_px, 1e-5, 1e-5, 1e-5, 1e-3, 1e-3, 1e-3, 1e-3;
  return h;
}

}  // namespace

std::optional<Fix> place_on_plane(const CameraModel& cam, const CameraPose& pose, double height,
                                  const Eigen::Vector2d& uv, const PlacementNoise& noise) {
  const std::optional<Eigen::Vector3d> p = hit(cam, pose, height, uv);
  if (!p) return std::nullopt;
  const auto place = [&](const Offsets& x) {
    return hit(cam, moved(pose, x), height + x[kHeight], uv + Eigen::Vector2d(x[kU], x[kV]));
  };
  const std::optional<Eigen::Matrix3d> P = propagate(place, sigmas(noise, false), steps(0));
  if (!P) return std::nullopt;  // at the horizon: no useful covariance
  return fix(*p, *P, pose);
}

std::optional<Fix> place_by_size(const CameraModel& cam, const CameraPose& pose, double target_size,
                                 const Eigen::Vector2d& uv, double size_px,
                                 const PlacementNoise& noise) {
  const std::optional<Eigen::Vector3d> p = sized(cam, pose, target_size, uv, size_px);
  if (!p) return std::nullopt;
  const auto place = [&](const Offsets& x) {
    return sized(cam, moved(pose, x), target_size, uv + Eigen::Vector2d(x[kU], x[kV]),
                 size_px + x[kSize]);
  };
  const std::optional<Eigen::Matrix3d> P = propagate(place, sigmas(noise, true), steps(size_px));
  if (!P) return std::nullopt;
  return fix(*p, *P, pose);
}

}  // namespace tsp::vision
