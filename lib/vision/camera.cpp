#include "vision/camera.hpp"

#include <tinyxml2.h>
#include <yaml-cpp/yaml.h>
#include <Eigen/Geometry>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <opencv2/calib3d.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "io/csv_reader.hpp"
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

// A calibration is a few hundred bytes; a file of megabytes is not one, and
// a parser need not build its tree.
constexpr std::size_t kMaxCalibrationBytes = 1 << 20;

std::string quoted(const std::string& s) {
  return "'" + (s.size() > 40 ? s.substr(0, 40) + "..." : s) + "'";
}

/// An error at `n`'s place in the file (yaml-cpp counts from 0).
InputError error_at(const std::string& file, const YAML::Node& n, const std::string& what) {
  const YAML::Mark m = n.Mark();
  if (m.is_null()) return InputError(file, 0, 0, what);
  return InputError(file, std::size_t(m.line + 1), std::size_t(m.column + 1), what);
}

/// Field `name`'s scalar `n` as a T, else its error at its place.
template <typename T>
T scalar_as(const std::string& file, const YAML::Node& n, const char* name, const char* expected) {
  T v{};
  if (!n.IsScalar() || !YAML::convert<T>::decode(n, v))
    throw error_at(file, n,
                   field_error(name, std::string(expected) +
                                         (n.IsScalar() ? ", got " + quoted(n.Scalar()) : "")));
  return v;
}

/// A matrix of `rows` x `cols` as written (rows = 0: one row or column of
/// at most `cols` values, a distortion), checked before anything is read.
bool size_fits(int r, int c, int rows, int cols) {
  return rows > 0 ? r == rows && c == cols
                  : r >= 0 && c >= 0 && (r <= 1 || c <= 1) && r * c <= cols;
}

/// Field `name` of `root`, an opencv-matrix or a camera_info matrix:
/// {rows, cols, [dt], data: [...]}, its values row by row. The size is
/// checked as written, before anything is allocated for it.
std::vector<double> yaml_matrix(const std::string& file, const YAML::Node& root, const char* name,
                                int rows, int cols, const char* expected) {
  const YAML::Node n = root[name];
  if (!n) throw InputError(file, 0, 0, field_error(name, "missing"));
  if (!n.IsMap() || !n["rows"] || !n["cols"] || !n["data"])
    throw error_at(file, n, field_error(name, expected));
  const int r = scalar_as<int>(file, n["rows"], name, expected);
  const int c = scalar_as<int>(file, n["cols"], name, expected);
  if (!size_fits(r, c, rows, cols)) throw error_at(file, n, field_error(name, expected));
  const YAML::Node data = n["data"];
  if (!data.IsSequence() || data.size() != std::size_t(r) * std::size_t(c))
    throw error_at(
        file, data,
        field_error(name, "expected rows x cols = " + std::to_string(r * c) + " numbers in data"));
  std::vector<double> values;
  for (const YAML::Node& v : data)
    values.push_back(scalar_as<double>(file, v, name, "expected a number"));
  return values;
}

/// YAML (OpenCV's and ROS camera_info's) and JSON (which is YAML too),
/// through yaml-cpp. OpenCV 4.6's own YAML parser never returns on a
/// family of garbled files (found by fuzzing: "%YAML:1.0\n---%YAML:1.0\n",
/// "---)YAML:1.0" and more), so it reads only XML here. OpenCV's
/// "%YAML:1.0" first line is an unknown directive to yaml-cpp, and ignored.
CameraModel read_yaml_calibration(const std::string& file, const std::string& text) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(file, std::size_t(e.mark.line + 1), std::size_t(e.mark.column + 1),
                     "not a calibration (YAML, JSON or XML): " + e.msg);
  }
  if (!root.IsMap())
    throw InputError(file, 0, 0,
                     "not a calibration: expected a map of camera_matrix, "
                     "distortion_coefficients, image_width and image_height");
  CameraModel cam;
  const std::vector<double> k =
      yaml_matrix(file, root, "camera_matrix", 3, 3, "expected a 3x3 matrix");
  for (int i = 0; i < 9; ++i)
    cam.K(i / 3, i % 3) = k[std::size_t(i)];
  cam.distortion = yaml_matrix(file, root, "distortion_coefficients", 0, 14,
                               "expected 4, 5, 8, 12 or 14 values");
  const auto integer = [&](const char* name) {
    const YAML::Node n = root[name];
    if (!n) throw InputError(file, 0, 0, field_error(name, "missing"));
    return scalar_as<int>(file, n, name, "expected a positive integer");
  };
  cam.size = {integer("image_width"), integer("image_height")};
  return cam;
}

