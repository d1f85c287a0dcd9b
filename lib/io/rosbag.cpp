#include "io/rosbag.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "core/error.hpp"
#include "io/log_formats.hpp"
#include "io/rosbag1.hpp"
#include "io/rosbag2.hpp"

namespace tsp {

namespace {

// `bytes` in a file of their own for as long as this lives: the bag
// libraries read files, parse_log has bytes.
class TempCopy {
 public:
  TempCopy(std::string_view bytes, const std::string& name) {
    const std::filesystem::path dir = std::filesystem::temp_directory_path();
    std::string path = (dir / "tsp-bag.XXXXXX").string();
    const int fd = ::mkstemp(path.data());
    if (fd < 0)
      throw InputError(name, 0, 0, std::string("cannot copy to read: ") + std::strerror(errno));
    path_ = path;
    for (std::size_t at = 0; at < bytes.size();) {
      const ssize_t n = ::write(fd, bytes.data() + at, bytes.size() - at);
      if (n <= 0) {
        const int err = errno;
        ::close(fd);
        throw InputError(name, 0, 0, std::string("cannot copy to read: ") + std::strerror(err));
      }
      at += static_cast<std::size_t>(n);
    }
    ::close(fd);
  }
  ~TempCopy() { std::remove(path_.c_str()); }
  TempCopy(const TempCopy&) = delete;
  TempCopy& operator=(const TempCopy&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace

bool Rosbag1Format::recognises(std::string_view text) const {
  return rosbag1::is_bag(text);
}

PositionLog Rosbag1Format::read(const std::string& path, std::string_view,
                                const LogReadOptions& options) const {
  return bag::track_log(rosbag1::read(path, options.bag), path);
}

PositionLog Rosbag1Format::parse(std::string_view text, const std::string& name,
                                 const LogReadOptions& options) const {
  const TempCopy copy(text, name);
  return bag::track_log(rosbag1::read(copy.path(), options.bag, name), name);
}

bool Rosbag2Format::recognises(std::string_view text) const {
  return rosbag2::is_database(text);
}

PositionLog Rosbag2Format::read(const std::string& path, std::string_view,
                                const LogReadOptions& options) const {
  return bag::track_log(rosbag2::read(path, options.bag), path);
}

PositionLog Rosbag2Format::parse(std::string_view text, const std::string& name,
                                 const LogReadOptions& options) const {
  const TempCopy copy(text, name);
  return bag::track_log(rosbag2::read(copy.path(), options.bag, name), name);
}

namespace bag {

namespace {

std::string listing(const std::vector<Topic>& topics) {
  if (topics.empty()) return "no topics";
  std::string s;
  for (const Topic& t : topics)
    s += (s.empty() ? "" : ", ") + t.name + " (" + t.type + ")";
  return s;
}

bool is_read(const std::string& type) {
  const std::vector<std::string>& types = read_types();
  return std::find(types.begin(), types.end(), ros1_type(type)) != types.end();
}

std::string seconds(double t) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9f s", t);
  return buf;
}

}  // namespace

const std::vector<std::string>& read_types() {
  static const std::vector<std::string> types{"geometry_msgs/PoseStamped",
                                              "geometry_msgs/PointStamped",
                                              "geometry_msgs/TransformStamped",
                                              "tf2_msgs/TFMessage",
                                              "tf/tfMessage",
                                              "nav_msgs/Odometry"};
  return types;
}

std::string ros1_type(const std::string& type) {
  const std::size_t msg = type.find("/msg/");
  return msg == std::string::npos ? type : type.substr(0, msg) + type.substr(msg + 4);
}

bool is_transform(const std::string& type) {
  const std::string t = ros1_type(type);
  return t == "tf2_msgs/TFMessage" || t == "tf/tfMessage" || t == "geometry_msgs/TransformStamped";
}

void choose_child_frame(Track& track, const BagSelection& want, const std::string& name) {
  const std::vector<std::string>& children = track.topic.child_frames;
  track.child_frame =
      want.child_frame.empty() && !children.empty() ? children.front() : want.child_frame;
  if (std::find(children.begin(), children.end(), track.child_frame) != children.end()) return;
  std::string names;
  for (const std::string& c : children)
    names += (names.empty() ? "" : ", ") + c;
  throw InputError(name, 0, 0,
                   "no child frame " + track.child_frame + " on " + track.topic.name +
                       " (--child-frame NAME); it has: " + names);
}

const Topic& choose_topic(const std::vector<Topic>& topics, const BagSelection& want,
                          const std::string& name) {
  static const std::string kTypes =
      "geometry_msgs/PoseStamped, PointStamped, TransformStamped, tf2_msgs/TFMessage or "
      "nav_msgs/Odometry";
  if (!want.topic.empty()) {
    const auto t = std::find_if(topics.begin(), topics.end(),
                                [&](const Topic& x) { return x.name == want.topic; });
    if (t == topics.end())
      throw InputError(
          name, 0, 0,
          "no topic " + want.topic + " in the bag (--topic NAME); it has: " + listing(topics));
    if (!is_read(t->type))
      throw InputError(name, 0, 0,
                       "topic " + t->name + " is " + t->type +
                           ", a message type tsp does not read (" + kTypes + ")");
    return *t;
  }
  std::vector<const Topic*> readable;
  for (const Topic& t : topics)
    if (is_read(t.type)) readable.push_back(&t);
  if (readable.empty())
    throw InputError(
        name, 0, 0,
        "no topic of a message type tsp reads (" + kTypes + "); it has: " + listing(topics));
  if (readable.size() > 1) {
    std::string names;
    for (const Topic* t : readable)
      names += (names.empty() ? "" : ", ") + t->name;
    throw InputError(name, 0, 0,
                     "the bag has " + std::to_string(readable.size()) + " topics tsp can read (" +
                         names + "): name one with --topic NAME");
  }
  return *readable.front();
}

PositionLog track_log(const Track& track, const std::string& name) {
  const std::string& topic = track.topic.name;
  if (track.positions.empty())
    throw InputError(name, 0, 0,
                     "topic " + topic +
                         (track.child_frame.empty() ? "" : " child frame " + track.child_frame) +
                         " has no messages");
  struct Row {
    double t;
    const Position* p;
  };
  std::vector<Row> rows;
  rows.reserve(track.positions.size());
  std::size_t unstamped = 0;
  for (const Position& p : track.positions) {
    if (p.stamp == 0) ++unstamped;
    rows.push_back({p.stamp == 0 ? p.received : p.stamp, &p});
  }
  std::size_t out_of_order = 0;
  for (std::size_t i = 1; i < rows.size(); ++i)
    out_of_order += rows[i].t < rows[i - 1].t;
  // Bags are in receive order; the log is in stamp order.
  std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.t < b.t; });

