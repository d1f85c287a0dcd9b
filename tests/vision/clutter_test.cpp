// Detection in clutter on drawn frames whose answers are known: the
// contrast detector on a textured background, static clutter learnt and
// masked, the ring's noise beside an edge, the confidence of a track.

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <random>
#include <vector>

#include "core/error.hpp"
#include "vision/contrast_detector.hpp"
#include "vision/detection.hpp"

using tsp::vision::BlobDetector;
using tsp::vision::ContrastDetector;
using tsp::vision::ContrastSettings;
using tsp::vision::Detection;
using tsp::vision::DetectorSettings;

namespace {

const cv::Size kSize(320, 240);

// A textured background: a slow gradient and pixel noise of std 2 grey
// levels (seeded: the same frame each call with the same seed).
cv::Mat textured(unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 2.0);
  cv::Mat f(kSize, CV_8UC1);
  for (int y = 0; y < f.rows; ++y)
    for (int x = 0; x < f.cols; ++x)
      f.at<uchar>(y, x) = cv::saturate_cast<uchar>(60 + 0.1 * x + 0.05 * y + noise(rng));
  return f;
}

// Adds a square of side `side` px and `level` grey levels above the
// background centred at (u, v), each pixel by the share of it the square
// covers: its centre is known to far below a pixel.
void add_square(cv::Mat& f, double u, double v, double side, double level) {
  const double h = side / 2;
  for (int y = int(v - h) - 1; y <= int(v + h) + 1; ++y)
    for (int x = int(u - h) - 1; x <= int(u + h) + 1; ++x) {
      if (x < 0 || y < 0 || x >= f.cols || y >= f.rows) continue;
      const double ox = std::max(0.0, std::min(x + 0.5, u + h) - std::max(x - 0.5, u - h));
      const double oy = std::max(0.0, std::min(y + 0.5, v + h) - std::max(y - 0.5, v - h));
      f.at<uchar>(y, x) = cv::saturate_cast<uchar>(f.at<uchar>(y, x) + level * ox * oy);
    }
}

// The frames of a target crossing the view past a brighter static lamp.
struct Scene {
  cv::Point2d lamp{200.0, 60.0};
  cv::Point2d target(int k) const { return {40.0 + 2.3 * k, 150.0 + 0.7 * k}; }
  cv::Mat frame(int k) const {
    cv::Mat f = textured(unsigned(k));
    add_square(f, lamp.x, lamp.y, 3.0, 150.0);
    const cv::Point2d t = target(k);
    add_square(f, t.x, t.y, 3.0, 80.0);
    return f;
  }
};

}  // namespace

TEST(ContrastDetector, FindsA3x3DotOnATexturedBackgroundToAFifthOfAPixel) {
  for (const cv::Point2d at : {cv::Point2d(100.3, 80.7), cv::Point2d(211.5, 150.25)}) {
    cv::Mat f = textured(7);
    add_square(f, at.x, at.y, 3.0, 60.0);
    ContrastDetector d({}, {});
    const std::optional<Detection> hit = d.detect(f);
    ASSERT_TRUE(hit) << at;
    EXPECT_NEAR(hit->u, at.x, 0.2) << at;
    EXPECT_NEAR(hit->v, at.y, 0.2) << at;
  }
}

TEST(ContrastDetector, AnEdgeAndALineAreNotTargets) {
  // A bright half-plane (a lit wall) and a thin bright line (a reticle's):
  // each is brighter than some directions around it, never than all.
  cv::Mat f = textured(3);
  f(cv::Rect(200, 0, 120, 240)) += cv::Scalar(80);
  cv::line(f, {40, 20}, {40, 200}, cv::Scalar(250), 2);
  ContrastDetector d({}, {});
  EXPECT_FALSE(d.detect(f));
  // The same frame with a dot beside the line: found, and only it.
  add_square(f, 60.3, 100.5, 3.0, 60.0);
  ContrastDetector again({}, {});
  const std::optional<Detection> hit = again.detect(f);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->u, 60.3, 0.25);
  EXPECT_NEAR(hit->v, 100.5, 0.25);
}

TEST(ContrastDetector, DarkPolarityFindsADarkDot) {
  cv::Mat f = textured(5);
  add_square(f, 150.4, 100.6, 3.0, -50.0);
  ContrastSettings c;
  c.polarity = tsp::vision::Polarity::dark;
  ContrastDetector d({}, c);
  const std::optional<Detection> hit = d.detect(f);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->u, 150.4, 0.25);
  EXPECT_NEAR(hit->v, 100.6, 0.25);
}

