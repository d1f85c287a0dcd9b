// The ROS 2 bag reader on .db3 files written here (rosbag2's sqlite3 schema,
// messages CDR-encoded field by field by tests/support/ros2_bag.hpp, in
// little and big endian), checked value for value against what was written,
// and on damaged bags, each with its one message.
#include "io/rosbag2.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <string>

#include "../support/ros2_bag.hpp"
#include "../support/tool_runner.hpp"
#include "core/error.hpp"
#include "io/log_formats.hpp"

namespace tsp {
namespace {

namespace fs = std::filesystem;
using testing::Ros2Bag;
using testing::Tf;

// The message of the InputError `f` throws ("" if none).
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

class Rosbag2 : public ::testing::Test {
 protected:
  // A bag of each read type and one other, in the folder `bag/` as rosbag2 lays it out.
  std::string write_bag(bool big_endian) {
    fs::create_directories(dir / "bag");
    testing::spit(dir / "bag" / "metadata.yaml", "rosbag2_bagfile_information:\n  version: 5\n");
    const std::string db3 = (dir / "bag" / "bag_0.db3").string();
    Ros2Bag b(db3);
    const int pose = b.topic("/pose", "geometry_msgs/msg/PoseStamped");
    const int point = b.topic("/point", "geometry_msgs/msg/PointStamped");
    const int tf = b.topic("/tf", "tf2_msgs/msg/TFMessage");
    const int odom = b.topic("/odom", "nav_msgs/msg/Odometry");
    const int imu = b.topic("/imu", "sensor_msgs/msg/Imu");
    const int ts = b.topic("/marker", "geometry_msgs/msg/TransformStamped");
    const bool be = big_endian;
    // Received 0.25 s after each stamp; the third pose has no stamp.
    b.message(pose, 10'250'000'000, testing::pose_stamped(10, 0, "map", 1.5, -2.25, 3.0, be));
    b.message(pose, 10'750'000'000,
              testing::pose_stamped(10, 500'000'000, "map", 2.5, -3.25, 4.0, be));
    b.message(pose, 11'250'000'000, testing::pose_stamped(0, 0, "map", 3.5, -4.25, 5.0, be));
    b.message(point, 20'000'000'000, testing::point_stamped(20, 125'000'000, "odom", 7, 8, 9, be));
    b.message(point, 21'000'000'000,
              testing::point_stamped(21, 125'000'000, "odom", 7.5, 8, 9, be));
    b.message(tf, 30'000'000'000,
              testing::tf_message({{30, 0, "map", "base_link", 1, 2, 3},
                                   {30, 0, "base_link", "camera", 0.1, 0, 0.2}},
                                  be));
    b.message(tf, 31'000'000'000,
              testing::tf_message({{31, 0, "base_link", "camera", 0.1, 0, 0.2}}, be));
    b.message(tf, 32'000'000'000, testing::tf_message({{32, 0, "map", "base_link", 4, 5, 6}}, be));
    b.message(odom, 40'000'000'000, testing::odometry(40, 0, "odom", "base_link", -1, -2, -3, be));
    b.message(ts, 50'000'000'000,
              testing::transform_stamped({50, 0, "world", "drone", 11, 12, 13}, be));
    b.message(imu, 60'000'000'000, std::string(100, '\0'));
    return db3;
  }
  PositionLog read(const std::string& path, const std::string& topic,
                   const std::string& child = "") {
    LogReadOptions o;
    o.bag = {topic, child};
    return read_log(path, o);
  }

  testing::Scratch scratch{"tsp-rosbag2-test"};
  const fs::path dir = scratch.work();
};

TEST_F(Rosbag2, ReadsPoseStampedInEitherEndianAsWritten) {
  for (const bool big : {false, true}) {
    SCOPED_TRACE(big ? "big endian" : "little endian");
    const std::string db3 = write_bag(big);
    const PositionLog log = read(db3, "/pose");
    ASSERT_EQ(log.rows.size(), 3u);
    EXPECT_EQ(log.rows[0].t, 10.0);
    EXPECT_EQ(log.rows[1].t, 10.5);
    EXPECT_EQ(log.rows[2].t, 11.25);  // no stamp: the time the bag received it
    EXPECT_EQ(log.rows[0].z, Vec2(1.5, -2.25));
    EXPECT_EQ(log.rows[2].z, Vec2(3.5, -4.25));
    EXPECT_EQ(log.up, (std::vector<double>{3.0, 4.0, 5.0}));
    EXPECT_EQ(log.line, (std::vector<std::size_t>{1, 2, 3}));
    ASSERT_GE(log.notes.size(), 2u);
    EXPECT_EQ(log.notes[0],
              "read as ROS 2 bag topic /pose (geometry_msgs/msg/PoseStamped, frame map): pe = x, "
              "pn = y, pu = z (REP-103: a world frame is east-north-up)");
    EXPECT_EQ(log.notes[1],
              "1 messages with a zero header.stamp: timed by when the bag received them");
    fs::remove_all(dir / "bag");
  }
}

TEST_F(Rosbag2, ReadsTheFolderAsItsDb3) {
  write_bag(false);
  const PositionLog log = read((dir / "bag").string(), "/point");
  ASSERT_EQ(log.rows.size(), 2u);
  EXPECT_EQ(log.rows[0].t, 20.125);
  EXPECT_EQ(log.rows[1].z, Vec2(7.5, 8));
  EXPECT_EQ(log.up[1], 9.0);
}

TEST_F(Rosbag2, ReadsOdometryAndTransformStamped) {
  const std::string db3 = write_bag(true);
  const PositionLog odom = read(db3, "/odom");
  ASSERT_EQ(odom.rows.size(), 1u);
  EXPECT_EQ(odom.rows[0].t, 40.0);
  EXPECT_EQ(odom.rows[0].z, Vec2(-1, -2));
  EXPECT_EQ(odom.up[0], -3.0);
  EXPECT_NE(odom.notes[0].find("(nav_msgs/msg/Odometry, frame odom, child frame base_link)"),
            std::string::npos)
      << odom.notes[0];
  const PositionLog marker = read(db3, "/marker");
  ASSERT_EQ(marker.rows.size(), 1u);
  EXPECT_EQ(marker.rows[0].z, Vec2(11, 12));
  EXPECT_EQ(marker.up[0], 13.0);
}

TEST_F(Rosbag2, TfReadsTheChildFrameNamedOrTheFirstSeen) {
  const std::string db3 = write_bag(false);
  const PositionLog first = read(db3, "/tf");  // base_link, the first child frame
  ASSERT_EQ(first.rows.size(), 2u);
  EXPECT_EQ(first.rows[0].t, 30.0);
  EXPECT_EQ(first.rows[1].t, 32.0);
  EXPECT_EQ(first.rows[1].z, Vec2(4, 5));
  EXPECT_EQ(first.notes[1], "other child frames of /tf: camera (--child-frame NAME)");
  const PositionLog camera = read(db3, "/tf", "camera");
  ASSERT_EQ(camera.rows.size(), 2u);
  EXPECT_EQ(camera.rows[0].z, Vec2(0.1, 0));
  EXPECT_EQ(camera.up[0], 0.2);
  EXPECT_EQ(error_of([&] { read(db3, "/tf", "gimbal"); }),
            db3 + ": no child frame gimbal on /tf (--child-frame NAME); it has: base_link, camera");
}

TEST_F(Rosbag2, ListsTopicsWithTypesCountsAndChildFrames) {
  const std::string db3 = write_bag(false);
  const std::vector<bag::Topic> topics = rosbag2::topics(db3);
  ASSERT_EQ(topics.size(), 6u);
  EXPECT_EQ(topics[0].name, "/imu");  // by name
  EXPECT_EQ(topics[4].name, "/pose");
  EXPECT_EQ(topics[4].type, "geometry_msgs/msg/PoseStamped");
  EXPECT_EQ(topics[4].count, 3u);
  EXPECT_EQ(topics[1].child_frames, (std::vector<std::string>{"drone"}));  // /marker
  EXPECT_EQ(topics[5].name, "/tf");
  EXPECT_EQ(topics[5].child_frames, (std::vector<std::string>{"base_link", "camera"}));
  const std::string table = bag::topic_table(topics);
  // Columns as wide as the longest name (/marker) and type (TransformStamped's), two apart.
  EXPECT_EQ(table.substr(0, table.find('\n') + 1),
            "topic    type" + std::string(34 - 4 + 2, ' ') + "messages  read\n");
  EXPECT_NE(table.find("\n/pose    geometry_msgs/msg/PoseStamped" + std::string(34 - 29 + 2, ' ') +
                       "       3  yes\n"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("\n/imu     sensor_msgs/msg/Imu" + std::string(34 - 19 + 2, ' ') +
                       "       1  no\n"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("  child frames (--child-frame): base_link, camera\n"), std::string::npos);
}

TEST_F(Rosbag2, MissingTopicUnknownTypeAndAnOpenChoiceEachSaySo) {
  const std::string db3 = write_bag(false);
  EXPECT_EQ(error_of([&] { read(db3, "/gps"); }),
            db3 +
                ": no topic /gps in the bag (--topic NAME); it has: /imu (sensor_msgs/msg/Imu), "
                "/marker (geometry_msgs/msg/TransformStamped), /odom (nav_msgs/msg/Odometry), "
                "/point (geometry_msgs/msg/PointStamped), /pose "
                "(geometry_msgs/msg/PoseStamped), /tf (tf2_msgs/msg/TFMessage)");
  EXPECT_EQ(error_of([&] { read(db3, "/imu"); }),
            db3 +
                ": topic /imu is sensor_msgs/msg/Imu, a message type tsp does not read "
                "(geometry_msgs/PoseStamped, PointStamped, TransformStamped, "
                "tf2_msgs/TFMessage or nav_msgs/Odometry)");
  EXPECT_EQ(error_of([&] { read(db3, ""); }),
            db3 +
                ": the bag has 5 topics tsp can read (/marker, /odom, /point, /pose, /tf): name "
                "one with --topic NAME");
}

TEST_F(Rosbag2, TheOneReadableTopicIsTheDefault) {
  const std::string db3 = (dir / "one.db3").string();
  {
    Ros2Bag b(db3);
    const int imu = b.topic("/imu", "sensor_msgs/msg/Imu");
    const int pose = b.topic("/drone/pose", "geometry_msgs/msg/PoseStamped");
    b.message(imu, 1, std::string(8, '\0'));
    b.message(pose, 2, testing::pose_stamped(5, 0, "map", 1, 2, 3));
  }
  const PositionLog log = read_log(db3);  // auto: recognised, and the topic found
  ASSERT_EQ(log.rows.size(), 1u);
  EXPECT_EQ(log.rows[0].z, Vec2(1, 2));
  // From bytes too (a truth file is parsed from its text), named as the file.
  const std::string bytes = testing::slurp(db3);
  const PositionLog parsed = parse_log(bytes, "truth.db3");
  EXPECT_EQ(parsed.rows[0].z, Vec2(1, 2));
  EXPECT_EQ(parsed.path, "truth.db3");
}

TEST_F(Rosbag2, ADatabaseCutShortSaysSo) {
  const std::string db3 = write_bag(false);
  const std::string bytes = testing::slurp(db3);
  const std::string cut = (dir / "cut.db3").string();
  testing::spit(cut, bytes.substr(0, bytes.size() / 2));
  EXPECT_EQ(error_of([&] { read(cut, "/pose"); }),
            cut + ": a ROS 2 bag's database cut short: " + std::to_string(bytes.size() / 2) +
                " bytes of the " + std::to_string(bytes.size()) + " its header counts");
  testing::spit(cut, bytes.substr(0, 50));
  EXPECT_EQ(error_of([&] { read(cut, "/pose"); }),
            cut +
                ": a ROS 2 bag's database cut short: 50 bytes, less than SQLite's 100-byte "
                "header");
}

TEST_F(Rosbag2, AMessageCutShortOrNotCdrSaysWhich) {
  const std::string db3 = (dir / "short.db3").string();
  {
    Ros2Bag b(db3);
    const int pose = b.topic("/pose", "geometry_msgs/msg/PoseStamped");
    const int point = b.topic("/point", "geometry_msgs/msg/PointStamped");
    b.message(pose, 1, testing::pose_stamped(1, 0, "map", 1, 2, 3));
    // encapsulation 4 + stamp 8 + frame 4+4 ("map\0"): x at byte 20 (8-aligned from the
    // encapsulation's end), y at 28; cut at 30.
    b.message(pose, 2, testing::pose_stamped(2, 0, "map", 1, 2, 3).substr(0, 30));
    std::string xcdr2 = testing::point_stamped(1, 0, "map", 1, 2, 3);
    xcdr2[1] = '\x07';
    b.message(point, 3, xcdr2);
  }
  EXPECT_EQ(error_of([&] { read(db3, "/pose"); }),
            db3 +
                ": message 2 of /pose: CDR data ends at byte 30, 8 more expected at byte 28: "
                "the message is cut short or not this type");
  EXPECT_EQ(error_of([&] { read(db3, "/point"); }),
            db3 +
                ": message 1 of /point: CDR encapsulation 0x0007 is not read (plain CDR only: "
                "0x0000 big endian, 0x0001 little endian)");
}

TEST_F(Rosbag2, NotABagAndMcapFoldersAreRefused) {
  const std::string other = (dir / "other.db3").string();
  {
    sqlite3* db = nullptr;
    sqlite3_open(other.c_str(), &db);
    sqlite3_exec(db, "CREATE TABLE t(x INTEGER); INSERT INTO t VALUES(1);", nullptr, nullptr,
                 nullptr);
    sqlite3_close(db);
  }
  EXPECT_EQ(error_of([&] { read(other, "/pose"); }),
            other +
                ": an SQLite database without rosbag2's topics and messages tables: not a "
                "ROS 2 bag (sqlite: no such table: topics)");
  fs::create_directories(dir / "mcap");
  testing::spit(dir / "mcap" / "mcap_0.mcap", "\x89MCAP0\r\n");
  EXPECT_EQ(error_of([&] { read((dir / "mcap").string(), "/pose"); }),
            (dir / "mcap").string() +
                ": a ROS 2 bag in MCAP storage, which tsp does not read: `ros2 bag convert` it to "
                "sqlite3 storage (a .db3)");
}

TEST_F(Rosbag2, TwoPositionsAtOneStampAreAnErrorARepeatIsDropped) {
  const std::string db3 = (dir / "twice.db3").string();
  {
    Ros2Bag b(db3);
    const int pose = b.topic("/pose", "geometry_msgs/msg/PoseStamped");
    const int point = b.topic("/point", "geometry_msgs/msg/PointStamped");
    b.message(pose, 1, testing::pose_stamped(1, 0, "map", 1, 2, 3));
    b.message(pose, 2, testing::pose_stamped(1, 0, "map", 1, 2, 3));
    b.message(pose, 3, testing::pose_stamped(3, 0, "map", 1, 2, 3));
    b.message(pose, 4, testing::pose_stamped(2, 0, "map", 1, 2, 3));  // out of stamp order
    b.message(point, 1, testing::point_stamped(1, 0, "map", 1, 2, 3));
    b.message(point, 2, testing::point_stamped(1, 0, "map", 1, 2.5, 3));
  }
  const PositionLog log = read(db3, "/pose");
  ASSERT_EQ(log.rows.size(), 3u);
  EXPECT_EQ(log.rows[1].t, 2.0);
  EXPECT_EQ(log.line, (std::vector<std::size_t>{1, 4, 3}));
  EXPECT_EQ(log.notes[1], "1 messages recorded out of stamp order: put in stamp order");
  EXPECT_EQ(log.notes[2], "1 messages repeated at the same stamp and position: dropped");
  EXPECT_EQ(error_of([&] { read(db3, "/point"); }),
            db3 +
                ": /point messages 1 and 2 have the same time 1.000000000 s and different "
                "positions; times must strictly increase");
}

}  // namespace
}  // namespace tsp
