#include "vision/pose_log.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace tsp::vision {

namespace {

struct Cell {
  std::string text;
  std::size_t col = 0;  ///< 1-based column of its first character
};

std::vector<Cell> split(std::string_view line) {
  std::vector<Cell> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = std::min(line.find(',', start), line.size());
    std::string_view cell = line.substr(start, end - start);
    std::size_t lead = 0;
    while (lead < cell.size() && (cell[lead] == ' ' || cell[lead] == '\t'))
      ++lead;
    cell.remove_prefix(lead);
    while (!cell.empty() && (cell.back() == ' ' || cell.back() == '\t'))
      cell.remove_suffix(1);
    cells.push_back({std::string(cell), start + lead + 1});
    if (end == line.size()) break;
    start = end + 1;
  }
  return cells;
}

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

}  // namespace

PoseLog parse_pose_log(std::string_view text, const std::string& name) {
  PoseLog log;
  log.name = name;
  std::array<int, kFields> index;
  index.fill(-1);
  std::size_t columns = 0;
  bool quaternion = false, header_seen = false;
  std::size_t line_no = 0, header_line = 0;
  std::istringstream in{std::string(text)};
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::vector<Cell> cells = split(line);
    if (!header_seen) {
      header_seen = true;
      header_line = line_no;
      columns = cells.size();
      for (std::size_t c = 0; c < cells.size(); ++c)
        for (int f = 0; f < kFields; ++f)
          if (std::find(kNames[f].begin(), kNames[f].end(), cells[c].text) != kNames[f].end()) {
            if (index[f] >= 0)
              throw InputError(name, line_no, cells[c].col,
                               "column " + names_of(Field(f)) + " given twice");
            index[f] = int(c);
          }
      for (Field f : {t, pe, pn, pu})
        if (index[f] < 0)
          throw InputError(name, line_no, 0, "missing column " + names_of(f) + " in the header");
      const int quat = (index[qw] >= 0) + (index[qx] >= 0) + (index[qy] >= 0) + (index[qz] >= 0);
      const int euler = (index[roll] >= 0) + (index[pitch] >= 0) + (index[yaw] >= 0);
      if (quat > 0 && euler > 0)
        throw InputError(name, line_no, 0,
                         "attitude given twice: either qw,qx,qy,qz or roll,pitch,yaw");
      if (quat == 0 && euler == 0)
        throw InputError(name, line_no, 0,
                         "missing attitude: columns qw,qx,qy,qz or roll,pitch,yaw [deg]");
      quaternion = quat > 0;
      for (Field f :
           quaternion ? std::vector<Field>{qw, qx, qy, qz} : std::vector<Field>{roll, pitch, yaw})
        if (index[f] < 0)
          throw InputError(name, line_no, 0, "missing column " + names_of(f) + " in the header");
      continue;
    }
    if (cells.size() != columns)
      throw InputError(name, line_no, 0,
                       "expected " + std::to_string(columns) + " fields as in the header, got " +
                           std::to_string(cells.size()));
    std::array<double, kFields> v{};
    for (int f = 0; f < kFields; ++f) {
      if (index[f] < 0) continue;
      const Cell& cell = cells[std::size_t(index[f])];
      std::size_t used = 0;
      double x = 0;
      try {
        x = std::stod(cell.text, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != cell.text.size() || !std::isfinite(x))
        throw InputError(name, line_no, cell.col,
                         "expected a number for " + kNames[f][0] + ", got '" + cell.text + "'");
      v[f] = x;
    }
    BodyPose row;
    row.t = v[t];
    row.position = {v[pe], v[pn], v[pu]};
    if (quaternion) {
      const Eigen::Quaterniond q(v[qw], v[qx], v[qy], v[qz]);
      // A norm far from 1 is a mix-up of columns, not rounding.
      if (std::fabs(q.norm() - 1.0) > 1e-3)
        throw InputError(
            name, line_no, cells[std::size_t(index[qw])].col,
            "quaternion qw,qx,qy,qz has norm " + std::to_string(q.norm()) + ", expected 1");
      row.attitude = q.normalized();
    } else {
      row.attitude = Eigen::Quaterniond(yaw_pitch_roll(v[yaw], v[pitch], v[roll]));
    }
    if (!log.rows.empty() && !(row.t > log.rows.back().t))
      throw InputError(name, line_no, cells[std::size_t(index[t])].col, "time does not increase");
    log.rows.push_back(row);
  }
  if (!header_seen) throw InputError(name, 0, 0, "empty: expected a header and rows");
  if (log.rows.empty()) throw InputError(name, header_line, 0, "a header but no rows");
  return log;
}

PoseLog read_pose_log(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!std::filesystem::is_regular_file(path) || !in)
    throw InputError(name, 0, 0, "cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_pose_log(text.str(), name);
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
