#include "io/rosbag1.hpp"

#include <console_bridge/console.h>
#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include "core/error.hpp"

namespace tsp::rosbag1 {

namespace {

constexpr std::string_view kMagic = "#ROSBAG V2.0\n";

// The bag header record's index_pos: where the index (connections and chunk
// infos) starts. rosbag writes it on close; a bag cut short has lost the
// index, one never closed has 0. Returns 0 when the field is not found.
std::uint64_t index_pos(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  const auto u32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (int i = 3; i >= 0; --i)
      v = (v << 8) | static_cast<unsigned char>(head[at + static_cast<std::size_t>(i)]);
    return v;
  };
  std::size_t at = kMagic.size();
  if (head.size() < at + 4) return 0;
  const std::size_t end = std::min<std::size_t>(head.size(), at + 4 + u32(at));
  for (at += 4; at + 4 <= end;) {
    const std::size_t len = u32(at);
    const std::string_view field(head.data() + at + 4, std::min(len, end - at - 4));
    if (field.size() == 10 + 8 && field.substr(0, 10) == "index_pos=") {
      std::uint64_t v = 0;
      for (int i = 7; i >= 0; --i)
        v = (v << 8) | static_cast<unsigned char>(field[10 + static_cast<std::size_t>(i)]);
      return v;
    }
    at += 4 + len;
  }
  return 0;
}

// Opens the bag, each failure one InputError: a missing index says how the
// bag came to lose it and how it is rebuilt.
void open(rosbag::Bag& b, const std::string& file, const std::string& path) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (ec) throw InputError(path, 0, 0, "cannot read the file (" + ec.message() + ")");
  // rosbag's own warnings would be lines besides the one error message.
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
  const std::uint64_t index = index_pos(file);
  if (index == 0)
    throw InputError(path, 0, 0,
                     "ROS 1 bag never closed (no index): `rosbag reindex` rebuilds the index from "
                     "the messages");
  if (index >= size)
    throw InputError(path, 0, 0,
                     "ROS 1 bag cut short: its index at byte " + std::to_string(index) +
                         " is past the end (" + std::to_string(size) +
                         " bytes); `rosbag reindex` rebuilds it from the messages left");
  try {
    b.open(file, rosbag::bagmode::Read);
  } catch (const rosbag::BagIOException& e) {
    // The index itself cut short: the reads past the end fail.
    throw InputError(path, 0, 0,
                     std::string("ROS 1 bag cut short or damaged (rosbag: ") + e.what() + ")");
  } catch (const rosbag::BagException& e) {
    throw InputError(path, 0, 0,
                     std::string("not a readable ROS 1 bag (rosbag: ") + e.what() + ")");
  }
}

// The child frames and translations of one transform message.
struct Transform {
  std::string child;
  double x, y, z;
  double stamp;
  std::string frame;
};

double seconds(const ros::Time& t) {
  return t.isZero() ? 0.0 : t.toSec();
}

template <typename T>
boost::shared_ptr<T> as(const rosbag::MessageInstance& m, const std::string& path,
                        std::size_t index) {
  boost::shared_ptr<T> msg;
  try {
    msg = m.instantiate<T>();
  } catch (const std::exception& e) {
    throw InputError(path, 0, 0,
                     "message " + std::to_string(index) + " of " + m.getTopic() +
                         " cannot be read (" + e.what() + "): the bag is damaged");
  }
  if (!msg)
    throw InputError(path, 0, 0,
                     "topic " + m.getTopic() + " is " + m.getDataType() + " with definition md5 " +
                         m.getMD5Sum() + ", not the " + ros::message_traits::DataType<T>::value() +
                         " tsp reads (md5 " + ros::message_traits::MD5Sum<T>::value() + ")");
  return msg;
}

std::vector<Transform> transforms(const rosbag::MessageInstance& m, const std::string& path,
                                  std::size_t index) {
  std::vector<Transform> out;
  const auto one = [&](const geometry_msgs::TransformStamped& t) {
    const geometry_msgs::Vector3& v = t.transform.translation;
    out.push_back({t.child_frame_id, v.x, v.y, v.z, seconds(t.header.stamp), t.header.frame_id});
  };
  if (m.getDataType() == "geometry_msgs/TransformStamped")
    one(*as<geometry_msgs::TransformStamped>(m, path, index));
  else {  // tf2_msgs/TFMessage, or tf/tfMessage: the same message under its old name
    const auto msg = as<tf2_msgs::TFMessage>(m, path, index);  // held: the loop reads into it
    for (const geometry_msgs::TransformStamped& t : msg->transforms)
      one(t);
  }
  return out;
}

