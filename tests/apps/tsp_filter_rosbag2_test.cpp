// tsp-filter end to end on a ROS 2 bag written here (sqlite3 schema, CDR
// messages of tests/support/ros2_bag.hpp): --list-topics, a run on the bag's
// folder, and a missing topic refused in one line.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "../support/csv_table.hpp"
#include "../support/ros2_bag.hpp"
#include "../support/test_paths.hpp"
#include "../support/tool_runner.hpp"

namespace {

namespace fs = std::filesystem;
using tsp::testing::ToolResult;

const std::string kFilter = std::string(TSP_BINARY_DIR) + "/apps/tsp-filter/tsp-filter";

// A circle of 20 m at 10 Hz as geometry_msgs/PoseStamped on /drone/pose, in
// east-north-up (x east, y north), and an IMU topic tsp does not read.
void circle_bag(const fs::path& folder, std::size_t rows) {
  fs::create_directories(folder);
  tsp::testing::spit(folder / "metadata.yaml", "rosbag2_bagfile_information:\n  version: 5\n");
  tsp::testing::Ros2Bag b((folder / "circle_0.db3").string());
  const int pose = b.topic("/drone/pose", "geometry_msgs/msg/PoseStamped");
  const int imu = b.topic("/imu", "sensor_msgs/msg/Imu");
  for (std::size_t i = 0; i < rows; ++i) {
    const double a = 0.05 * static_cast<double>(i);
    const auto sec = static_cast<std::int32_t>(100 + i / 10);
    const auto ns = static_cast<std::uint32_t>((i % 10) * 100'000'000);
    b.message(pose, std::int64_t(sec) * 1'000'000'000 + ns + 5'000'000,
              tsp::testing::pose_stamped(sec, ns, "map", 20 * std::cos(a), 20 * std::sin(a), 5));
    b.message(imu, std::int64_t(sec) * 1'000'000'000 + ns, std::string(64, '\0'));
  }
}

TEST(FilterRosbag2, ListsTheTopicsAndTracksTheBagsPoses) {
  const tsp::testing::Scratch scratch("tsp-rosbag2-tool-test");
  circle_bag(scratch.work() / "circle", 300);

  const ToolResult listed = scratch.run(kFilter, {"--list-topics", "circle"});
  EXPECT_EQ(listed.code, 0) << listed;
  EXPECT_NE(listed.out.find("\n/drone/pose  geometry_msgs/msg/PoseStamped       300  yes\n"),
            std::string::npos)
      << listed;
  EXPECT_NE(listed.out.find("\n/imu         sensor_msgs/msg/Imu                 300  no\n"),
            std::string::npos)
      << listed;

  const ToolResult r = scratch.run(kFilter, {"circle", "-o", "out"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_NE(r.out.find("read as ROS 2 bag topic /drone/pose (geometry_msgs/msg/PoseStamped, "
                       "frame map): pe = x, pn = y, pu = z"),
            std::string::npos)
      << r;
  const tsp::testing::Csv track =
      tsp::testing::parse_csv(tsp::testing::slurp(scratch.work() / "out" / "track.csv"));
  ASSERT_EQ(track.rows.size(), 300u);
  EXPECT_NEAR(track.num(0, "t"), 100.0, 1e-9);
  EXPECT_NEAR(track.num(299, "t"), 129.9, 1e-9);
  // Row 100: x (east) = 20 cos 5, y (north) = 20 sin 5; the filtered track
  // on these exact positions is within a metre.
  EXPECT_NEAR(track.num(100, "pe"), 20 * std::cos(5.0), 1.0);
  EXPECT_NEAR(track.num(100, "pn"), 20 * std::sin(5.0), 1.0);

  const ToolResult missing = scratch.run(kFilter, {"circle", "-o", "out2", "--topic", "/odom"});
  EXPECT_EQ(missing.code, 1) << missing;
  EXPECT_EQ(missing.err,
            "tsp-filter: error: circle/circle_0.db3: no topic /odom in the bag "
            "(--topic NAME); it has: /drone/pose (geometry_msgs/msg/PoseStamped), "
            "/imu (sensor_msgs/msg/Imu)\n");
  EXPECT_FALSE(fs::exists(scratch.work() / "out2"));
}

}  // namespace
