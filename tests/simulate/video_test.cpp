// Tests of the video of a simulated flight: which files it writes, the pose
// log's rows against the camera flight written out here, and the options'
// problems. The files are read back with code of this file's own.

#include "simulate/video.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "../support/csv_table.hpp"
#include "../support/tool_runner.hpp"
#include "core/error.hpp"

namespace fs = std::filesystem;

namespace {

using tsp::sim::CameraMotion;
using tsp::sim::VideoOptions;

constexpr double kPi = 3.14159265358979323846;

using tsp::testing::lines_of;
using tsp::testing::slurp;

std::vector<double> numbers(const std::string& line) {
  std::vector<double> v;
  for (const std::string& cell : tsp::testing::split(line))
    v.push_back(std::stod(cell));
  return v;
}

class SimulatedVideo : public ::testing::Test {
 protected:
  tsp::testing::Scratch scratch_{"tsp-simulate-video-test"};
  const fs::path& dir_ = scratch_.work();
};

TEST_F(SimulatedVideo, WritesTheVideoItsCalibrationAndAPoseRowPerFrameAndOneMore) {
  tsp::sim::Scenario s;
  s.rate = 5.0;
  s.duration = 2.0;  // 10 frames
  VideoOptions o;
  o.path = dir_ / "v.avi";
  o.width = 48;
  o.height = 32;
  o.focal = 40.0;
  o.camera.motion = CameraMotion::Orbit;
  o.camera.yaw_deg = 70.0;
  o.camera.pitch_deg = 0.0;
  o.camera.roll_deg = 0.0;
  {
    tsp::OutputSet out = tsp::OutputSet::in_existing_folders();
    tsp::sim::write_video(s, o, out);
    out.commit();
  }
  EXPECT_GT(fs::file_size(dir_ / "v.avi"), 0u);
  const std::string yaml = slurp(dir_ / "v.yaml");
  EXPECT_NE(yaml.find("image_width: 48"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("image_height: 32"), std::string::npos) << yaml;

  const std::vector<std::string> rows = lines_of(slurp(dir_ / "v.pose.csv"));
  ASSERT_EQ(rows.size(), 1u + 10u + 1u);
  EXPECT_EQ(rows[0], "t,pe,pn,pu,qw,qx,qy,qz");
  for (std::size_t k = 1; k < rows.size(); ++k) {
    const std::vector<double> r = numbers(rows[k]);
    ASSERT_EQ(r.size(), 8u) << rows[k];
    const double t = double(k - 1) / s.rate;
    EXPECT_NEAR(r[0], t, 1e-6);
    // On the circle of 5 m through the start (0, -60, 0), centre 5 m west.
    EXPECT_NEAR(std::hypot(r[1] + 5.0, r[2] + 60.0), 5.0, 1e-6) << rows[k];
    EXPECT_NEAR(r[3], 0.0, 1e-9);
    EXPECT_NEAR(r[4] * r[4] + r[5] * r[5] + r[6] * r[6] + r[7] * r[7], 1.0, 1e-9);
  }
  // At t = 0 no sway: a turn by the yaw alone about up.
  const std::vector<double> first = numbers(rows[1]);
  const double half = 70.0 * kPi / 180.0 / 2.0;
  EXPECT_NEAR(first[4], std::cos(half), 1e-9);
  EXPECT_NEAR(first[5], 0.0, 1e-9);
  EXPECT_NEAR(first[6], 0.0, 1e-9);
  EXPECT_NEAR(first[7], std::sin(half), 1e-9);
}

TEST_F(SimulatedVideo, AStillCameraHasNoPoseLogAndTheCalibrationGoesWhereAsked) {
  tsp::sim::Scenario s;
  s.rate = 5.0;
  s.duration = 1.0;
  VideoOptions o;
  o.path = dir_ / "v.avi";
  o.calibration = dir_ / "cam.yaml";
  o.width = o.height = 16;
  EXPECT_EQ(o.calibration_path(), dir_ / "cam.yaml");
  EXPECT_EQ(o.pose_log_path(), dir_ / "v.pose.csv");
  {
    tsp::OutputSet out = tsp::OutputSet::in_existing_folders();
    tsp::sim::write_video(s, o, out);
    out.commit();
  }
  EXPECT_TRUE(fs::exists(dir_ / "v.avi"));
  EXPECT_TRUE(fs::exists(dir_ / "cam.yaml"));
  EXPECT_FALSE(fs::exists(dir_ / "v.pose.csv"));
  EXPECT_FALSE(fs::exists(dir_ / "v.yaml"));
}

TEST(VideoOptions, ProblemNamesTheOption) {
  EXPECT_EQ(VideoOptions{}.problem(), "");
  const auto problem = [](auto change) {
    VideoOptions o;
    change(o);
    return o.problem();
  };
  EXPECT_EQ(problem([](VideoOptions& o) { o.width = 15; }),
            "video-size: expected WxH, 16..8192 pixels each");
  EXPECT_EQ(problem([](VideoOptions& o) { o.height = 8193; }),
            "video-size: expected WxH, 16..8192 pixels each");
  EXPECT_EQ(problem([](VideoOptions& o) { o.focal = 0; }), "focal: must be positive");
  EXPECT_EQ(problem([](VideoOptions& o) { o.focal = NAN; }), "focal: must be positive");
  EXPECT_EQ(problem([](VideoOptions& o) { o.target_radius = -1; }),
            "target-radius: must be positive");
  EXPECT_EQ(problem([](VideoOptions& o) { o.distortion = {0.1}; }).rfind("distortion: ", 0), 0u);
  EXPECT_EQ(problem([](VideoOptions& o) {
              o.camera.motion = CameraMotion::Line;
              o.camera.speed = -2;
            }),
            "camera-speed: must be 0 or positive");
  EXPECT_EQ(problem([](VideoOptions& o) { o.camera.speed = -2; }), "");  // a still camera

  tsp::sim::Scenario s;
  VideoOptions bad;
  bad.focal = -1;
  tsp::OutputSet out = tsp::OutputSet::in_existing_folders();
  EXPECT_THROW(tsp::sim::write_video(s, bad, out), tsp::ConfigError);
}

}  // namespace
