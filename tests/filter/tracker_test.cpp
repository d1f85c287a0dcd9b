// The filter run: exact on noiseless circles, better than raw on a noisy
// figure of eight, and gaps, gates and restarts as documented, the policy's
// tests with every state model (the paper's and the model bank's).
#include "filter/tracker.hpp"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "state_models.hpp"
#include "test_logs.hpp"

namespace tsp {
namespace {

using testing::circle_log;
using testing::make_tracker;
using testing::noisy_eight;
using testing::simulated_log;
using testing::TrackerOf;

struct RunErrors {
  double filtered_rmse = 0, raw_rmse = 0;
};

// RMSE against truth over rows after `skip` seconds.
RunErrors run_errors(const PositionLog& log, const FilterSettings& s, double skip = 5.0) {
  Tracker<double> tracker(resolve(s, log), NoiseModel<double>::from(s));
  double se = 0, sr = 0;
  int n = 0, nr = 0;
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    const TrackPoint<double>& p = tracker.step(log.rows[i]);
    if (log.rows[i].t < skip || p.status == TrackStatus::Lost) continue;
    se += (p.belief.x - log.truth[i]).squaredNorm();
    ++n;
    if (log.rows[i].has_position) {
      sr += (log.rows[i].z - log.truth[i]).squaredNorm();
      ++nr;
    }
  }
  return {std::sqrt(se / n), std::sqrt(sr / nr)};
}

TEST(Tracker, NoiselessCircleIsTrackedToNumericalPrecision) {
  for (double w : {0.3, -0.3}) {
    for (double rate : {10.0, 20.0, 50.0}) {
      const PositionLog log = circle_log(Vec2(40, -30), 15.0, w, rate, 30.0);
      FilterSettings s;
      Tracker<double> tracker(resolve(s, log), NoiseModel<double>::from(s));
      double worst = 0;
      std::size_t circles = 0;
      for (std::size_t i = 0; i < log.rows.size(); ++i) {
        const TrackPoint<double>& p = tracker.step(log.rows[i]);
        if (log.rows[i].t > 10) worst = std::max(worst, (p.belief.x - log.truth[i]).norm());
      }
      circles = tracker.stats().circle;
      EXPECT_LT(worst, 1e-9) << "w " << w << " rate " << rate;
      EXPECT_GT(circles, log.rows.size() * 8 / 10) << "the circle model carried the run";
    }
  }
}

TEST(Tracker, NoisyFigureOfEightFilteredErrorIsWellBelowRaw) {
  const RunErrors e = run_errors(simulated_log(noisy_eight()), FilterSettings{});
  EXPECT_NEAR(e.raw_rmse, 0.5 * std::sqrt(2.0), 0.05);  // the noise is what we asked for
  EXPECT_LT(e.filtered_rmse, 0.6 * e.raw_rmse) << e.filtered_rmse << " vs raw " << e.raw_rmse;
}

// METHOD.md item 3: differences one sample apart drown in the noise at
// 20 Hz and 0.5 m; the default baseline does not.
TEST(Tracker, PaperLiteralBaselineIsWorseThanTheDefaultOnNoisyData) {
  const PositionLog log = simulated_log(noisy_eight());
  FilterSettings paper = paper_settings();
  paper.fit_window = {5, false};  // one sample baseline, the paper's short window
  const RunErrors lit = run_errors(log, paper);
  const RunErrors def = run_errors(log, FilterSettings{});
  EXPECT_GT(lit.filtered_rmse, 1.5 * def.filtered_rmse);
}

TEST(Tracker, FitFromFilteredStatesAlsoWorks) {
  FilterSettings s;
  s.fit_source = FitSource::Filtered;
  const RunErrors e = run_errors(simulated_log(noisy_eight()), s);
  EXPECT_LT(e.filtered_rmse, 0.7 * e.raw_rmse);
}

TEST(Tracker, JitteredTimestampsAndDropoutsStayWellBelowRaw) {
  sim::Scenario sc = noisy_eight();
  sc.jitter = 0.008;
  sc.dropout = 0.1;
  const RunErrors e = run_errors(simulated_log(sc), FilterSettings{});
  EXPECT_LT(e.filtered_rmse, 0.65 * e.raw_rmse);
}

// Without a gate the step fits the next input before the EKF update; with
// one it waits for the gate's verdict. A gate that rejects nothing takes the
// second order, and the run must be the same to the bit, restarts included.
TEST(Tracker, FittingBeforeTheUpdateChangesNothing) {
  sim::Scenario sc = noisy_eight();
  sc.dropout = 0.05;
  sc.jitter = 0.005;
  sc.burst_rate = 0.02;
  sc.burst_length = 4.0;  // > max-gap: lost, then restarted
  const PositionLog log = simulated_log(sc);
  FilterSettings first, after;
  first.gate = GateSettings::off();
  after.gate = GateSettings::off();
  after.gate.nis = 1e300;
  Tracker<double> a(resolve(first, log), NoiseModel<double>::from(first));
  Tracker<double> b(resolve(after, log), NoiseModel<double>::from(after));
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    const TrackPoint<double>& p = a.step(log.rows[i]);
    const TrackPoint<double>& q = b.step(log.rows[i]);
    ASSERT_EQ(p.status, q.status) << i;
    if (p.status == TrackStatus::Lost) continue;
    ASSERT_EQ(p.belief.x, q.belief.x) << i;
    ASSERT_EQ(p.belief.P, q.belief.P) << i;
    ASSERT_EQ(p.model.kind, q.model.kind) << i;
    ASSERT_EQ(p.model.centre, q.model.centre) << i;
    ASSERT_EQ(p.model.heading, q.model.heading) << i;
    ASSERT_EQ(p.model.speed, q.model.speed) << i;
  }
  EXPECT_GT(a.stats().resets_gap, 0u);
  EXPECT_EQ(b.stats().gated, 0u);
}

