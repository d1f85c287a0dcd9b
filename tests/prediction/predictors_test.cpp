// The predictors of lib/prediction against independent closed forms and
// hand-built tracks: the lap predictor exact on a noiseless repeated path
// and falling back off it, the cv fit's covariance against the textbook
// formula, the ledger's calibration against known error covariances.
#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>
#include <random>
#include <vector>

#include "filter/measurement_noise.hpp"
#include "prediction/centered_fit.hpp"
#include "prediction/forecaster.hpp"
#include "prediction/lap_predictor.hpp"
#include "prediction/ledger.hpp"
#include "prediction/local_predictors.hpp"
#include "simulate/scenario.hpp"

namespace tsp {
namespace {

constexpr double kPi = 3.14159265358979323846;

TrackSample sample(double t, const Vec2& x, TrackStatus status = TrackStatus::Updated) {
  return {t, status, x, Mat2::Identity() * 1e-4};
}

// A figure of eight (Gerono, half-width 20 m) flown at 4.5 m/s, sampled at 20 Hz.
sim::Scenario eight() {
  sim::Scenario s;
  s.shape = sim::Shape::Gerono;
  s.size = 20;
  s.speed = 4.5;
  return s;
}

TEST(LapPredictor, NoiselessRepeatedPathIsPredictedExactly) {
  const sim::Scenario sc = eight();
  const double lap = sim::path_length(sc) / sc.speed;  // about 21.5 s
  PredictorSettings s;
  LapPredictor lap_predictor(s, nullptr);
  std::size_t checked = 0;
  for (int k = 0; k * 0.05 < 3.5 * lap; ++k) {
    const double t = k * 0.05;
    lap_predictor.observe(sample(t, sim::path_position(sc, sc.speed * t)));
    if (t < 1.2 * lap) {
      // Nothing earlier to match on the first lap.
      if (t > 2 && t < 0.9 * lap) {
        EXPECT_FALSE(lap_predictor.ready()) << t;
      }
      continue;
    }
    ASSERT_TRUE(lap_predictor.ready()) << "no earlier lap found at t = " << t;
    EXPECT_GE(lap_predictor.passages(), 1u);
    for (double h : {0.5, 1.0, 2.0, 3.0}) {
      ModelPrediction m;
      ASSERT_TRUE(lap_predictor.predict(h, m)) << t << " " << h;
      EXPECT_EQ(m.source, PredictorKind::Lap);
      const Vec2 truth = sim::path_position(sc, sc.speed * (t + h));
      // Interpolation between samples 0.2 m apart on a curve: centimetres.
      EXPECT_LT((m.x - truth).norm(), 0.03) << "t " << t << " h " << h;
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000u);
}

// Found by scripts/sanitize (tsp-filter --predictor lap on a log 1e20 m
// out): the grid cell's index was 5e19 cast to int64 (undefined) and its
// neighbour's INT64_MIN - 1 overflowed. Under the sanitizer either aborts.
TEST(LapPredictor, TrackFarFromTheOriginIsFollowedWithoutOverflow) {
  for (double far : {1e20, -1e20, 1e300}) {
    LapPredictor lap_predictor(PredictorSettings{}, nullptr);
    for (int k = 0; k < 200; ++k)
      lap_predictor.observe(sample(k * 0.05, Vec2(far + k * 1e5, far)));
    ModelPrediction m;
    if (lap_predictor.ready() && lap_predictor.predict(1.0, m)) {
      EXPECT_TRUE(m.x.allFinite()) << far;
    }
    EXPECT_EQ(lap_predictor.memory_points(), 200u) << far;
  }
}

TEST(LapPredictor, FasterLapIsMatchedInArcLengthAndItsSpeedRatio) {
  // Two laps at 4.5 m/s, then a lap at 6 m/s: the lap is the same path, only
  // quicker. Matched by place, predicted by the phase rate (6 / 4.5). The
  // predictor takes the current lap for the earlier one's speed profile
  // scaled: checked where the 2 s ahead stay on the slow laps' stretch (the
  // earlier track runs into the fast lap itself after it).
  const sim::Scenario sc = eight();
  const double L = sim::path_length(sc);
  PredictorSettings s;
  LapPredictor lap_predictor(s, nullptr);
  const double t_fast = 2 * L / 4.5;
  const auto arc = [&](double t) { return t < t_fast ? 4.5 * t : 2 * L + 6.0 * (t - t_fast); };
  double worst = 0;
  for (int k = 0; k * 0.05 < t_fast + L / 6 - 4; ++k) {
    const double t = k * 0.05;
    lap_predictor.observe(sample(t, sim::path_position(sc, arc(t))));
    if (t < t_fast + 5) continue;  // a few seconds to measure the new phase rate
    ModelPrediction m;
    ASSERT_TRUE(lap_predictor.ready() && lap_predictor.predict(2.0, m)) << t;
    worst = std::max(worst, (m.x - sim::path_position(sc, arc(t + 2.0))).norm());
  }
  EXPECT_LT(worst, 0.1);
}

TEST(LapPredictor, RouteChangeFallsBackWithinASecond) {
  // Laps of a circle (radius 15 m, 3 m/s, 31 s a lap), then a turn off it
  // onto a straight line outwards: no earlier lap goes there.
  PredictorSettings s;
  LapPredictor lap_predictor(s, std::make_unique<ConstantVelocityPredictor>(s));
  const double r = 15, v = 3, w = v / r;
  const double t_leave = 2.5 * 2 * kPi / w;
  const Vec2 at_leave = r * Vec2(std::cos(w * t_leave), std::sin(w * t_leave));
  const Vec2 out = at_leave.normalized();
  double matched_until = -1;
  for (int k = 0; k * 0.05 < t_leave + 5; ++k) {
    const double t = k * 0.05;
    const Vec2 x = t < t_leave ? Vec2(r * Vec2(std::cos(w * t), std::sin(w * t)))
                               : Vec2(at_leave + v * (t - t_leave) * out);
    lap_predictor.observe(sample(t, x));
    ModelPrediction m;
    if (lap_predictor.ready() && lap_predictor.predict(1.0, m) && m.source == PredictorKind::Lap)
      matched_until = t;
  }
  EXPECT_GT(matched_until, t_leave - 1);  // it was on the known path
  EXPECT_LT(matched_until, t_leave + 1.0);
}

TEST(LapPredictor, TwoRoutesFlownInTurnEachPredictsItsOwnWay) {
  // A circle flown anticlockwise, then the same circle clockwise, in turn:
  // the headings differ, so each lap is matched only with laps of its own way.
  PredictorSettings s;
  LapPredictor lap_predictor(s, nullptr);
  const double r = 15, v = 3, w = v / r, T = 2 * kPi / w;
  const auto pos = [&](double t) {
    const int lap = static_cast<int>(t / T);
    const double phase = w * (t - lap * T);
    return Vec2(r * std::cos(phase), (lap % 2 ? -1 : 1) * r * std::sin(phase));
  };
  double worst = 0;
  for (int k = 0; k * 0.05 < 4 * T; ++k) {
    const double t = k * 0.05;
    lap_predictor.observe(sample(t, pos(t)));
    const double into = t - static_cast<int>(t / T) * T;
    if (t < 2 * T || into < 2 || into > T - 3) continue;  // the second pair, not at the switch
    ModelPrediction m;
    ASSERT_TRUE(lap_predictor.ready() && lap_predictor.predict(2.0, m)) << t;
    worst = std::max(worst, (m.x - pos(t + 2.0)).norm());
  }
  EXPECT_LT(worst, 0.05);
}

TEST(LapPredictor, ATargetThatStopsIsNotMatched) {
  PredictorSettings s;
  LapPredictor lap_predictor(s, nullptr);
  const double r = 15, v = 3, w = v / r, T = 2 * kPi / w;
  for (int k = 0; k * 0.05 < 1.5 * T; ++k)
    lap_predictor.observe(
        sample(k * 0.05, r * Vec2(std::cos(w * k * 0.05), std::sin(w * k * 0.05))));
  ASSERT_TRUE(lap_predictor.ready());
  // Hovering at the last point for two seconds.
  const double t_stop = 1.5 * T;
  const Vec2 x = r * Vec2(std::cos(w * t_stop), std::sin(w * t_stop));
  for (int k = 1; k <= 40; ++k)
    lap_predictor.observe(sample(t_stop + k * 0.05, x));
  EXPECT_FALSE(lap_predictor.ready());
  EXPECT_EQ(lap_predictor.passages(), 0u);
}

TEST(LapPredictor, MemoryIsBounded) {
  PredictorSettings s;
  s.lap.memory = 60;
  LapPredictor lap_predictor(s, nullptr);
  for (int k = 0; k < 20 * 600; ++k)  // 10 minutes at 20 Hz
    lap_predictor.observe(
        sample(k * 0.05, 15 * Vec2(std::cos(0.2 * k * 0.05), std::sin(0.2 * k * 0.05))));
  EXPECT_LE(lap_predictor.memory_points(), 60u * 20 + 2);
}

// The cv predictor's covariance, before calibration, is the textbook one of
// a least-squares line: Var(x(h)) = s^2 (1/n + (h - tbar)^2 / Sxx) per
// axis, s^2 the residual variance, plus the filter's process noise Q h.
TEST(ConstantVelocityPredictor, CovarianceIsTheLeastSquaresLinesClosedForm) {
  PredictorSettings s;
  s.window = 2.0;
  s.Q = Mat2::Identity() * 0.3;
  ConstantVelocityPredictor cv(s);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0, 0.2);
  std::vector<double> t;
  std::vector<Vec2> x;
  for (int k = 0; k <= 40; ++k) {  // 2 s at 20 Hz: the window holds all 41
    t.push_back(k * 0.05);
    x.emplace_back(1 + 3 * t.back() + noise(rng), -2 + 0.5 * t.back() + noise(rng));
    cv.observe(sample(t.back(), x.back()));
  }
  ASSERT_TRUE(cv.ready());
  // Independent: the line through the 41 points by the textbook sums.
  const double n = 41, now = t.back();
  double tbar = 0, Sxx = 0, rss = 0;
  for (double ti : t)
    tbar += (ti - now) / n;
  for (double ti : t)
    Sxx += (ti - now - tbar) * (ti - now - tbar);
  for (int a = 0; a < 2; ++a) {
    double ybar = 0, Sxy = 0;
    for (std::size_t i = 0; i < t.size(); ++i)
      ybar += x[i](a) / n;
    for (std::size_t i = 0; i < t.size(); ++i)
      Sxy += (t[i] - now - tbar) * (x[i](a) - ybar);
    const double slope = Sxy / Sxx, icept = ybar - slope * tbar;
    for (std::size_t i = 0; i < t.size(); ++i)
      rss += std::pow(x[i](a) - (icept + slope * (t[i] - now)), 2);
  }
  const double s2 = rss / (2 * (n - 2));
  for (double h : {0.5, 1.0, 3.0}) {
    ModelPrediction m;
    ASSERT_TRUE(cv.predict(h, m));
    const double expected = s2 * (1 / n + (h - tbar) * (h - tbar) / Sxx) + 0.3 * h;
    EXPECT_NEAR(m.P(0, 0), expected, 1e-9 * expected) << h;
    EXPECT_NEAR(m.P(1, 1), expected, 1e-9 * expected) << h;
    EXPECT_NEAR(m.P(0, 1), 0.0, 1e-12);
  }
}

TEST(ConstantTurnPredictor, IsExactOnANoiselessCircle) {
  PredictorSettings s;
  s.window = 1.0;
  ConstantTurnPredictor ct(s);
  const double r = 20, w = 0.25;  // 5 m/s
  const auto pos = [&](double t) { return Vec2(r * std::cos(w * t), r * std::sin(w * t)); };
  for (int k = 0; k <= 60; ++k)
    ct.observe(sample(k * 0.05, pos(k * 0.05)));
  ModelPrediction m;
  ASSERT_TRUE(ct.ready() && ct.predict(2.0, m));
  // A quadratic through 1 s of a circle misses its cubic term (r w^3 = 0.3
  // m/s^3): speed and turn rate a little off, about 8 cm over 2 s; a line
  // (cv) would be 2.5 m off there.
  EXPECT_LT((m.x - pos(3.0 + 2.0)).norm(), 0.1);
  ConstantVelocityPredictor cv(s);
  for (int k = 0; k <= 60; ++k)
    cv.observe(sample(k * 0.05, pos(k * 0.05)));
  ModelPrediction line;
  ASSERT_TRUE(cv.predict(2.0, line));
  EXPECT_GT((line.x - pos(3.0 + 2.0)).norm(), 2.0);
}

// Errors of known covariance against measurements of known noise: the
// calibrated covariance finds the errors' covariance however wrong the
// model's is, and its 95% ellipse holds about 95% of them.
TEST(PredictionLedger, CalibratesAWrongModelToTheErrorsCovariance) {
  PredictionLedger ledger({1.0}, 400);
  ledger.min_spacing = 0;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0, 1);
  const Mat2 L = (Mat2() << 0.8, 0, 0.3, 0.4).finished();  // errors: Sigma = L L^T
  const Mat2 Sigma = L * L.transpose();
  const double sigma_z = 0.3;  // measurement noise
  std::size_t inside = 0, scored = 0;
  for (int k = 0; k < 20000; ++k) {
    const double t = k * 0.05;
    const Vec2 truth(2 * t, 0);  // moving east: the frame of travel is the axes
    ModelPrediction m;
    m.x = Vec2(2 * (t + 1), 0) + L * Vec2(g(rng), g(rng));
    m.P = Sigma * 4;  // the model's claim: twice the spread
    m.heading = Vec2::UnitX();
    const Mat2 P = ledger.calibrated(PredictorKind::ConstantVelocity, 0, m);
    ledger.record(PredictorKind::ConstantVelocity, 0, t, m, P);
    const Vec2 z = truth + sigma_z * Vec2(g(rng), g(rng));
    ledger.measure(t, z, Mat2::Identity() * sigma_z * sigma_z, true);
    if (k > 10000) {  // once the record is long: does P cover the errors?
      const Vec2 e = m.x - Vec2(2 * (t + 1), 0);  // against the truth
      ++scored;
      inside += e.dot(P.inverse() * e) <= 5.991;
      if (k == 19999) {
        EXPECT_NEAR(P(0, 0), Sigma(0, 0), 0.2 * Sigma(0, 0));
        EXPECT_NEAR(P(1, 1), Sigma(1, 1), 0.2 * Sigma(1, 1));
      }
    }
  }
  const double coverage = double(inside) / double(scored);
  EXPECT_GT(coverage, 0.92);
  EXPECT_LT(coverage, 0.975);
}

// The running sums' quadratic against the normal equations built here from
// the samples, about a time away from the sums' base.
TEST(QuadraticSums, FitAndVarianceAreTheNormalEquations) {
  QuadraticSums q;
  q.rebase(100.0);
  std::vector<double> t;
  std::vector<Vec2> x;
  for (int k = 0; k < 15; ++k) {
    t.push_back(100.3 + 0.07 * k + 0.01 * (k % 3));
    x.emplace_back(std::sin(t.back()), 0.5 * t.back() * t.back() - 3);
    q.add(t.back(), x.back());
  }
  q.remove(t.front(), x.front());  // one out again: the sums must follow
  const double at = 101.0;
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Matrix<double, 3, 2> rhs = Eigen::Matrix<double, 3, 2>::Zero();
  for (std::size_t i = 1; i < t.size(); ++i) {
    const Eigen::Vector3d r(1, t[i] - at, (t[i] - at) * (t[i] - at));
    A += r * r.transpose();
    rhs += r * x[i].transpose();
  }
  const Eigen::Matrix<double, 3, 2> b = A.inverse() * rhs;
  const Eigen::Matrix3d inv = A.inverse();
  for (auto how : {QuadraticSums::Inverse::All, QuadraticSums::Inverse::First}) {
    const QuadraticFit f = q.solve(at, 2, how);
    ASSERT_TRUE(f.ok);
    EXPECT_NEAR((f.b[0] - Vec2(b.row(0).transpose())).norm(), 0, 1e-9);
    EXPECT_NEAR((f.b[1] - Vec2(b.row(1).transpose())).norm(), 0, 1e-8);
    EXPECT_NEAR(f.variance_factor(), inv(0, 0), 1e-9 * inv(0, 0));
  }
  EXPECT_NEAR((q.solve(at, 2).inverse - inv).norm(), 0, 1e-8 * inv.norm());
}

TEST(RunningNoise, FindsTheNoiseUnderMotionAndOutliers) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> u(0, 1);
  for (const double outliers : {0.0, 0.01})
    for (double sigma : {0.05, 0.5, 2.0}) {
      RunningNoise noise;
      for (int k = 0; k < 2000; ++k) {
        const double t = k * 0.05;
        // A fast eight (8 m/s, 10 m half-width), and outliers 20 sigma off.
        const Vec2 path(10 * std::cos(0.8 * t), 10 * std::sin(0.8 * t) * std::cos(0.8 * t));
        const double big = u(rng) < outliers ? 20 : 1;
        noise.add(t, path + big * sigma * Vec2(g(rng), g(rng)));
      }
      ASSERT_TRUE(noise.ready());
      // An outlier spoils the five differences it is in: 1% of them 5% of
      // the differences, which moves their median up by about 6%.
      const double tolerance = outliers > 0 ? 0.15 : 0.1;
      EXPECT_NEAR(noise.sigma().x(), sigma, tolerance * sigma) << sigma << " " << outliers;
      EXPECT_NEAR(noise.sigma().y(), sigma, tolerance * sigma) << sigma << " " << outliers;
    }
}

}  // namespace
}  // namespace tsp
