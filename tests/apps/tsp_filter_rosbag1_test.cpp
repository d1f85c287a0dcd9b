// tsp-filter end to end on a ROS 1 bag written here with rosbag::Bag:
// --list-topics, a run on a /tf child frame, and a topic of another message
// type refused in one line. C++17, for ROS 1's message headers.
#include <geometry_msgs/TransformStamped.h>
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "../support/csv_table.hpp"
#include "../support/test_paths.hpp"
#include "../support/tool_runner.hpp"

namespace {

namespace fs = std::filesystem;
using tsp::testing::ToolResult;

const std::string kFilter = std::string(TSP_BINARY_DIR) + "/apps/tsp-filter/tsp-filter";

geometry_msgs::TransformStamped tf(const ros::Time& t, const std::string& child, double x,
                                   double y) {
  geometry_msgs::TransformStamped m;
  m.header.stamp = t;
  m.header.frame_id = "map";
  m.child_frame_id = child;
  m.transform.translation.x = x;
  m.transform.translation.y = y;
  m.transform.rotation.w = 1;
  return m;
}

// A circle of 20 m at 10 Hz as /tf's map -> drone (x east, y north), with a
// camera frame beside it on /tf, and a chatter topic tsp does not read.
void circle_bag(const std::string& path, unsigned rows) {
  rosbag::Bag b(path, rosbag::bagmode::Write);
  b.setCompression(rosbag::compression::LZ4);
  for (unsigned i = 0; i < rows; ++i) {
    const double a = 0.05 * i;
    const ros::Time t(100 + i / 10, (i % 10) * 100000000u);
    tf2_msgs::TFMessage m;
    m.transforms = {tf(t, "camera", 0.1, 0.0), tf(t, "drone", 20 * std::cos(a), 20 * std::sin(a))};
    b.write("/tf", t, m);
    std_msgs::String s;
    s.data = "hello";
    b.write("/chatter", t, s);
  }
}

TEST(FilterRosbag1, ListsTheTopicsAndTracksTheChildFrameNamed) {
  const tsp::testing::Scratch scratch("tsp-rosbag1-tool-test");
  circle_bag((scratch.work() / "circle.bag").string(), 300);

  const ToolResult listed = scratch.run(kFilter, {"--list-topics", "circle.bag"});
  EXPECT_EQ(listed.code, 0) << listed;
  EXPECT_EQ(listed.out,
            "topic     type                messages  read\n"
            "/chatter  std_msgs/String          300  no\n"
            "/tf       tf2_msgs/TFMessage       300  yes\n"
            "  child frames (--child-frame): camera, drone\n");

  const ToolResult r =
      scratch.run(kFilter, {"circle.bag", "-o", "out", "--topic", "/tf", "--child-frame", "drone"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_NE(r.out.find("read as ROS 1 bag topic /tf (tf2_msgs/TFMessage, frame map, child frame "
                       "drone): pe = x, pn = y, pu = z"),
            std::string::npos)
      << r;
  const tsp::testing::Csv track =
      tsp::testing::parse_csv(tsp::testing::slurp(scratch.work() / "out" / "track.csv"));
  ASSERT_EQ(track.rows.size(), 300u);
  EXPECT_NEAR(track.num(299, "t"), 129.9, 1e-9);
  EXPECT_NEAR(track.num(100, "pe"), 20 * std::cos(5.0), 1.0);
  EXPECT_NEAR(track.num(100, "pn"), 20 * std::sin(5.0), 1.0);
  // config.toml keeps the topic and child frame: the run repeats from it.
  const std::string config = tsp::testing::slurp(scratch.work() / "out" / "config.toml");
  EXPECT_NE(config.find("\ntopic=\"/tf\"\n"), std::string::npos) << config;
  EXPECT_NE(config.find("\nchild-frame=\"drone\"\n"), std::string::npos) << config;
  const ToolResult again =
      scratch.run(kFilter, {"circle.bag", "-o", "out3", "--config", "out/config.toml"});
  ASSERT_EQ(again.code, 0) << again;
  EXPECT_EQ(tsp::testing::slurp(scratch.work() / "out3" / "track.csv"),
            tsp::testing::slurp(scratch.work() / "out" / "track.csv"));

  const ToolResult other =
      scratch.run(kFilter, {"circle.bag", "-o", "out2", "--topic", "/chatter"});
  EXPECT_EQ(other.code, 1) << other;
  EXPECT_EQ(other.err,
            "tsp-filter: error: circle.bag: topic /chatter is std_msgs/String, a message type tsp "
            "does not read (geometry_msgs/PoseStamped, PointStamped, TransformStamped, "
            "tf2_msgs/TFMessage or nav_msgs/Odometry)\n");
  EXPECT_FALSE(fs::exists(scratch.work() / "out2"));
}

}  // namespace
