#include "io/rosbag2.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <bit>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include "core/error.hpp"

namespace tsp::rosbag2 {

namespace fs = std::filesystem;

bool is_database(std::string_view bytes) {
  static constexpr std::string_view kMagic("SQLite format 3\0", 16);
  return bytes.substr(0, kMagic.size()) == kMagic;
}

std::string database_in(const std::string& folder) {
  std::vector<std::string> db3, mcap;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(folder, ec)) {
    const std::string ext = e.path().extension().string();
    if (ext == ".db3") db3.push_back(e.path().string());
    if (ext == ".mcap") mcap.push_back(e.path().string());
  }
  if (ec) throw InputError(folder, 0, 0, "cannot read the folder (" + ec.message() + ")");
  std::sort(db3.begin(), db3.end());
  if (db3.size() == 1) return db3.front();
  if (db3.size() > 1)
    throw InputError(folder, 0, 0,
                     "a ROS 2 bag split over " + std::to_string(db3.size()) +
                         " .db3 files: name one (" + fs::path(db3.front()).filename().string() +
                         ", ...), or join them with `ros2 bag convert`");
  if (!mcap.empty())
    throw InputError(folder, 0, 0,
                     "a ROS 2 bag in MCAP storage, which tsp does not read: `ros2 bag convert` "
                     "it to sqlite3 storage (a .db3)");
  throw InputError(folder, 0, 0, "a folder without a .db3 (a ROS 2 bag's sqlite3 storage)");
}

CdrReader::CdrReader(std::string_view bytes, std::string where)
    : bytes_(bytes), where_(std::move(where)) {
  if (bytes.size() < 4)
    throw InputError(where_, 0, 0,
                     "CDR data of " + std::to_string(bytes.size()) +
                         " bytes, shorter than its 4-byte encapsulation header");
  const unsigned kind =
      (static_cast<unsigned char>(bytes[0]) << 8) | static_cast<unsigned char>(bytes[1]);
  if (kind > 1) {
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%04x", kind);
    throw InputError(where_, 0, 0,
                     std::string("CDR encapsulation ") + hex +
                         " is not read (plain CDR only: 0x0000 big endian, 0x0001 little endian)");
  }
  big_ = kind == 0;
}

void CdrReader::need(std::size_t n) const {
  if (bytes_.size() < 4 || at_ + n > bytes_.size())
    throw InputError(where_, 0, 0,
                     "CDR data ends at byte " + std::to_string(bytes_.size()) + ", " +
                         std::to_string(n) + " more expected at byte " + std::to_string(at_) +
                         ": the message is cut short or not this type");
}

