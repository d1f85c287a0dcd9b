// The rotation fit (eq. 4-8) on noiseless circles and lines, where the
// answer is known in closed form.
#include "models/circle_fit.hpp"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace tsp {
namespace {

struct Circle {
  Vec2 centre;
  double radius, omega, phase;  // omega signed: + counter-clockwise [rad/s]
  Vec2 at(double t) const {
    return centre + radius * Vec2(std::cos(phase + omega * t), std::sin(phase + omega * t));
  }
};

struct Case {
  double rate;
  int baseline, window;
  double omega;
  HeadingFrom heading;
};

class CircleFitOnCircles : public ::testing::TestWithParam<Case> {};

TEST_P(CircleFitOnCircles, RecoversDeltaSpeedCentreAndDirectionExactly) {
  const Case c = GetParam();
  const Circle circle{Vec2(120.0, -40.0), 25.0, c.omega, 0.3};
  CircleFit<double> fit({.window = c.window, .baseline = c.baseline, .heading = c.heading});
  const int n = c.window + 2 * c.baseline + 37;  // window full, then some
  for (int k = 0; k < n; ++k)
    fit.push(k / c.rate, circle.at(k / c.rate));
  const MotionInput<double> u = fit.input();
  const double dt = 1.0 / c.rate;
  ASSERT_EQ(u.kind, MotionKind::Circle);
  EXPECT_NEAR(fit.delta(), c.omega * c.baseline * dt, 1e-12);
  EXPECT_NEAR(u.turn_rate, c.omega, 1e-10);
  EXPECT_NEAR(u.speed, circle.radius * std::abs(c.omega), 1e-9);
  EXPECT_NEAR(u.radius, circle.radius, 1e-8);
  EXPECT_NEAR((u.centre - circle.centre).norm(), 0.0, 1e-8);
  EXPECT_EQ(u.direction, c.omega > 0 ? 1 : -1);
  // The heading is the tangent at the latest sample.
  const double t = (n - 1) * dt;
  const Vec2 tangent =
      (c.omega > 0 ? 1 : -1) * perp<double>((circle.at(t) - circle.centre).normalized());
  EXPECT_NEAR((u.heading - tangent).norm(), 0.0, 1e-10);
}

INSTANTIATE_TEST_SUITE_P(RatesBaselinesDirections, CircleFitOnCircles,
                         ::testing::Values(Case{10, 1, 5, 0.2,
                                                HeadingFrom::LastDifference},  // the paper
                                           Case{10, 1, 5, -0.2, HeadingFrom::LastDifference},
                                           Case{20, 10, 20, 0.18, HeadingFrom::Window},
                                           Case{20, 10, 20, -0.18, HeadingFrom::Window},
                                           Case{30, 15, 30, 0.5, HeadingFrom::Window},
                                           Case{60, 30, 40, -0.05, HeadingFrom::Window},
                                           Case{100, 3, 200, 1.5, HeadingFrom::Window},
                                           Case{100, 50, 7, -1.5, HeadingFrom::LastDifference}));

// Ring buffers and running sums stay exact over a long run (the sums are
// recomputed once a window; without that they drift).
TEST(CircleFit, RunningSumsStayAccurateOverALongRun) {
  const Circle circle{Vec2(1000.0, 2000.0), 30.0, -0.15, 1.0};
  CircleFit<double> fit({.window = 40, .baseline = 10});
  const double rate = 50;
  const int n = 400000;
  for (int k = 0; k < n; ++k)
    fit.push(k / rate, circle.at(k / rate));
  const MotionInput<double> u = fit.input();
  EXPECT_NEAR(u.turn_rate, -0.15, 1e-9);
  EXPECT_NEAR((u.centre - circle.centre).norm(), 0.0, 1e-6);
  EXPECT_NEAR(u.speed, 30.0 * 0.15, 1e-9);
}

TEST(CircleFit, StraightLineFallsBackToConstantVelocity) {
  CircleFit<double> fit({.window = 10, .baseline = 4});
  const Vec2 v(3.0, -4.0);  // 5 m/s
  for (int k = 0; k < 50; ++k)
    fit.push(0.1 * k, Vec2(7, 8) + 0.1 * k * v);
  const MotionInput<double> u = fit.input();
  EXPECT_EQ(u.kind, MotionKind::Straight);
  EXPECT_NEAR(u.speed, 5.0, 1e-12);
  EXPECT_NEAR((u.heading - v / 5.0).norm(), 0.0, 1e-12);
  EXPECT_NEAR(fit.delta(), 0.0, 1e-12);
}

TEST(CircleFit, WarmUpGoesStillThenStraightThenCircle) {
  const Circle circle{Vec2(0, 0), 10.0, 0.5, 0.0};
  CircleFit<double> fit({.window = 5, .baseline = 3});
  auto push = [&](int k) { fit.push(0.1 * k, circle.at(0.1 * k)); };
  push(0);
  EXPECT_EQ(fit.input().kind, MotionKind::Still);
  for (int k = 1; k <= 3; ++k)
    push(k);  // b+1 samples: one difference
  EXPECT_EQ(fit.input().kind, MotionKind::Straight);
  for (int k = 4; k < 3 + 3 + 5; ++k)
    push(k);  // 2b + window samples: a full window
  EXPECT_EQ(fit.input().kind, MotionKind::Circle);
  fit.reset();
  EXPECT_EQ(fit.input().kind, MotionKind::Still);
  EXPECT_EQ(fit.samples(), 0u);
}

TEST(CircleFit, ZeroThresholdOnAStraightLineStaysStraightAndFinite) {
  CircleFit<double> fit({.window = 10, .baseline = 4, .min_turn_rate = 0.0});
  for (int k = 0; k < 40; ++k)
    fit.push(0.1 * k, Vec2(1.0 * k, 2.0 * k));
  const MotionInput<double> u = fit.input();
  EXPECT_EQ(u.kind, MotionKind::Straight);
  EXPECT_TRUE(std::isfinite(u.speed));
}

TEST(CircleFit, SlowTurnBelowThresholdIsStraight) {
  const Circle circle{Vec2(0, 0), 5000.0, 1e-4, 0.0};  // 0.5 m/s on a huge circle
  CircleFit<double> fit({.window = 10, .baseline = 5, .min_turn_rate = 1e-3});
  for (int k = 0; k < 40; ++k)
    fit.push(0.1 * k, circle.at(0.1 * k));
  EXPECT_EQ(fit.input().kind, MotionKind::Straight);
  EXPECT_NEAR(fit.input().turn_rate, 1e-4, 1e-9);
}

// Irregular timestamps: the rate comes from time, not sample counts. The
// fit is no longer exact, but close.
TEST(CircleFit, JitteredTimestampsStillGiveTheTurnRate) {
  const Circle circle{Vec2(5, 5), 20.0, 0.25, 0.0};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> jitter(-0.01, 0.01);
  CircleFit<double> fit({.window = 30, .baseline = 10});
  for (int k = 0; k < 200; ++k) {
    const double t = 0.05 * k + jitter(rng);
    fit.push(t, circle.at(t));
  }
  const MotionInput<double> u = fit.input();
  EXPECT_NEAR(u.turn_rate, 0.25, 0.25 * 0.01);
  EXPECT_NEAR(u.speed, 5.0, 5.0 * 0.01);
  EXPECT_NEAR((u.centre - circle.centre).norm(), 0.0, 0.3);
}

// The fit instantiated with ceres::Jet: the derivative of the fitted speed
// with respect to a scale of the whole path is speed / scale, exactly.
TEST(CircleFit, DifferentiatesWithCeresJet) {
  using Jet = ceres::Jet<double, 1>;
  const Circle circle{Vec2(3, 4), 12.0, 0.4, 0.2};
  const Jet scale(1.5, 0);
  CircleFit<Jet> fit({.window = 10, .baseline = 4});
  for (int k = 0; k < 40; ++k)
    fit.push(0.1 * k, (circle.at(0.1 * k) * scale).eval());
  const MotionInput<Jet> u = fit.input();
  ASSERT_EQ(u.kind, MotionKind::Circle);
  EXPECT_NEAR(u.speed.a, 1.5 * 12.0 * 0.4, 1e-9);
  EXPECT_NEAR(u.speed.v[0], 12.0 * 0.4, 1e-9);
  EXPECT_NEAR(u.radius.v[0], 12.0, 1e-8);
  EXPECT_NEAR(u.turn_rate.v[0], 0.0, 1e-9);  // scale does not change the rate
}

}  // namespace
}  // namespace tsp