/// An element's text as an int, else the field's error at the element's line.
int xml_int(const std::string& file, const tinyxml2::XMLElement* e, const char* name,
            const char* expected) {
  const char* text = e ? e->GetText() : nullptr;
  const std::string_view t = text ? std::string_view(text) : std::string_view();
  const std::size_t b = t.find_first_not_of(" \t\r\n"), end = t.find_last_not_of(" \t\r\n");
  int v = 0;
  if (b != std::string_view::npos) {
    const auto [ptr, ec] = std::from_chars(t.data() + b, t.data() + end + 1, v);
    if (ec == std::errc() && ptr == t.data() + end + 1) return v;
  }
  throw InputError(
      file, e ? std::size_t(e->GetLineNum()) : 0, 0,
      field_error(name, std::string(expected) +
                            (b != std::string_view::npos
                                 ? ", got " + quoted(std::string(t.substr(b, end - b + 1)))
                                 : "")));
}

/// <name type_id="opencv-matrix"><rows/><cols/><dt/><data>v v ...</data></name>.
std::vector<double> xml_matrix(const std::string& file, const tinyxml2::XMLElement* root,
                               const char* name, int rows, int cols, const char* expected) {
  const tinyxml2::XMLElement* n = root->FirstChildElement(name);
  if (!n) throw InputError(file, 0, 0, field_error(name, "missing"));
  const std::size_t line = std::size_t(n->GetLineNum());
  const tinyxml2::XMLElement *r_e = n->FirstChildElement("rows"),
                             *c_e = n->FirstChildElement("cols"),
                             *data = n->FirstChildElement("data");
  if (!r_e || !c_e || !data) throw InputError(file, line, 0, field_error(name, expected));
  const int r = xml_int(file, r_e, name, expected), c = xml_int(file, c_e, name, expected);
  if (!size_fits(r, c, rows, cols)) throw InputError(file, line, 0, field_error(name, expected));
  std::vector<double> values;
  const char* text = data->GetText();
  for (const char *p = text ? text : "", *end = p + std::strlen(p);;) {
    while (p < end && std::isspace(static_cast<unsigned char>(*p)))
      ++p;
    if (p == end) break;
    const char* word_end = p;
    while (word_end < end && !std::isspace(static_cast<unsigned char>(*word_end)))
      ++word_end;
    // The number grammar of every tsp input; inf and nan pass here and are
    // refused with the field's meaning below, as YAML's are.
    double v = 0;
    if (parse_number(std::string_view(p, std::size_t(word_end - p)), v) == NumberParse::Malformed)
      throw InputError(
          file, std::size_t(data->GetLineNum()), 0,
          field_error(name, "expected a number, got " + quoted(std::string(p, word_end))));
    values.push_back(v);
    // One more than the size says is enough for the count's error below.
    if (values.size() > std::size_t(r) * std::size_t(c)) break;
    p = word_end;
  }
  if (values.size() != std::size_t(r) * std::size_t(c))
    throw InputError(
        file, std::size_t(data->GetLineNum()), 0,
        field_error(name, "expected rows x cols = " + std::to_string(r * c) + " numbers in data"));
  return values;
}

