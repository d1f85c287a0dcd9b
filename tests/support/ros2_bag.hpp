#pragma once
// A ROS 2 bag written by the tests: rosbag2's sqlite3 schema, and messages
// CDR-encoded here from the ROS 2 message definitions, field by field, in
// little or big endian, so the reader is checked against bytes it did not
// make.

#include <sqlite3.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace tsp::testing {

// CDR: the encapsulation header, then each primitive aligned to its size
// from the header's end.
class Cdr {
 public:
  explicit Cdr(bool big_endian = false) : big_(big_endian) {
    bytes_ = std::string("\0", 1) + (big_ ? '\0' : '\1') + std::string("\0\0", 2);
  }
  template <typename T>
  Cdr& put(T v) {
    while ((bytes_.size() - 4) % sizeof(T))
      bytes_ += '\0';
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (big_ != (std::endian::native == std::endian::big)) std::reverse(b, b + sizeof(T));
    bytes_.append(reinterpret_cast<const char*>(b), sizeof(T));
    return *this;
  }
  Cdr& str(const std::string& s) {
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size() + 1));
    bytes_ += s;
    bytes_ += '\0';
    return *this;
  }
  // std_msgs/Header: builtin_interfaces/Time stamp {int32 sec, uint32 nanosec}, frame_id.
  Cdr& header(std::int32_t sec, std::uint32_t nanosec, const std::string& frame) {
    return put(sec).put(nanosec).str(frame);
  }
  Cdr& doubles(std::initializer_list<double> v) {
    for (double d : v)
      put(d);
    return *this;
  }
  const std::string& bytes() const { return bytes_; }

 private:
  bool big_;
  std::string bytes_;
};

inline std::string pose_stamped(std::int32_t sec, std::uint32_t ns, const std::string& frame,
                                double x, double y, double z, bool big = false) {
  return Cdr(big).header(sec, ns, frame).doubles({x, y, z, 0, 0, 0, 1}).bytes();
}
inline std::string point_stamped(std::int32_t sec, std::uint32_t ns, const std::string& frame,
                                 double x, double y, double z, bool big = false) {
  return Cdr(big).header(sec, ns, frame).doubles({x, y, z}).bytes();
}
struct Tf {
  std::int32_t sec;
  std::uint32_t ns;
  std::string frame, child;
  double x, y, z;
};
inline void transform(Cdr& c, const Tf& t) {
  c.header(t.sec, t.ns, t.frame).str(t.child).doubles({t.x, t.y, t.z, 0, 0, 0, 1});
}
// tf2_msgs/TFMessage: sequence<geometry_msgs/TransformStamped>.
inline std::string tf_message(const std::vector<Tf>& tfs, bool big = false) {
  Cdr c(big);
  c.put<std::uint32_t>(static_cast<std::uint32_t>(tfs.size()));
  for (const Tf& t : tfs)
    transform(c, t);
  return c.bytes();
}
inline std::string transform_stamped(const Tf& t, bool big = false) {
  Cdr c(big);
  transform(c, t);
  return c.bytes();
}
// nav_msgs/Odometry: header, child_frame_id, PoseWithCovariance, TwistWithCovariance.
inline std::string odometry(std::int32_t sec, std::uint32_t ns, const std::string& frame,
                            const std::string& child, double x, double y, double z,
                            bool big = false) {
  Cdr c(big);
  c.header(sec, ns, frame).str(child).doubles({x, y, z, 0, 0, 0, 1});
  for (int i = 0; i < 36; ++i)
    c.put(0.0);
  c.doubles({1, 2, 3, 4, 5, 6});
  for (int i = 0; i < 36; ++i)
    c.put(0.0);
  return c.bytes();
}

// rosbag2's sqlite3 storage (schema of Humble), one topic and message at a time.
class Ros2Bag {
 public:
  explicit Ros2Bag(const std::string& path) {
    if (sqlite3_open(path.c_str(), &db_) != SQLITE_OK) throw std::runtime_error("sqlite open");
    exec(
        "CREATE TABLE schema(schema_version INTEGER PRIMARY KEY,ros_distro TEXT NOT NULL);"
        "INSERT INTO schema VALUES(3,'humble');"
        "CREATE TABLE metadata(id INTEGER PRIMARY KEY,metadata_version INTEGER NOT NULL,"
        "metadata TEXT NOT NULL);"
        "CREATE TABLE topics(id INTEGER PRIMARY KEY,name TEXT NOT NULL,type TEXT NOT NULL,"
        "serialization_format TEXT NOT NULL,offered_qos_profiles TEXT NOT NULL);"
        "CREATE TABLE messages(id INTEGER PRIMARY KEY,topic_id INTEGER NOT NULL,"
        "timestamp INTEGER NOT NULL,data BLOB NOT NULL);"
        "CREATE INDEX timestamp_idx ON messages (timestamp ASC);");
  }
  ~Ros2Bag() { sqlite3_close(db_); }
  Ros2Bag(const Ros2Bag&) = delete;
  Ros2Bag& operator=(const Ros2Bag&) = delete;

  int topic(const std::string& name, const std::string& type,
            const std::string& serialization = "cdr") {
    ++topics_;
    exec("INSERT INTO topics VALUES(" + std::to_string(topics_) + ",'" + name + "','" + type +
         "','" + serialization + "','')");
    return topics_;
  }
  void message(int topic, std::int64_t received_ns, const std::string& data) {
    sqlite3_stmt* s = nullptr;
    sqlite3_prepare_v2(db_, "INSERT INTO messages(topic_id,timestamp,data) VALUES(?,?,?)", -1, &s,
                       nullptr);
    sqlite3_bind_int(s, 1, topic);
    sqlite3_bind_int64(s, 2, received_ns);
    sqlite3_bind_blob(s, 3, data.data(), static_cast<int>(data.size()), SQLITE_TRANSIENT);
    const int rc = sqlite3_step(s);
    sqlite3_finalize(s);
    if (rc != SQLITE_DONE) throw std::runtime_error("sqlite insert");
  }

 private:
  void exec(const std::string& sql) {
    char* err = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
      const std::string what = err ? err : "?";
      sqlite3_free(err);
      throw std::runtime_error("sqlite: " + what);
    }
  }
  sqlite3* db_ = nullptr;
  int topics_ = 0;
};

}  // namespace tsp::testing