TEST(Tracker, SpeedColumnIsUsedWhenPresent) {
  PositionLog log = simulated_log(noisy_eight());
  log.has_speed = true;
  for (Measurement& m : log.rows)
    m.speed = 9.0;             // twice the true speed
  FilterSettings from_column;  // auto: the column
  FilterSettings from_fit;
  from_fit.speed_source = SpeedSource::Fit;
  EXPECT_GT(run_errors(log, from_column).filtered_rmse,
            1.2 * run_errors(log, from_fit).filtered_rmse);
  log.has_speed = false;
  from_column.speed_source = SpeedSource::Column;
  EXPECT_THROW(resolve(from_column, log), ConfigError);
}

// ------------------------------------------------ the policy, with every model

template <typename Tag>
class Policy : public ::testing::Test {};
using StateModels = ::testing::Types<testing::Circle, testing::Cv, testing::Ctrv, testing::Imm>;
TYPED_TEST_SUITE(Policy, StateModels);

TYPED_TEST(Policy, GapRowsArePredictedOnlyAndCovarianceGrows) {
  PositionLog log = circle_log(Vec2(0, 0), 20.0, 0.2, 20, 20);
  for (std::size_t i = 200; i < 210; ++i)
    log.rows[i].has_position = false;  // 0.5 s gap
  FilterSettings s;
  auto tracker = make_tracker<TypeParam>(log, s);
  // Where the model flies the circle exactly, so does its prediction.
  const double tol = TypeParam::kExactOnCircles ? 1e-6 : 0.5;
  double last_p = 0;
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    const TrackPoint<double> p = tracker.step(log.rows[i]);
    if (i >= 200 && i < 210) {
      EXPECT_EQ(p.status, TrackStatus::Predicted) << i;
      EXPECT_GT(p.belief.P.trace(), last_p) << "uncertainty grows across a gap";
      EXPECT_LT((p.belief.x - log.truth[i]).norm(), tol) << i;
    } else if (i > 0) {
      EXPECT_EQ(p.status, TrackStatus::Updated) << i;
    }
    last_p = p.belief.P.trace();
  }
  EXPECT_EQ(tracker.stats().predicted, 10u);
  EXPECT_EQ(tracker.stats().resets_first, 1u);
}

TYPED_TEST(Policy, LongGapLosesTheTrackAndTheNextFixRestartsIt) {
  PositionLog log = circle_log(Vec2(0, 0), 20.0, 0.2, 10, 30);
  // Rows 100..149 (5 s) without a measurement; max gap 3 s.
  for (std::size_t i = 100; i < 150; ++i)
    log.rows[i].has_position = false;
  FilterSettings s;
  s.max_gap = 3.0;
  auto tracker = make_tracker<TypeParam>(log, s);
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    const TrackPoint<double> p = tracker.step(log.rows[i]);
    const double since_fix = log.rows[i].t - log.rows[99].t;
    if (i >= 100 && i < 150) {
      EXPECT_EQ(p.status, since_fix > 3.0 + 1e-9 ? TrackStatus::Lost : TrackStatus::Predicted) << i;
      if (p.status == TrackStatus::Lost) {
        EXPECT_TRUE(std::isnan(p.belief.x.x()));
      }
    }
    if (i == 150) {
      EXPECT_EQ(p.status, TrackStatus::Reset);
      EXPECT_EQ(p.reset, ResetCause::Gap);
      EXPECT_EQ(p.belief.x, log.rows[i].z);
      EXPECT_EQ(p.model.kind, MotionKind::Still) << "a restarted track knows no motion yet";
    }
  }
  EXPECT_EQ(tracker.stats().resets_gap, 1u);
  EXPECT_EQ(tracker.stats().lost, 20u);  // 3.1 .. 5.0 s after the last fix
}