/// "XML_ERROR_PARSING_ELEMENT" as "XML error parsing element".
std::string xml_error(tinyxml2::XMLError id) {
  std::string name = tinyxml2::XMLDocument::ErrorIDToName(id);
  if (name.rfind("XML_ERROR_", 0) == 0) name = "XML error " + name.substr(10);
  for (std::size_t i = 4; i < name.size(); ++i)
    name[i] = name[i] == '_' ? ' ' : char(std::tolower(static_cast<unsigned char>(name[i])));
  return name;
}

/// XML as OpenCV writes it (<opencv_storage>), through tinyxml2: OpenCV's
/// own XML parser crashed (a null pointer) on NUL bytes and on a garbled
/// declaration (found by fuzzing), so it is not used for reading.
CameraModel read_xml_calibration(const std::string& file, const std::string& text) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS)
    throw InputError(file, std::size_t(std::max(doc.ErrorLineNum(), 0)), 0,
                     "not a calibration (YAML, JSON or XML): " + xml_error(doc.ErrorID()));
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (!root || std::string_view(root->Name()) != "opencv_storage")
    throw InputError(file, root ? std::size_t(root->GetLineNum()) : 0, 0,
                     "not a calibration: expected <opencv_storage> holding camera_matrix, "
                     "distortion_coefficients, image_width and image_height");
  CameraModel cam;
  const std::vector<double> k =
      xml_matrix(file, root, "camera_matrix", 3, 3, "expected a 3x3 matrix");
  for (int i = 0; i < 9; ++i)
    cam.K(i / 3, i % 3) = k[std::size_t(i)];
  cam.distortion =
      xml_matrix(file, root, "distortion_coefficients", 0, 14, "expected 4, 5, 8, 12 or 14 values");
  const auto integer = [&](const char* name) {
    const tinyxml2::XMLElement* e = root->FirstChildElement(name);
    if (!e) throw InputError(file, 0, 0, field_error(name, "missing"));
    return xml_int(file, e, name, "expected a positive integer");
  };
  cam.size = {integer("image_width"), integer("image_height")};
  return cam;
}

}  // namespace

CameraModel read_calibration(const std::filesystem::path& path) {
  const std::string file = path.string();
  if (!std::filesystem::is_regular_file(path)) throw InputError(file, 0, 0, "cannot be read");
  if (const auto bytes = std::filesystem::file_size(path); bytes > kMaxCalibrationBytes)
    throw InputError(file, 0, 0,
                     "a calibration of " + std::to_string(bytes) +
                         " bytes; expected a YAML, JSON or XML file under 1 MiB");
  // YAML, XML and JSON are text: a NUL byte is a broken or binary file
  // (OpenCV's XML parser, once used here, crashed on one).
  const std::string text = read_input_text(path);
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos)
    throw InputError(
        file, 0, 0,
        "not a calibration (YAML, JSON or XML): a NUL byte at byte " + std::to_string(nul + 1));
  std::size_t first = text.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0;
  first = text.find_first_not_of(" \t\r\n", first);
  CameraModel cam = first != std::string::npos && text[first] == '<'
                        ? read_xml_calibration(file, text)
                        : read_yaml_calibration(file, text);
  const int n = int(cam.distortion.size());
  if (!(n == 0 || n == 4 || n == 5 || n == 8 || n == 12 || n == 14))
    throw InputError(file, 0, 0,
                     field_error("distortion_coefficients", "expected 4, 5, 8, 12 or 14 values"));
  // OpenCV's fits give coefficients of order 1 (rational models some
  // hundreds); 1e308 is a broken file, and undistorting by it gives NaN.
  for (double k : cam.distortion)
    if (!(std::abs(k) <= kMaxDistortion))
      throw InputError(file, 0, 0,
                       field_error("distortion_coefficients",
                                   "expected finite values within +-1e6, got " + short_text(k)));
  if (cam.size.width <= 0 || cam.size.height <= 0)
    throw InputError(file, 0, 0, field_error("image_width/image_height", "must be positive"));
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
