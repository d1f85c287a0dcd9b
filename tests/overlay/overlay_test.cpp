// The overlay, downstream of the filter: a run folder's track and predicted
// path drawn where the camera sees them, checked against the test's own
// pinhole and distortion, and the detection marked on every frame.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <opencv2/core.hpp>
#include <optional>

#include "overlay/overlay.hpp"
#include "run/run_folder.hpp"
#include "vision/camera.hpp"

namespace {

// The pixel of world point `p` for a camera at `c` with yaw and pitch (roll
// 0), by the test's own pinhole and Brown-Conrady distortion (k1,k2,p1,p2):
// right = (sin y, -cos y, 0), forward = (cos p cos y, cos p sin y, sin p),
// down = forward x right.
Eigen::Vector2d own_pixel(const Eigen::Vector3d& c, double yaw_deg, double pitch_deg,
                          const Eigen::Vector3d& p, double f, double cx, double cy, double k1,
                          double k2, double p1, double p2) {
  const double y = yaw_deg * M_PI / 180, a = pitch_deg * M_PI / 180;
  const Eigen::Vector3d right(std::sin(y), -std::cos(y), 0);
  const Eigen::Vector3d fwd(std::cos(a) * std::cos(y), std::cos(a) * std::sin(y), std::sin(a));
  const Eigen::Vector3d down = fwd.cross(right);
  const Eigen::Vector3d d = p - c;
  const double xn = right.dot(d) / fwd.dot(d), yn = down.dot(d) / fwd.dot(d);
  const double r2 = xn * xn + yn * yn, radial = 1 + k1 * r2 + k2 * r2 * r2;
  const double xd = xn * radial + 2 * p1 * xn * yn + p2 * (r2 + 2 * xn * xn);
  const double yd = yn * radial + p1 * (r2 + 2 * yn * yn) + 2 * p2 * xn * yn;
  return {f * xd + cx, f * yd + cy};
}

// Intensity-weighted centre of the non-black pixels of `img` (one channel).
Eigen::Vector2d centroid(const cv::Mat& img) {
  double s = 0, su = 0, sv = 0;
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u) {
      const double w = img.at<uchar>(v, u);
      s += w;
      su += w * u;
      sv += w * v;
    }
  return s > 0 ? Eigen::Vector2d(su / s, sv / s) : Eigen::Vector2d(-1, -1);
}

// A track.csv row read back: updated at `p`, or lost (no estimate).
tsp::TrackRow row(double t, std::optional<tsp::Vec2> p) {
  tsp::TrackRow r;
  r.t = t;
  if (p) {
    r.x = *p;
    r.status = tsp::TrackStatus::Updated;
  } else {
    r.x.setConstant(std::nan(""));
  }
  return r;
}

}  // namespace

TEST(TrackOverlay, DrawsTheTrackAndPredictedPathWhereTheCameraSeesThem) {
  using namespace tsp::vision;
  using tsp::overlay::draw_track;
  CameraModel cam;
  cam.K = cv::Matx33d(500, 0, 320, 0, 500, 240, 0, 0, 1);
  cam.distortion = {-0.25, 0.05, 0.005, -0.004, 0};
  cam.size = {640, 480};
  const CameraPose pose{{0, -60, 0}, 90, 9.5, 0};
  tsp::RunTables run;
  using tsp::Vec2;
  run.track = {row(0.5, Vec2(-15, 0)), row(0.9, std::nullopt), row(1.0, Vec2(-5, 2)),
               row(1.5, Vec2(5, 4))};
  // Made at 1.0 (the last row before 1.2) and at 1.5 (after it: not drawn).
  // The first lands near the image's corner, where k2 and p1 move it by
  // pixels (checked below), so a projection that drops either is caught.
  const std::optional<Fix> seen = place_on_plane(cam, pose, 10, {610, 25}, {});
  ASSERT_TRUE(seen);  // the top right: the plane is above the camera
  const Eigen::Vector2d corner = seen->p.head<2>();
  run.predictions = {{1.0, 1.0, corner}, {1.5, 1.0, {-20, 8}}};
  const auto own = [](const Eigen::Vector2d& p, double k2 = 0.05, double p1 = 0.005) {
    return own_pixel({0, -60, 0}, 90, 9.5, {p.x(), p.y(), 10}, 500, 320, 240, -0.25, k2, p1,
                     -0.004);
  };
  EXPECT_GT((own(corner) - own(corner, 0.0)).norm(), 2.0);
  EXPECT_GT((own(corner) - own(corner, 0.05, 0.0)).norm(), 1.0);

  cv::Mat frame(cam.size, CV_8UC3, cv::Scalar(0, 0, 0)), ch[3];
  draw_track(frame, cam, pose, 10, run, 1.2);
  cv::split(frame, ch);
  // The dot (magenta: blue and red, no green) is centred on the predicted point.
  cv::Mat dot = ch[0].clone();
  dot.setTo(0, ch[1] > 0);
  const Eigen::Vector2d uv = own(corner);
  EXPECT_LT((centroid(dot) - uv).norm(), 0.5)
      << centroid(dot).transpose() << " vs " << uv.transpose();
  EXPECT_GT(uv.x(), 0);  // in the image
  EXPECT_LT(uv.x(), 640);
  // The track (yellow: green and red) runs from the 1.0 row to nothing newer
  // than 1.2: a lost row breaks it, so only one point remains and no line.
  EXPECT_EQ(cv::countNonZero(ch[1]), 0);

  // At 1.6 the track over the last 3 s is two polylines' worth: 0.5 (alone,
  // before the lost row) then 1.0..1.5, drawn through their pixels.
  frame.setTo(cv::Scalar(0, 0, 0));
  draw_track(frame, cam, pose, 10, run, 1.6);
  cv::split(frame, ch);
  const Eigen::Vector2d mid = 0.5 * (own({-5, 2}) + own({5, 4}));
  EXPECT_GT(ch[1].at<uchar>(int(std::lround(mid.y())), int(std::lround(mid.x()))), 100);
  const Eigen::Vector2d lone = own({-15, 0});
  EXPECT_EQ(ch[1].at<uchar>(int(std::lround(lone.y())), int(std::lround(lone.x()))), 0);
  cv::Mat dot2 = ch[0].clone();
  dot2.setTo(0, ch[1] > 0);
  EXPECT_LT((centroid(dot2) - own({-20, 8})).norm(), 0.5);
}