TEST(ContrastDetector, BadSettingsAreConfigErrors) {
  ContrastSettings c;
  c.cells = {4};
  EXPECT_THROW(ContrastDetector({}, c), tsp::ConfigError);
  c.cells = {};
  EXPECT_THROW(ContrastDetector({}, c), tsp::ConfigError);
  c.cells = {3};
  c.threshold = 0;
  EXPECT_THROW(ContrastDetector({}, c), tsp::ConfigError);
}

TEST(StaticClutter, ALampIsMaskedAndTheMovingTargetFollowed) {
  // The lamp is brighter than the target: searched whole, it wins, unless
  // it is learnt as clutter from the first frames, where it stays put and
  // the target moves.
  const Scene scene;
  DetectorSettings s;
  s.clutter_every = 4;
  BlobDetector blob(s, {});
  for (int k = 0; k < s.clutter_samples; ++k)
    blob.prime(scene.frame(k));
  ASSERT_FALSE(blob.clutter_mask().empty());
  EXPECT_EQ(blob.clutter_mask().at<uchar>(cv::Point(scene.lamp)), 255);
  for (int k = 0; k < 80; ++k) {
    const std::optional<Detection> d = blob.detect(scene.frame(k));
    ASSERT_TRUE(d) << "frame " << k;
    EXPECT_NEAR(d->u, scene.target(k).x, 0.3) << "frame " << k;
    EXPECT_NEAR(d->v, scene.target(k).y, 0.3) << "frame " << k;
  }
  // The lamp is still masked; where the target passed is not.
  EXPECT_EQ(blob.clutter_mask().at<uchar>(cv::Point(scene.lamp)), 255);
  EXPECT_EQ(cv::countNonZero(blob.clutter_mask()(cv::Rect(30, 140, 200, 80))), 0);
}

TEST(StaticClutter, WithoutItTheLampIsTakenForTheTarget) {
  const Scene scene;
  DetectorSettings s;
  s.clutter_every = 0;
  BlobDetector blob(s, {});
  const std::optional<Detection> d = blob.detect(scene.frame(0));
  ASSERT_TRUE(d);
  EXPECT_NEAR(d->u, scene.lamp.x, 0.3);
  EXPECT_TRUE(blob.clutter_mask().empty());
}

TEST(StaticClutter, AHoveringTrackedTargetIsNotLearnt) {
  // The target sits still for 200 frames after it is found: sampled every
  // 4 frames its pixels would fire in every sample, but they are near the
  // track and keep their history (empty).
  DetectorSettings s;
  s.clutter_every = 4;
  BlobDetector blob(s, {});
  for (int k = 0; k < 200; ++k) {
    cv::Mat f = textured(unsigned(k));
    add_square(f, 120.2, 90.6, 3.0, 80.0);
    const std::optional<Detection> d = blob.detect(f);
    ASSERT_TRUE(d) << "frame " << k;
    EXPECT_NEAR(d->u, 120.2, 0.3);
  }
  ASSERT_FALSE(blob.clutter_mask().empty());
  EXPECT_EQ(cv::countNonZero(blob.clutter_mask()), 0);
}

TEST(Detection, ConfidenceGrowsWithTheTrackAndStaysIn0To1) {
  DetectorSettings s;
  s.confirm_frames = 5;
  BlobDetector blob(s, {});
  std::vector<double> c;
  for (int k = 0; k < 8; ++k) {
    cv::Mat f = textured(unsigned(k));
    add_square(f, 60.0 + 2 * k, 100.0, 3.0, 80.0);
    const std::optional<Detection> d = blob.detect(f);
    ASSERT_TRUE(d);
    c.push_back(d->confidence);
    EXPECT_GT(d->confidence, 0.0);
    EXPECT_LE(d->confidence, 1.0);
  }
  // The first frame: a fifth of the streak's share; from the fifth on, the
  // score's share score / (score + 6) times the gating's (near 1 on a
  // constant-velocity path), so well above.
  EXPECT_LT(c[0], 0.2 + 1e-9);
  EXPECT_GT(c[6], 3 * c[0]);
  EXPECT_GT(c[6], 0.7);
}

TEST(DetectorSettings, BadClutterSettingsAreConfigErrors) {
  DetectorSettings s;
  s.clutter_every = -1;
  EXPECT_THROW(BlobDetector(s, {}), tsp::ConfigError);
  s = {};
  s.clutter_samples = 9;
  EXPECT_THROW(BlobDetector(s, {}), tsp::ConfigError);
  s = {};
  s.clutter_fired = s.clutter_samples + 1;
  EXPECT_THROW(BlobDetector(s, {}), tsp::ConfigError);
  s = {};
  s.confirm_frames = 0;
  EXPECT_THROW(BlobDetector(s, {}), tsp::ConfigError);
}
