// The ROS 1 bag reader on bags written here with rosbag::Bag (uncompressed,
// bz2 and lz4 chunks), checked value for value against the messages written,
// and on bags cut short, lacking the topic, or of another message type, each
// with its one message. C++17, as the reader (ROS 1's message headers).
#include "io/rosbag1.hpp"

#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>

#include "core/error.hpp"
#include "io/log_formats.hpp"

namespace tsp {
namespace {

namespace fs = std::filesystem;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

geometry_msgs::TransformStamped tf(double t, const std::string& frame, const std::string& child,
                                   double x, double y, double z) {
  geometry_msgs::TransformStamped m;
  m.header.stamp = ros::Time(t);
  m.header.frame_id = frame;
  m.child_frame_id = child;
  m.transform.translation.x = x;
  m.transform.translation.y = y;
  m.transform.translation.z = z;
  m.transform.rotation.w = 1;
  return m;
}

class Rosbag1 : public ::testing::Test {
 protected:
  Rosbag1() {
    dir = fs::temp_directory_path() /
          ("tsp-rosbag1-test-" + std::to_string(::getpid()) + "-" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir);
  }
  ~Rosbag1() override { fs::remove_all(dir); }

  // A bag of each read type and one other; received 0.25 s after each stamp.
  std::string write_bag(rosbag::compression::CompressionType compression,
                        const std::string& file = "flight.bag") {
    const std::string path = (dir / file).string();
    rosbag::Bag b(path, rosbag::bagmode::Write);
    b.setCompression(compression);
    const double stamps[] = {10.0, 10.5, 0.0};  // the third without a stamp
    for (int i = 0; i < 3; ++i) {
      geometry_msgs::PoseStamped p;
      p.header.stamp = stamps[i] == 0 ? ros::Time() : ros::Time(stamps[i]);
      p.header.frame_id = "map";
      p.pose.position.x = 1.5 + i;
      p.pose.position.y = -2.25 - i;
      p.pose.position.z = 3.0 + i;
      p.pose.orientation.w = 1;
      b.write("/pose", ros::Time(10.25 + 0.5 * i), p);
    }
    for (int i = 0; i < 2; ++i) {
      geometry_msgs::PointStamped p;
      p.header.stamp = ros::Time(20.125 + i);
      p.header.frame_id = "odom";
      p.point.x = 7 + 0.5 * i;
      p.point.y = 8;
      p.point.z = 9;
      b.write("/point", ros::Time(21.0 + i), p);
    }
    tf2_msgs::TFMessage t1, t2, t3;
    t1.transforms = {tf(30, "map", "base_link", 1, 2, 3),
                     tf(30, "base_link", "camera", 0.5, 0, 0.25)};
    t2.transforms = {tf(31, "base_link", "camera", 0.5, 0, 0.25)};
    t3.transforms = {tf(32, "map", "base_link", 4, 5, 6)};
    b.write("/tf", ros::Time(30.0), t1);
    b.write("/tf", ros::Time(31.0), t2);
    b.write("/tf", ros::Time(32.0), t3);
    nav_msgs::Odometry o;
    o.header.stamp = ros::Time(40);
    o.header.frame_id = "odom";
    o.child_frame_id = "base_link";
    o.pose.pose.position.x = -1;
    o.pose.pose.position.y = -2;
    o.pose.pose.position.z = -3;
    b.write("/odom", ros::Time(40.0), o);
    b.write("/marker", ros::Time(50.0), tf(50, "world", "drone", 11, 12, 13));
    std_msgs::String s;
    s.data = "hello";
    b.write("/chatter", ros::Time(60.0), s);
    b.close();
    return path;
  }
  PositionLog read(const std::string& path, const std::string& topic,
                   const std::string& child = "") {
    LogReadOptions o;
    o.bag.topic = topic;
    o.bag.child_frame = child;
    return read_log(path, o);
  }
  fs::path dir;
};

TEST_F(Rosbag1, ReadsPoseStampedFromPlainBz2AndLz4Chunks) {
  for (const auto compression :
       {rosbag::compression::Uncompressed, rosbag::compression::BZ2, rosbag::compression::LZ4}) {
    SCOPED_TRACE(static_cast<int>(compression));
    const std::string bag = write_bag(compression);
    const PositionLog log = read(bag, "/pose");
    ASSERT_EQ(log.rows.size(), 3u);
    EXPECT_EQ(log.rows[0].t, 10.0);
    EXPECT_EQ(log.rows[1].t, 10.5);
    EXPECT_EQ(log.rows[2].t, 11.25);  // no stamp: the time the bag received it
    EXPECT_EQ(log.rows[0].z, Vec2(1.5, -2.25));
    EXPECT_EQ(log.rows[2].z, Vec2(3.5, -4.25));
    EXPECT_EQ(log.up, (std::vector<double>{3.0, 4.0, 5.0}));
    ASSERT_GE(log.notes.size(), 2u);
    EXPECT_EQ(log.notes[0],
              "read as ROS 1 bag topic /pose (geometry_msgs/PoseStamped, frame map): pe = x, pn "
              "= y, pu = z (REP-103: a world frame is east-north-up)");
    EXPECT_EQ(log.notes[1],
              "1 messages with a zero header.stamp: timed by when the bag received them");
  }
}

TEST_F(Rosbag1, ReadsPointStampedOdometryAndTransformStamped) {
  const std::string bag = write_bag(rosbag::compression::LZ4);
  const PositionLog point = read(bag, "/point");
  ASSERT_EQ(point.rows.size(), 2u);
  EXPECT_EQ(point.rows[0].t, 20.125);
  EXPECT_EQ(point.rows[1].z, Vec2(7.5, 8));
  EXPECT_EQ(point.up[1], 9.0);
  const PositionLog odom = read(bag, "/odom");
  ASSERT_EQ(odom.rows.size(), 1u);
  EXPECT_EQ(odom.rows[0].t, 40.0);
  EXPECT_EQ(odom.rows[0].z, Vec2(-1, -2));
  EXPECT_EQ(odom.up[0], -3.0);
  EXPECT_NE(odom.notes[0].find("(nav_msgs/Odometry, frame odom, child frame base_link)"),
            std::string::npos)
      << odom.notes[0];
  const PositionLog marker = read(bag, "/marker");
  ASSERT_EQ(marker.rows.size(), 1u);
  EXPECT_EQ(marker.rows[0].z, Vec2(11, 12));
  EXPECT_EQ(marker.up[0], 13.0);
}

TEST_F(Rosbag1, TfReadsTheChildFrameNamedOrTheFirstSeen) {
  const std::string bag = write_bag(rosbag::compression::Uncompressed);
  const PositionLog first = read(bag, "/tf");
  ASSERT_EQ(first.rows.size(), 2u);
  EXPECT_EQ(first.rows[0].t, 30.0);
  EXPECT_EQ(first.rows[1].t, 32.0);
  EXPECT_EQ(first.rows[1].z, Vec2(4, 5));
  EXPECT_EQ(first.notes[1], "other child frames of /tf: camera (--child-frame NAME)");
  const PositionLog camera = read(bag, "/tf", "camera");
  ASSERT_EQ(camera.rows.size(), 2u);
  EXPECT_EQ(camera.rows[1].t, 31.0);
  EXPECT_EQ(camera.rows[0].z, Vec2(0.5, 0));
  EXPECT_EQ(camera.up[0], 0.25);
  EXPECT_EQ(error_of([&] { read(bag, "/tf", "gimbal"); }),
            bag + ": no child frame gimbal on /tf (--child-frame NAME); it has: base_link, camera");
}

TEST_F(Rosbag1, ListsTopicsWithTypesCountsAndChildFrames) {
  const std::string bag = write_bag(rosbag::compression::BZ2);
  const std::vector<bag::Topic> topics = rosbag1::topics(bag);
  ASSERT_EQ(topics.size(), 6u);
  EXPECT_EQ(topics[0].name, "/chatter");
  EXPECT_EQ(topics[0].type, "std_msgs/String");
  EXPECT_EQ(topics[4].name, "/pose");
  EXPECT_EQ(topics[4].count, 3u);
  EXPECT_EQ(topics[5].name, "/tf");
  EXPECT_EQ(topics[5].type, "tf2_msgs/TFMessage");
  EXPECT_EQ(topics[5].count, 3u);
  EXPECT_EQ(topics[5].child_frames, (std::vector<std::string>{"base_link", "camera"}));
}

TEST_F(Rosbag1, MissingTopicUnknownTypeAndAnOpenChoiceEachSaySo) {
  const std::string bag = write_bag(rosbag::compression::Uncompressed);
  EXPECT_EQ(error_of([&] { read(bag, "/gps"); }),
            bag +
                ": no topic /gps in the bag (--topic NAME); it has: /chatter (std_msgs/String), "
                "/marker (geometry_msgs/TransformStamped), /odom (nav_msgs/Odometry), /point "
                "(geometry_msgs/PointStamped), /pose (geometry_msgs/PoseStamped), /tf "
                "(tf2_msgs/TFMessage)");
  EXPECT_EQ(error_of([&] { read(bag, "/chatter"); }),
            bag +
                ": topic /chatter is std_msgs/String, a message type tsp does not read "
                "(geometry_msgs/PoseStamped, PointStamped, TransformStamped, "
                "tf2_msgs/TFMessage or nav_msgs/Odometry)");
  EXPECT_EQ(error_of([&] { read(bag, ""); }),
            bag +
                ": the bag has 5 topics tsp can read (/marker, /odom, /point, /pose, /tf): name "
                "one with --topic NAME");
}

// Cut before its index, in it, and before the bag header's index_pos.
TEST_F(Rosbag1, ABagCutShortOrNeverClosedSaysSo) {
  const std::string bag = write_bag(rosbag::compression::Uncompressed);
  const std::string bytes = slurp(bag);
  const std::string cut = (dir / "cut.bag").string();
  const auto cut_to = [&](std::size_t n) {
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, n);
    return error_of([&] { read(cut, "/pose"); });
  };
  // 13 bytes of "#ROSBAG V2.0\n", the bag header record padded to 4096, then the
  // chunk of the messages: 5000 is in the chunk, before the index.
  const std::string before = cut_to(5000);
  const std::string begins = cut + ": ROS 1 bag cut short: its index at byte ";
  const std::string ends =
      " is past the end (5000 bytes); `rosbag reindex` rebuilds it from the messages left";
  EXPECT_EQ(before.substr(0, begins.size()), begins) << before;
  ASSERT_GE(before.size(), ends.size());
  EXPECT_EQ(before.substr(before.size() - ends.size()), ends) << before;
  // The last 3 bytes (of the last chunk info record) gone.
  EXPECT_EQ(cut_to(bytes.size() - 3),
            cut +
                ": ROS 1 bag cut short or damaged (rosbag: Error reading from file: wanted 4 "
                "bytes, read 1 bytes)");
  // The bag header's fields gone: no index_pos, as in a bag never closed.
  EXPECT_EQ(cut_to(20), cut +
                            ": ROS 1 bag never closed (no index): `rosbag reindex` rebuilds "
                            "the index from the messages");
}

TEST_F(Rosbag1, ParsedFromBytesNamedAsTheFile) {
  const std::string bag = write_bag(rosbag::compression::Uncompressed);
  const PositionLog log = parse_log(slurp(bag), "truth.bag", [] {
    LogReadOptions o;
    o.bag.topic = "/point";
    return o;
  }());
  ASSERT_EQ(log.rows.size(), 2u);
  EXPECT_EQ(log.path, "truth.bag");
  EXPECT_EQ(log.rows[0].z, Vec2(7, 8));
  EXPECT_EQ(error_of([&] { parse_log(slurp(bag), "truth.bag"); }),
            "truth.bag: the bag has 5 topics tsp can read (/marker, /odom, /point, /pose, /tf): "
            "name one with --topic NAME");
}

}  // namespace
}  // namespace tsp
