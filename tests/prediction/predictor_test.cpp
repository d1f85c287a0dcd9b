// The predictor (eq. 19-21): exact on circles and lines, and eq. 19 taken
// literally (rotate the last difference, add it) converges to it.
#include "prediction/predictor.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "../filter/test_logs.hpp"
#include "filter/tracker.hpp"

namespace tsp {
namespace {

TEST(PropagateTurn, IsARotationAboutTheCentre) {
  const Vec2 c(5, -3);
  const double r = 12;
  for (double w : {0.7, -0.7, 0.05, -2.0}) {
    for (double H : {0.1, 1.0, 3.0, 10.0}) {
      const Vec2 p = c + r * Vec2(std::cos(0.3), std::sin(0.3));
      const Vec2 h = (w > 0 ? 1 : -1) * perp<double>((p - c).normalized());
      const Vec2 expected = c + rotation(w * H) * (p - c);
      EXPECT_NEAR((propagate_turn(p, h, r * std::abs(w), w, H) - expected).norm(), 0.0, 1e-11)
          << "w " << w << " H " << H;
    }
  }
}

TEST(PropagateTurn, SmallAngleSeriesJoinsTheExactFormAndZeroRateIsALine) {
  const Vec2 p(1, 2), h(0.6, 0.8);
  // Either side of the switch at |w H| = 1e-4.
  const Vec2 below = propagate_turn(p, h, 3.0, 0.99999e-4, 1.0);
  const Vec2 above = propagate_turn(p, h, 3.0, 1.00001e-4, 1.0);
  EXPECT_NEAR((below - above).norm(), 3.0 * 0.5 * 2e-9, 1e-12);
  EXPECT_TRUE(propagate_turn(p, h, 3.0, 0.0, 2.0).isApprox(p + 6.0 * h));
}

// eq. 19 literally: steps of dt, each the last difference rotated by delta.
TEST(PropagateTurn, LiteralEquation19ConvergesToTheClosedForm) {
  const Vec2 p(0, 0), h(1, 0);
  const double Va = 4, w = 0.5, H = 3;
  const Vec2 closed = propagate_turn(p, h, Va, w, H);
  double previous_error = 1e9;
  for (int steps : {10, 100, 1000}) {
    const double dt = H / steps;
    // The first chord leaves at half a step's rotation from the tangent.
    Vec2 d = rotation(0.5 * w * dt) * h * (2 * Va / w * std::sin(0.5 * w * dt));
    Vec2 x = p;
    for (int k = 0; k < steps; ++k) {
      x += d;
      d = rotation(w * dt) * d;
    }
    const double error = (x - closed).norm();
    EXPECT_LT(error, 1e-9) << steps << " steps: chords of the same circle land on it";
    EXPECT_LE(error, previous_error + 1e-12);
    previous_error = error;
  }
}

// Through the filter: on a noiseless circle the prediction at 3 s is exact.
TEST(Predictor, NoiselessCirclePredictionAtThreeSecondsIsBelowAMicrometre) {
  for (double w : {0.25, -0.25}) {
    const double rate = 20;
    const PositionLog log = testing::circle_log(Vec2(-20, 35), 18.0, w, rate, 40);
    FilterSettings s;
    const ResolvedSettings rs = resolve(s, log);
    Tracker<double> tracker(rs, NoiseModel<double>::from(s));
    Predictor<double> predictor(rs.observer);
    double worst = 0;
    int scored = 0;
    for (std::size_t i = 0; i < log.rows.size(); ++i) {
      const TrackPoint<double>& p = tracker.step(log.rows[i]);
      predictor.observe(p.t, p.belief.x);
      const std::size_t j = i + static_cast<std::size_t>(3.0 * rate);
      if (log.rows[i].t < 10 || j >= log.rows.size()) continue;
      const MotionInput<double> u = predictor.input();
      ASSERT_EQ(u.kind, MotionKind::Circle);
      worst = std::max(worst, (predictor.predict(u, 3.0) - log.truth[j]).norm());
      ++scored;
    }
    EXPECT_GT(scored, 400);
    EXPECT_LT(worst, 1e-6) << "w " << w;
  }
}

TEST(Predictor, StraightLineIsPredictedExactly) {
  CircleFitSettings fs{.window = 10, .baseline = 5};
  Predictor<double> predictor(fs);
  EXPECT_EQ(predictor.input().kind, MotionKind::Still);
  const Vec2 v(-2, 1.5);
  for (int k = 0; k < 30; ++k)
    predictor.observe(0.1 * k, Vec2(3, 3) + 0.1 * k * v);
  ASSERT_NE(predictor.input().kind, MotionKind::Still);
  const Vec2 expected = Vec2(3, 3) + (2.9 + 2.0) * v;
  EXPECT_NEAR((predictor.predict(predictor.input(), 2.0) - expected).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace tsp
