#pragma once
// ROS 2 bags in rosbag2's SQLite storage (a folder with metadata.yaml and a
// .db3): the topics and messages tables read through sqlite3 (Debian's
// libsqlite3-dev), each message's CDR bytes decoded here for the types of
// bag::read_types() (plain CDR, little or big endian, with its alignment).
// MCAP storage (rosbag2's default since Iron) is not read: no Debian package
// reads it; `ros2 bag convert` turns an MCAP bag into a sqlite3 one.
//
//   const bag::Track track = rosbag2::read(rosbag2::database_in("flight/"), {});

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "io/rosbag.hpp"

namespace tsp::rosbag2 {

/// True when `bytes` begin as an SQLite 3 database does.
bool is_database(std::string_view bytes);

/// The .db3 of the bag folder `folder` (InputError when it has none, holds
/// MCAP instead, or is split over several files).
std::string database_in(const std::string& folder);

/// The bag's topics with their types and message counts (and the child
/// frames of its transform topics). Throws InputError naming `name` (empty:
/// `path`) for a
/// database cut short or damaged, or one without rosbag2's tables.
std::vector<bag::Topic> topics(const std::string& path, const std::string& name = {});

/// The positions of the topic `want` picks (bag::choose_topic). Throws
/// InputError for a missing topic, an unknown message type, a message that
/// is not CDR or is cut short, a damaged database.
bag::Track read(const std::string& path, const BagSelection& want, const std::string& name = {});

/// Reads CDR, the serialization of ROS 2 messages: a 4-byte encapsulation
/// header (0x0000 big endian, 0x0001 little endian), then each primitive
/// aligned to its size, counted from the end of the header. Throws
/// InputError "`where`: ..." when the bytes end early or the encapsulation
/// is another.
class CdrReader {
 public:
  CdrReader(std::string_view bytes, std::string where);
  double f64() { return get<double>(); }
  std::uint32_t u32() { return get<std::uint32_t>(); }
  std::int32_t i32() { return get<std::int32_t>(); }
  std::string string();

 private:
  template <typename T>
  T get();
  void need(std::size_t n) const;
  std::string_view bytes_;
  std::string where_;
  std::size_t at_ = 4;
  bool big_ = false;
};

}  // namespace tsp::rosbag2