TYPED_TEST(Policy, GateRejectsAnOutlierAndRestartsAfterTooManyInARow) {
  PositionLog log = circle_log(Vec2(0, 0), 20.0, 0.2, 20, 20);
  log.rows[200].z += Vec2(30, 0);  // one outlier
  // From row 300 on, the measurements jump 40 m and stay there (a re-association).
  for (std::size_t i = 300; i < log.rows.size(); ++i)
    log.rows[i].z += Vec2(0, 40);
  FilterSettings s;
  s.gate.nis = 13.8;
  s.max_gated = 1.0;
  auto tracker = make_tracker<TypeParam>(log, s);
  Vec2 before = Vec2::Zero();
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    const TrackPoint<double> p = tracker.step(log.rows[i]);
    if (i == 199) before = p.belief.x;
    if (i == 200) {
      EXPECT_EQ(p.status, TrackStatus::Gated);
      EXPECT_GT(p.nis, 13.8);
      EXPECT_LT((p.belief.x - log.truth[i]).norm(), TypeParam::kExactOnCircles ? 1e-6 : 0.1)
          << "the outlier did not pull the state";
      EXPECT_LT((p.belief.x - before).norm(), 0.3) << "one step of motion, no more";
    }
    if (i == 320) {  // 1.0 s of consecutive rejections
      EXPECT_EQ(p.status, TrackStatus::Reset);
      EXPECT_EQ(p.reset, ResetCause::Gated);
    }
  }
  EXPECT_EQ(tracker.stats().resets_gated, 1u);
  EXPECT_EQ(tracker.stats().gated, 1u + 20u);

  // Without a gate the same outlier is taken.
  FilterSettings no_gate;
  no_gate.gate = GateSettings::off();
  auto open = make_tracker<TypeParam>(log, no_gate);
  for (std::size_t i = 0; i <= 200; ++i)
    open.step(log.rows[i]);
  EXPECT_EQ(open.last().status, TrackStatus::Updated);
  EXPECT_GT((open.last().belief.x - log.truth[200]).norm(), 1.0);
}

TYPED_TEST(Policy, CovarianceStaysSymmetricPositiveDefinite) {
  sim::Scenario sc = noisy_eight();
  sc.outliers = 0.02;
  sc.dropout = 0.05;
  sc.jitter = 0.01;
  const PositionLog log = simulated_log(sc);
  FilterSettings s;
  const ResolvedSettings rs = resolve(s, log);
  NoiseModel<double> noise = NoiseModel<double>::from(s);
  TypeParam::set_process_noise(noise, 1e-6);  // tiny process noise drives P towards singular
  TrackerOf<TypeParam> tracker(rs, noise);
  for (const Measurement& m : log.rows) {
    const Mat2& P = tracker.step(m).belief.P;
    ASSERT_EQ(P(0, 1), P(1, 0));
    ASSERT_GT(P(0, 0), 0);
    ASSERT_GT(P(0, 0) * P(1, 1) - P(0, 1) * P(1, 0), 0);
  }
}

// Item 8: numbers that overflow the filter's arithmetic restart the track
// (reset=numerical) instead of carrying inf or NaN on.
TYPED_TEST(Policy, OverflowingMeasurementsRestartInsteadOfPropagatingInfinity) {
  PositionLog log = circle_log(Vec2(0, 0), 20.0, 0.2, 20, 5);
  log.rows[50].z = Vec2(1e300, -1e300);
  auto tracker = make_tracker<TypeParam>(log, FilterSettings{});
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    const TrackPoint<double>& p = tracker.step(log.rows[i]);
    ASSERT_TRUE(p.belief.x.allFinite()) << i;
    ASSERT_TRUE(p.belief.P.allFinite()) << i;
    if (p.status == TrackStatus::Updated) {
      ASSERT_TRUE(std::isfinite(p.nis)) << i;
    }
  }
  EXPECT_GE(tracker.stats().resets_numerical, 1u);
}

// The tracker instantiated with ceres::Jet: d(sum NIS)/d(q) of the model's
// process noise against central differences of double runs.
TYPED_TEST(Policy, DifferentiatesThroughAWholeRunWithCeresJet) {
  using Jet = ceres::Jet<double, 1>;
  sim::Scenario sc = noisy_eight();
  sc.duration = 20;
  sc.dropout = 0.05;
  const PositionLog log = simulated_log(sc);
  FilterSettings s;
  const ResolvedSettings rs = resolve(s, log);
  auto total_nis = [&](auto q) {
    using T = decltype(q);
    NoiseModel<T> noise = NoiseModel<T>::from(s);
    TypeParam::set_process_noise(noise, q);
    TrackerOf<TypeParam, T> tracker(rs, noise);
    T sum = T(0);
    for (const Measurement& m : log.rows) {
      const TrackPoint<T>& p = tracker.step(m);
      if (p.status == TrackStatus::Updated) sum += p.nis;
    }
    return sum;
  };
  const double q = 0.5, h = 1e-5;
  const Jet j = total_nis(Jet(q, 0));
  const double fd = (total_nis(q + h) - total_nis(q - h)) / (2 * h);
  EXPECT_NEAR(j.a, total_nis(q), 1e-9 * std::abs(j.a));
  EXPECT_NEAR(j.v[0], fd, 1e-5 * std::abs(fd) + 1e-6);
  EXPECT_NE(j.v[0], 0.0);
}

}  // namespace
}  // namespace tsp
