#include "vision/pose_log.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/error.hpp"
#include "io/csv_reader.hpp"
#include "io/limits.hpp"
#include "vision/input_text.hpp"

namespace tsp::vision {

namespace {

// The fields of the log, each with the header names it accepts.
enum Field { t, pe, pn, pu, qw, qx, qy, qz, roll, pitch, yaw, kFields };
const std::array<std::vector<std::string>, kFields> kNames{{{"t", "time", "timestamp"},
                                                            {"pe", "x"},
                                                            {"pn", "y"},
                                                            {"pu", "z"},
                                                            {"qw"},
                                                            {"qx"},
                                                            {"qy"},
                                                            {"qz"},
                                                            {"roll"},
                                                            {"pitch"},
                                                            {"yaw"}}};

std::string names_of(Field f) {
  std::string s = kNames[f][0];
  for (std::size_t k = 1; k < kNames[f].size(); ++k)
    s += (k + 1 == kNames[f].size() ? " or " : ", ") + kNames[f][k];
  return s;
}

// The header: each field's column, or -1. Throws for a missing or
// duplicated column and for both or neither attitude form.
std::array<int, kFields> read_columns(const CsvReader& csv) {
  std::array<int, kFields> index;
  index.fill(-1);
  for (std::size_t c = 0; c < csv.size(); ++c)
    for (int f = 0; f < kFields; ++f)
      if (std::find(kNames[f].begin(), kNames[f].end(), csv.cell(c)) != kNames[f].end()) {
        if (index[f] >= 0) csv.fail(c + 1, "column " + names_of(Field(f)) + " given twice");
        index[f] = int(c);
      }
  const auto require = [&](Field f) {
    if (index[f] < 0) csv.fail(0, "missing column " + names_of(f) + " in the header");
  };
  for (Field f : {t, pe, pn, pu})
    require(f);
  const int quat = (index[qw] >= 0) + (index[qx] >= 0) + (index[qy] >= 0) + (index[qz] >= 0);
  const int euler = (index[roll] >= 0) + (index[pitch] >= 0) + (index[yaw] >= 0);
  if (quat > 0 && euler > 0)
    csv.fail(0, "attitude given twice: either qw,qx,qy,qz or roll,pitch,yaw");
  if (quat == 0 && euler == 0)
    csv.fail(0, "missing attitude: columns qw,qx,qy,qz or roll,pitch,yaw [deg]");
  for (Field f :
       quat > 0 ? std::vector<Field>{qw, qx, qy, qz} : std::vector<Field>{roll, pitch, yaw})
    require(f);
  return index;
}

// One row of the log, its fields at `index`.
BodyPose read_row(const CsvReader& csv, const std::array<int, kFields>& index) {
  std::array<double, kFields> v{};
  for (int f = 0; f < kFields; ++f)
    if (index[f] >= 0) v[f] = csv.number(std::size_t(index[f]), kNames[f][0]);
  BodyPose row;
  row.t = v[t];
  row.position = {v[pe], v[pn], v[pu]};
  for (Field f : {pe, pn, pu})
    if (!(std::abs(v[f]) <= kMaxMetres))
      csv.fail(std::size_t(index[f]) + 1,
               kNames[f][0] + " " + std::string(csv.cell(std::size_t(index[f]))) +
                   " is beyond 1e9 m; expected metres in the world frame");
  if (index[qw] >= 0) {
    const Eigen::Quaterniond q(v[qw], v[qx], v[qy], v[qz]);
    // A norm far from 1 is a mix-up of columns, not rounding.
    if (std::fabs(q.norm() - 1.0) > 1e-3)
      csv.fail(std::size_t(index[qw]) + 1,
               "quaternion qw,qx,qy,qz has norm " + std::to_string(q.norm()) + ", expected 1");
    row.attitude = q.normalized();
  } else {
    row.attitude = Eigen::Quaterniond(yaw_pitch_roll(v[yaw], v[pitch], v[roll]));
  }
  return row;
}

}  // namespace

PoseLog parse_pose_log(std::string_view text, const std::string& name) {
  PoseLog log;
  log.name = name;
  CsvReader csv(text, name);
  if (!csv.next()) throw InputError(name, 0, 0, "empty: expected a header and rows");
  const std::size_t columns = csv.size(), header_line = csv.line();
  const std::array<int, kFields> index = read_columns(csv);
  while (csv.next()) {
    if (csv.size() != columns)
      csv.fail(0, "expected " + std::to_string(columns) + " fields as in the header, got " +
                      std::to_string(csv.size()));
    const BodyPose row = read_row(csv, index);
    if (!log.rows.empty() && !(row.t > log.rows.back().t))
      csv.fail(std::size_t(index[t]) + 1, "time does not increase");
    log.rows.push_back(row);
  }
  if (log.rows.empty()) throw InputError(name, header_line, 0, "a header but no rows");
  return log;
}

PoseLog read_pose_log(const std::filesystem::path& path) {
  return parse_pose_log(read_input_text(path), path.string());
}

std::optional<BodyPose> interpolate(const PoseLog& log, double t) {
  // A nanosecond of slack: frame times from start + k / fps round.
  constexpr double kSlack = 1e-9;
  if (log.rows.empty() || !(t >= log.t_first() - kSlack && t <= log.t_last() + kSlack))
    return std::nullopt;
  const auto after = std::upper_bound(log.rows.begin(), log.rows.end(), t,
                                      [](double x, const BodyPose& r) { return x < r.t; });
  if (after == log.rows.begin())
    return BodyPose{t, log.rows.front().position, log.rows.front().attitude};
  if (after == log.rows.end())
    return BodyPose{t, log.rows.back().position, log.rows.back().attitude};
  const BodyPose& a = *(after - 1);
  const BodyPose& b = *after;
  const double s = (t - a.t) / (b.t - a.t);
  // Eigen's slerp takes the shorter way (q and -q are the same attitude).
  return BodyPose{t, a.position + s * (b.position - a.position),
                  a.attitude.slerp(s, b.attitude).normalized()};
}

CameraPose camera_pose(const BodyPose& body, const CameraMount& mount) {
  const Eigen::Matrix3d R_w_b = body.attitude.toRotationMatrix();
  CameraPose pose;
  pose.position = body.position + R_w_b * mount.offset;
  pose.rotation = R_w_b * yaw_pitch_roll(mount.yaw_deg, mount.pitch_deg, mount.roll_deg) *
                  camera_axes_in_forward_left_up();
  return pose;
}

}  // namespace tsp::vision