std::vector<bag::Topic> list(const rosbag::Bag& b) {
  std::map<std::string, bag::Topic> by_name;
  rosbag::View all(b);
  for (const rosbag::ConnectionInfo* c : all.getConnections()) {
    bag::Topic& t = by_name[c->topic];
    t.name = c->topic;
    t.type = c->datatype;
  }
  for (auto& [name, t] : by_name)
    t.count = rosbag::View(b, rosbag::TopicQuery(name)).size();
  std::vector<bag::Topic> out;
  for (auto& [name, t] : by_name)
    out.push_back(std::move(t));
  return out;
}

// The child frames of a transform topic, in the order seen (a pass over its messages).
void find_child_frames(const rosbag::Bag& b, const std::string& path, bag::Topic& t) {
  if (!bag::is_transform(t.type)) return;
  std::size_t index = 0;
  for (const rosbag::MessageInstance& m : rosbag::View(b, rosbag::TopicQuery(t.name)))
    for (const Transform& tf : transforms(m, path, ++index))
      if (std::find(t.child_frames.begin(), t.child_frames.end(), tf.child) == t.child_frames.end())
        t.child_frames.push_back(tf.child);
}

// A chunk rosbag cannot read (damaged, or compressed wrongly): one InputError.
template <typename F>
auto reading(const std::string& path, F f) {
  try {
    return f();
  } catch (const rosbag::BagException& e) {
    throw InputError(path, 0, 0, std::string("ROS 1 bag damaged (rosbag: ") + e.what() + ")");
  }
}

bag::Track read_track(const rosbag::Bag& b, const BagSelection& want, const std::string& path) {
  const std::vector<bag::Topic> all = list(b);
  bag::Track track;
  track.format = "ROS 1 bag";
  track.topic = bag::choose_topic(all, want, path);
  find_child_frames(b, path, track.topic);  // of the chosen topic only: a bag's /tf is large
  const std::string& type = track.topic.type;
  if (bag::is_transform(type)) bag::choose_child_frame(track, want, path);
  rosbag::View view(b, rosbag::TopicQuery(track.topic.name));
  std::size_t index = 0;
  for (const rosbag::MessageInstance& m : view) {
    ++index;
    const double received = m.getTime().toSec();
    const auto add = [&](double stamp, double x, double y, double z, const std::string& frame) {
      if (track.positions.empty()) track.frame = frame;
      track.positions.push_back({stamp, received, x, y, z, index});
    };
    if (type == "geometry_msgs/PoseStamped") {
      const auto p = as<geometry_msgs::PoseStamped>(m, path, index);
      add(seconds(p->header.stamp), p->pose.position.x, p->pose.position.y, p->pose.position.z,
          p->header.frame_id);
    } else if (type == "geometry_msgs/PointStamped") {
      const auto p = as<geometry_msgs::PointStamped>(m, path, index);
      add(seconds(p->header.stamp), p->point.x, p->point.y, p->point.z, p->header.frame_id);
    } else if (type == "nav_msgs/Odometry") {
      const auto o = as<nav_msgs::Odometry>(m, path, index);
      if (track.positions.empty()) track.child_frame = o->child_frame_id;
      const geometry_msgs::Point& p = o->pose.pose.position;
      add(seconds(o->header.stamp), p.x, p.y, p.z, o->header.frame_id);
    } else {
      for (const Transform& t : transforms(m, path, index))
        if (t.child == track.child_frame) add(t.stamp, t.x, t.y, t.z, t.frame);
    }
  }
  return track;
}

}  // namespace

bool is_bag(std::string_view bytes) {
  return bytes.substr(0, kMagic.size()) == kMagic;
}

std::vector<bag::Topic> topics(const std::string& file, const std::string& name) {
  const std::string& path = name.empty() ? file : name;
  rosbag::Bag b;
  open(b, file, path);
  return reading(path, [&] {
    std::vector<bag::Topic> topics = list(b);
    for (bag::Topic& t : topics)
      find_child_frames(b, path, t);
    return topics;
  });
}

bag::Track read(const std::string& file, const BagSelection& want, const std::string& name) {
  const std::string& path = name.empty() ? file : name;
  rosbag::Bag b;
  open(b, file, path);
  return reading(path, [&] { return read_track(b, want, path); });
}

}  // namespace tsp::rosbag1
