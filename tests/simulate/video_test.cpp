// Tests of the video of a simulated flight: which files it writes, the pose
// log's rows against the camera flight written out here, and the options'
// problems. The files are read back with code of this file's own.

#include "simulate/video.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "../support/csv_table.hpp"
#include "../support/tool_runner.hpp"
#include "core/error.hpp"
#include "simulate/scenario.hpp"
#include "vision/camera.hpp"
#include "vision/pose_log.hpp"
#include "vision/render.hpp"

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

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

// --background clutter --truth-boxes: a line a frame, the sphere's box
// about where the camera sees the true path (projected here with the
// camera model, at the pose the pose log gives), of the disc's size.
TEST_F(SimulatedVideo, ClutterVideoHasATruthBoxAFrameAboutTheProjectedTarget) {
  tsp::sim::Scenario s;
  s.rate = 10.0;
  s.duration = 3.0;  // 30 frames
  VideoOptions o;
  o.path = dir_ / "c.avi";
  o.width = 320;
  o.height = 240;
  o.focal = 300.0;
  o.distortion = {0, 0, 0, 0, 0};
  o.camera.motion = CameraMotion::Pan;
  o.background = tsp::sim::Background::Clutter;
  o.truth_boxes = true;
  EXPECT_EQ(o.truth_boxes_path(), dir_ / "c.truth_boxes.txt");
  {
    tsp::OutputSet out = tsp::OutputSet::in_existing_folders();
    tsp::sim::write_video(s, o, out);
    out.commit();
  }
  const std::vector<std::string> boxes = lines_of(slurp(dir_ / "c.truth_boxes.txt"));
  ASSERT_EQ(boxes.size(), 30u);
  const std::vector<std::string> poses = lines_of(slurp(dir_ / "c.pose.csv"));
  ASSERT_EQ(poses.size(), 1u + 30u + 1u);
  tsp::vision::CameraModel cam;
  cam.size = {o.width, o.height};
  cam.K = cv::Matx33d(o.focal, 0, (o.width - 1) / 2.0, 0, o.focal, (o.height - 1) / 2.0, 0, 0, 1);
  cam.distortion = o.distortion;
  const std::vector<tsp::sim::Sample> truth = tsp::sim::simulate(s);
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    std::vector<double> b;
    for (const std::string& cell : tsp::testing::split(boxes[k], '\t'))
      b.push_back(std::stod(cell));
    ASSERT_EQ(b.size(), 4u) << boxes[k];
    const std::vector<double> p = numbers(poses[k + 1]);
    tsp::vision::BodyPose body;
    body.position = {p[1], p[2], p[3]};
    body.attitude = Eigen::Quaterniond(p[4], p[5], p[6], p[7]);
    const tsp::vision::CameraPose pose = tsp::vision::camera_pose(body, {});
    const Eigen::Vector3d target(truth[k].truth.x(), truth[k].truth.y(), o.target_height);
    const auto uv = tsp::vision::project(cam, pose, target);
    ASSERT_TRUE(uv) << k;
    // The disc's centre and diameter, 2 f r / d for a sphere far off.
    const double d = (target - pose.position).norm();
    EXPECT_NEAR(b[0] + b[2] / 2, uv->x(), 0.75) << k << ": " << boxes[k];
    EXPECT_NEAR(b[1] + b[3] / 2, uv->y(), 0.75) << k << ": " << boxes[k];
    EXPECT_NEAR(b[2], 2 * o.focal * o.target_radius / d, 2.0) << k << ": " << boxes[k];
    EXPECT_NEAR(b[3], 2 * o.focal * o.target_radius / d, 2.0) << k << ": " << boxes[k];
  }
}

// The far scene is fixed in the world: turning the camera by a small yaw
// slides it through the image by f tan(yaw) (a level camera, no
// distortion), which OpenCV's phase correlation finds; the overlays stay.
TEST(Backdrop, FarSceneSlidesWithTheCameraAndOverlaysStay) {
  tsp::vision::CameraModel cam;
  cam.size = {320, 240};
  cam.K = cv::Matx33d(300, 0, 159.5, 0, 300, 119.5, 0, 0, 1);
  cam.distortion = {0, 0, 0, 0, 0};
  tsp::vision::CameraPose a, b;
  a.position = b.position = {0, -60, 0};
  a.yaw_deg = 95.0;  // the tower in view
  b.yaw_deg = 97.0;  // 2 deg left: the scene moves right
  tsp::vision::BackdropSettings bare;
  bare.overlays = false;
  const tsp::vision::Backdrop far_only(cam, bare), full(cam);
  cv::Mat fa, fb, ga, gb;
  far_only.draw(a, 0.0, fa);
  far_only.draw(b, 0.0, fb);
  cv::cvtColor(fa, ga, cv::COLOR_BGR2GRAY);
  cv::cvtColor(fb, gb, cv::COLOR_BGR2GRAY);
  ga.convertTo(ga, CV_64F);
  gb.convertTo(gb, CV_64F);
  const cv::Point2d shift = cv::phaseCorrelate(ga, gb);
  EXPECT_NEAR(shift.x, 300 * std::tan(2 * kPi / 180), 1.0);
  EXPECT_NEAR(shift.y, 0.0, 1.0);
  EXPECT_GT(cv::norm(fa, fb, cv::NORM_L1), 0.0);

  // Not flat: the tower, trees and clouds give the grey a wide spread.
  cv::Scalar mean, sd;
  cv::meanStdDev(ga, mean, sd);
  EXPECT_GT(sd[0], 15.0);

  // The reticle (a ring at the centre, r = 240 / 12) and the text are where
  // they were; the clock changes with the second, not within it.
  cv::Mat oa, ob, oc, od;
  full.draw(a, 0.2, oa);
  full.draw(b, 0.7, ob);
  full.draw(a, 1.2, oc);
  for (const cv::Mat* f : {&oa, &ob}) {  // white over whatever the scene is there
    const cv::Vec3b ring = f->at<cv::Vec3b>(120 - 20, 160);
    EXPECT_GT(std::min({ring[0], ring[1], ring[2]}), 200) << "reticle " << ring;
  }
  const cv::Rect clock(220, 200, 100, 40), text(0, 0, 200, 30);
  EXPECT_EQ(cv::norm(oa(text) - fa(text), cv::NORM_INF) > 100, true) << "text drawn";
  cv::Mat ta, tc, fa_clock = fa(clock);
  cv::absdiff(oa(clock), fa_clock, ta);
  cv::absdiff(oc(clock), fa_clock, tc);
  EXPECT_GT(cv::norm(ta, tc, cv::NORM_L1), 0.0) << "T+00:00:00 and T+00:00:01";
  cv::Mat oe;
  full.draw(a, 0.9, oe);
  EXPECT_EQ(cv::norm(oa(clock), oe(clock), cv::NORM_L1), 0.0) << "the same second";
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