  PositionLog log;
  log.path = name;
  log.rows.reserve(rows.size());
  std::size_t repeated = 0, not_finite = 0;
  for (const Row& r : rows) {
    const Position& p = *r.p;
    if (!log.rows.empty() && r.t == log.rows.back().t) {
      const Position& before = *rows[&r - rows.data() - 1].p;
      if (p.x == before.x && p.y == before.y && (p.z == before.z || std::isnan(p.z + before.z))) {
        ++repeated;  // the same sample published twice (a latched or republished /tf)
        continue;
      }
      throw InputError(name, 0, 0,
                       topic + " messages " + std::to_string(before.index) + " and " +
                           std::to_string(p.index) + " have the same time " + seconds(r.t) +
                           " and different positions; times must strictly increase");
    }
    Measurement m;
    m.t = r.t;
    const Vec2 z(p.x, p.y);
    if (z.allFinite())
      m.z = z;
    else {
      m.has_position = false;
      ++not_finite;
    }
    log.rows.push_back(m);
    log.line.push_back(p.index);
    log.up.push_back(p.z);
  }

  std::string read = "read as " + track.format + " topic " + topic + " (" + track.topic.type;
  if (!track.frame.empty()) read += ", frame " + track.frame;
  if (!track.child_frame.empty()) read += ", child frame " + track.child_frame;
  read += "): pe = x, pn = y, pu = z (REP-103: a world frame is east-north-up)";
  log.notes.push_back(read);
  if (is_transform(track.topic.type) && track.topic.child_frames.size() > 1) {
    std::string others;
    for (const std::string& c : track.topic.child_frames)
      if (c != track.child_frame) others += (others.empty() ? "" : ", ") + c;
    log.notes.push_back("other child frames of " + topic + ": " + others + " (--child-frame NAME)");
  }
  const std::size_t n = track.frame.size();
  if (n >= 4 && track.frame.compare(n - 4, 4, "_ned") == 0)
    log.notes.push_back("frame " + track.frame +
                        " is north-east-down by its name (REP-103), but is read as x, y, z = "
                        "pe, pn, pu: convert the bag, or expect east and north swapped");
  if (unstamped)
    log.notes.push_back(std::to_string(unstamped) +
                        " messages with a zero header.stamp: timed by when the bag received them");
  if (out_of_order)
    log.notes.push_back(std::to_string(out_of_order) +
                        " messages recorded out of stamp order: put in stamp order");
  if (repeated)
    log.notes.push_back(std::to_string(repeated) +
                        " messages repeated at the same stamp and position: dropped");
  if (not_finite)
    log.notes.push_back(std::to_string(not_finite) +
                        " messages without a finite position: gap rows");
  return log;
}

std::string topic_table(const std::vector<Topic>& topics) {
  std::size_t wide = 5, wide_type = 4;
  for (const Topic& t : topics) {
    wide = std::max(wide, t.name.size());
    wide_type = std::max(wide_type, t.type.size());
  }
  char buf[64];
  std::string out = "topic" + std::string(wide - 5 + 2, ' ') + "type" +
                    std::string(wide_type - 4 + 2, ' ') + "messages  read\n";
  for (const Topic& t : topics) {
    std::snprintf(buf, sizeof buf, "%8zu", t.count);
    out += t.name + std::string(wide - t.name.size() + 2, ' ') + t.type +
           std::string(wide_type - t.type.size() + 2, ' ') + buf + "  " +
           (is_read(t.type) ? "yes" : "no") + "\n";
    if (!t.child_frames.empty()) {
      std::string frames;
      for (const std::string& c : t.child_frames)
        frames += (frames.empty() ? "" : ", ") + c;
      out += "  child frames (--child-frame): " + frames + "\n";
    }
  }
  if (topics.empty()) out += "(no topics)\n";
  return out;
}

}  // namespace bag
}  // namespace tsp
