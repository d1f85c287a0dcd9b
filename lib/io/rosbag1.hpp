#pragma once
// ROS 1 bags (format 2.0), read through Debian's rosbag_storage
// (librosbag-storage-dev: rosbag::Bag and rosbag::View) and the ROS message
// headers of libgeometry-msgs-dev, libnav-msgs-dev and libtf2-msgs-dev.
// Built as C++17 in its own target: ROS 1's generated message headers use
// std::allocator<void>::rebind, gone in C++20.
//
//   if (rosbag1::is_bag(bytes)) {
//     const bag::Track track = rosbag1::read(path, {.topic = "/odom"});
//     const PositionLog log = bag::track_log(track, path);
//   }

#include <string>
#include <string_view>
#include <vector>

#include "io/rosbag.hpp"

namespace tsp::rosbag1 {

/// True when `bytes` begin as a ROS 1 bag 2.0 does ("#ROSBAG V2.0\n").
bool is_bag(std::string_view bytes);

/// The bag's topics with their types and message counts (and the child
/// frames of its transform topics). Throws InputError naming `name` (empty:
/// `path`) for a
/// bag that is cut short or was never closed (no index), or that rosbag
/// cannot read.
std::vector<bag::Topic> topics(const std::string& path, const std::string& name = {});

/// The positions of the topic `want` picks (bag::choose_topic), from the bag
/// at `path`. Throws InputError for a missing topic, an unknown message type,
/// a message whose definition differs from the type's, a cut-short bag.
bag::Track read(const std::string& path, const BagSelection& want, const std::string& name = {});

}  // namespace tsp::rosbag1
