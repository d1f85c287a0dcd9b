#pragma once
// What the ROS 1 (lib/io/rosbag1.hpp) and ROS 2 (lib/io/rosbag2.hpp) bag
// readers share: the topic a user picks, the positions a topic's messages
// hold, and how they become a PositionLog. Plain C++17 types only: the ROS 1
// reader is built as C++17 (ROS 1's generated message headers do not compile
// as C++20).

#include <cstddef>
#include <string>
#include <vector>

#include "core/measurement.hpp"

namespace tsp {

/// Which topic of a bag makes the log (Rosbag1Format, Rosbag2Format).
struct BagSelection {
  /// The topic, "/odom". Empty: the bag's one topic of a type tsp reads.
  std::string topic{};
  /// For a transform topic (/tf): the child frame whose translation is read.
  /// Empty: the first child frame the topic holds.
  std::string child_frame{};
};

namespace bag {

/// One topic of a bag, as --list-topics shows it.
struct Topic {
  std::string name, type;
  std::size_t count = 0;                    ///< messages
  std::vector<std::string> child_frames{};  ///< of a transform topic, in order seen
};

/// One message's position: x, y, z as the message has them.
struct Position {
  double stamp = 0;     ///< header.stamp [s]; 0 when the message left it unset
  double received = 0;  ///< when the bag recorded it [s]
  double x = 0, y = 0, z = 0;
  std::size_t index = 0;  ///< 1-based, among the topic's messages
};

/// The positions of the chosen topic, before they are a PositionLog.
struct Track {
  std::string format;  ///< "ROS 1 bag", "ROS 2 bag"
  Topic topic;
  std::string frame;        ///< header.frame_id of the first message
  std::string child_frame;  ///< of a transform topic, or of an Odometry
  std::vector<Position> positions;
};

/// The message types a position is read from, ROS 1 spelling
/// ("geometry_msgs/PoseStamped"); ROS 2's "geometry_msgs/msg/PoseStamped"
/// is the same type.
const std::vector<std::string>& read_types();
/// `type` without ROS 2's "/msg/": "nav_msgs/msg/Odometry" -> "nav_msgs/Odometry".
std::string ros1_type(const std::string& type);
/// True for tf2_msgs/TFMessage (and ROS 1's older tf/tfMessage) and
/// geometry_msgs/TransformStamped: the topics --child-frame picks in.
bool is_transform(const std::string& type);

/// The topic `want` names, or the bag's one topic of a read type; throws
/// InputError (file `name`) for a missing topic, an unknown type or a choice
/// the bag leaves open, listing what it has.
const Topic& choose_topic(const std::vector<Topic>& topics, const BagSelection& want,
                          const std::string& name);

/// Sets track.child_frame of a transform topic: the one `want` names, or
/// the first of track.topic.child_frames; throws InputError (file `name`)
/// naming the frames there are when it is not among them.
void choose_child_frame(Track& track, const BagSelection& want, const std::string& name);

/// The log of `track` (the file `name`): t = header.stamp, or the receive
/// time where the stamp is zero; pe, pn, pu = x, y, z (REP-103: a world
/// frame is east-north-up); in stamp order, a message repeated at the same
/// stamp dropped, two positions at one stamp an error. The notes say what
/// was read and how it was timed.
PositionLog track_log(const Track& track, const std::string& name);

/// The --list-topics table: per topic its type, messages and child frames.
std::string topic_table(const std::vector<Topic>& topics);

}  // namespace bag
}  // namespace tsp