template <typename T>
T CdrReader::get() {
  at_ = 4 + (at_ - 4 + sizeof(T) - 1) / sizeof(T) * sizeof(T);  // aligned from the header's end
  need(sizeof(T));
  unsigned char b[sizeof(T)];
  std::memcpy(b, bytes_.data() + at_, sizeof(T));
  if (big_ != (std::endian::native == std::endian::big)) std::reverse(b, b + sizeof(T));
  at_ += sizeof(T);
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

std::string CdrReader::string() {
  const std::uint32_t n = u32();  // with its terminating NUL
  need(n);
  std::string s(bytes_.data() + at_, n ? n - 1 : 0);
  at_ += n;
  return s;
}

namespace {

// A read-only connection; each sqlite failure one InputError.
class Database {
 public:
  Database(const std::string& file, const std::string& name) : file_(file), path_(name) {
    check_length();
    if (sqlite3_open_v2(file.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK)
      fail("cannot open");
  }
  ~Database() { sqlite3_close(db_); }
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  [[noreturn]] void fail(const std::string& doing) const {
    const int code = db_ ? sqlite3_errcode(db_) : SQLITE_CANTOPEN;
    const std::string what = db_ ? sqlite3_errmsg(db_) : "out of memory";
    if (code == SQLITE_CORRUPT || code == SQLITE_NOTADB)
      throw InputError(path_, 0, 0,
                       "a ROS 2 bag's database, damaged or cut short (sqlite: " + what + ")");
    throw InputError(path_, 0, 0, doing + " the ROS 2 bag's database (sqlite: " + what + ")");
  }

  // One statement, its rows one step at a time.
  class Query {
   public:
    Query(const Database& db, const char* sql) : db_(db) {
      if (sqlite3_prepare_v2(db.db_, sql, -1, &s_, nullptr) != SQLITE_OK) {
        if (std::string(sqlite3_errmsg(db.db_)).find("no such") == 0)
          throw InputError(db.path_, 0, 0,
                           "an SQLite database without rosbag2's topics and messages tables: not "
                           "a ROS 2 bag (sqlite: " +
                               std::string(sqlite3_errmsg(db.db_)) + ")");
        db.fail("cannot query");
      }
    }
    ~Query() { sqlite3_finalize(s_); }
    Query(const Query&) = delete;
    Query& operator=(const Query&) = delete;
    void bind(int i, std::int64_t v) { sqlite3_bind_int64(s_, i, v); }
    bool step() {
      const int rc = sqlite3_step(s_);
      if (rc == SQLITE_ROW) return true;
      if (rc != SQLITE_DONE) db_.fail("cannot read");
      return false;
    }
    std::int64_t integer(int i) const { return sqlite3_column_int64(s_, i); }
    std::string text(int i) const {
      const unsigned char* t = sqlite3_column_text(s_, i);
      return t ? reinterpret_cast<const char*>(t) : "";
    }
    std::string_view blob(int i) const {
      const void* b = sqlite3_column_blob(s_, i);
      return {static_cast<const char*>(b), static_cast<std::size_t>(sqlite3_column_bytes(s_, i))};
    }

   private:
    const Database& db_;
    sqlite3_stmt* s_ = nullptr;
  };

 private:
  // A file shorter than the pages its header counts was cut short: said
  // before sqlite reads zeros for the missing pages.
  void check_length() const {
    std::ifstream in(file_, std::ios::binary);
    unsigned char h[100] = {};
    in.read(reinterpret_cast<char*>(h), sizeof h);
    if (in.gcount() < 100)
      throw InputError(path_, 0, 0,
                       "a ROS 2 bag's database cut short: " + std::to_string(in.gcount()) +
                           " bytes, less than SQLite's 100-byte header");
    const auto be = [&](int at, int n) {
      std::uint64_t v = 0;
      for (int i = 0; i < n; ++i)
        v = (v << 8) | h[at + i];
      return v;
    };
    const std::uint64_t page = be(16, 2) == 1 ? 65536 : be(16, 2);
    const std::uint64_t pages = be(28, 4);
    // The page count is valid only when its change counter matches (SQLite's file format).
    if (pages == 0 || be(24, 4) != be(92, 4)) return;
    const std::uintmax_t size = fs::file_size(file_);
    if (size < page * pages)
      throw InputError(path_, 0, 0,
                       "a ROS 2 bag's database cut short: " + std::to_string(size) +
                           " bytes of the " + std::to_string(page * pages) + " its header counts");
  }
  std::string file_, path_;  // opened, and named in messages
  sqlite3* db_ = nullptr;
};

struct TopicRow {
  bag::Topic topic;
  std::int64_t id;
  std::string serialization;
};

// One message's header: stamp and frame.
struct Header {
  double stamp;
  std::string frame;
};

Header header(CdrReader& cdr) {
  const std::int32_t sec = cdr.i32();
  const std::uint32_t nanosec = cdr.u32();
  std::string frame = cdr.string();
  return {static_cast<double>(sec) + static_cast<double>(nanosec) * 1e-9, std::move(frame)};
}

struct Transform {
  Header h;
  std::string child;
  double x, y, z;
};

Transform transform(CdrReader& cdr) {
  Transform t{header(cdr), cdr.string(), 0, 0, 0};
  t.x = cdr.f64();
  t.y = cdr.f64();
  t.z = cdr.f64();
  for (int i = 0; i < 4; ++i)
    cdr.f64();  // the rotation
  return t;
}

std::vector<Transform> transforms(CdrReader& cdr, const std::string& type) {
  if (bag::ros1_type(type) == "geometry_msgs/TransformStamped") return {transform(cdr)};
  std::vector<Transform> out;
  // Grown one by one: a damaged count runs out of bytes, not of memory.
  for (std::uint32_t n = cdr.u32(); out.size() < n;)
    out.push_back(transform(cdr));
  return out;
}

std::string where(const std::string& path, const std::string& topic, std::size_t index) {
  return path + ": message " + std::to_string(index) + " of " + topic;
}

std::vector<TopicRow> list(const Database& db) {
  std::vector<TopicRow> rows;
  {
    Database::Query q(db, "SELECT id, name, type, serialization_format FROM topics ORDER BY name");
    while (q.step())
      rows.push_back({{q.text(1), q.text(2)}, q.integer(0), q.text(3)});
  }
  {
    Database::Query q(db, "SELECT topic_id, COUNT(*) FROM messages GROUP BY topic_id");
    while (q.step())
      for (TopicRow& r : rows)
        if (r.id == q.integer(0)) r.topic.count = static_cast<std::size_t>(q.integer(1));
  }
  return rows;
}

// The child frames of a transform topic, in the order seen (a pass over its messages).
void find_child_frames(const Database& db, const std::string& path, TopicRow& r) {
  if (!bag::is_transform(r.topic.type) || r.serialization != "cdr") return;
  Database::Query q(db, "SELECT data FROM messages WHERE topic_id = ? ORDER BY timestamp, id");
  q.bind(1, r.id);
  for (std::size_t index = 1; q.step(); ++index) {
    CdrReader cdr(q.blob(0), where(path, r.topic.name, index));
    for (const Transform& t : transforms(cdr, r.topic.type))
      if (std::find(r.topic.child_frames.begin(), r.topic.child_frames.end(), t.child) ==
          r.topic.child_frames.end())
        r.topic.child_frames.push_back(t.child);
  }
}

}  // namespace

std::vector<bag::Topic> topics(const std::string& file, const std::string& name) {
  const std::string& path = name.empty() ? file : name;
  const Database db(file, path);
  std::vector<bag::Topic> out;
  for (TopicRow& r : list(db)) {
    find_child_frames(db, path, r);
    out.push_back(std::move(r.topic));
  }
  return out;
}

bag::Track read(const std::string& file, const BagSelection& want, const std::string& name) {
  const std::string& path = name.empty() ? file : name;
  const Database db(file, path);
  std::vector<TopicRow> rows = list(db);
  std::vector<bag::Topic> all;
  for (const TopicRow& r : rows)
    all.push_back(r.topic);
  bag::Track track;
  track.format = "ROS 2 bag";
  const std::string& chosen = bag::choose_topic(all, want, path).name;
  TopicRow& row = *std::find_if(rows.begin(), rows.end(),
                                [&](const TopicRow& r) { return r.topic.name == chosen; });
  find_child_frames(db, path, row);  // of the chosen topic only: a bag's /tf is large
  track.topic = row.topic;
  if (row.serialization != "cdr")
    throw InputError(
        path, 0, 0,
        "topic " + track.topic.name + " is serialized as '" + row.serialization + "', not cdr");
  const std::string type = bag::ros1_type(track.topic.type);
  if (bag::is_transform(type)) bag::choose_child_frame(track, want, path);
  Database::Query q(
      db, "SELECT timestamp, data FROM messages WHERE topic_id = ? ORDER BY timestamp, id");
  q.bind(1, row.id);
  for (std::size_t index = 1; q.step(); ++index) {
    const double received = static_cast<double>(q.integer(0)) * 1e-9;
    CdrReader cdr(q.blob(1), where(path, track.topic.name, index));
    const auto add = [&](const Header& h, double x, double y, double z) {
      if (track.positions.empty()) track.frame = h.frame;
      track.positions.push_back({h.stamp, received, x, y, z, index});
    };
    if (type == "geometry_msgs/PoseStamped" || type == "geometry_msgs/PointStamped") {
      const Header h = header(cdr);
      const double x = cdr.f64(), y = cdr.f64(), z = cdr.f64();
      add(h, x, y, z);
    } else if (type == "nav_msgs/Odometry") {
      const Header h = header(cdr);
      const std::string child = cdr.string();
      if (track.positions.empty()) track.child_frame = child;
      const double x = cdr.f64(), y = cdr.f64(), z = cdr.f64();
      add(h, x, y, z);
    } else {
      for (const Transform& t : transforms(cdr, type))
        if (t.child == track.child_frame) add(t.h, t.x, t.y, t.z);
    }
  }
  return track;
}

}  // namespace tsp::rosbag2
