// The gates (filter/gate.hpp): the chi-square quantile against its CDF, the
// running median against a sort, and the Tracker with every state model on
// logs with outliers injected at known rows: each one rejected, and good
// fixes rejected at no more than the stated rate, also when R is 10x too
// small; the speed and fence gates on fixes placed to fail them.
#include "filter/gate.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <vector>

#include "core/error.hpp"
#include "state_models.hpp"
#include "test_logs.hpp"

namespace tsp {
namespace {

using testing::make_tracker;
using testing::noisy_eight;
using testing::simulated_log;

TEST(ChiSquare2Quantile, IsWhereTheCdfReachesP) {
  // chi-square(2) is exponential with mean 2: P(X <= x) = 1 - exp(-x/2).
  for (double p : {0.5, 0.9, 0.99, 0.999, 0.9999}) {
    const double x = chi_square_2_quantile(p);
    EXPECT_NEAR(1 - std::exp(-x / 2), p, 1e-14) << p;
  }
  EXPECT_NEAR(chi_square_2_quantile(0.999), 13.8155, 1e-4);  // the table's 13.82
  EXPECT_NEAR(chi_square_2_quantile(0.5), 2 * std::log(2.0), 1e-15);
  EXPECT_NEAR(kChiSquare2Median, chi_square_2_quantile(0.5), 1e-15);
  EXPECT_EQ(chi_square_2_quantile(0.0), 0.0);
}

TEST(GateSettings, AGivenThresholdWinsAndIsNotWidened) {
  GateSettings g;
  EXPECT_NEAR(g.threshold(), -2 * std::log(1 - 0.9999), 1e-12);
  EXPECT_TRUE(g.widens());
  g.nis = 9.21;
  EXPECT_EQ(g.threshold(), 9.21);
  EXPECT_FALSE(g.widens());
  g.nis = 0;
  g.probability = 0;
  EXPECT_EQ(g.threshold(), 0.0);
  EXPECT_FALSE(g.any());
  EXPECT_FALSE(GateSettings::off().any());
}

TEST(GateSettings, OutOfRangeNamesTheSetting) {
  const auto message = [](GateSettings g) {
    try {
      g.validate();
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  GateSettings g;
  EXPECT_EQ(message(g), "");
  g.probability = 1;
  EXPECT_EQ(message(g).rfind("gate-probability", 0), 0u);
  g = {};
  g.window = -1;
  EXPECT_EQ(message(g).rfind("gate-window", 0), 0u);
  g = {};
  g.max_speed = -2;
  EXPECT_EQ(message(g).rfind("max-speed", 0), 0u);
  g = {};
  g.fence = {Vec2(10, 0), Vec2(-10, 5), true};
  EXPECT_EQ(message(g).rfind("geofence", 0), 0u);
}

TEST(RunningMedian, IsTheMedianOfTheLastValues) {
  std::mt19937_64 rng(7);
  std::exponential_distribution<double> chi2(0.5);
  for (std::size_t capacity : {1, 2, 5, 50}) {
    RunningMedian m(capacity);
    EXPECT_TRUE(std::isnan(m.median()));
    std::vector<float> all;
    for (int i = 0; i < 400; ++i) {
      // Repeats too: the removal of one copy of a value among equal ones;
      // and values of more digits than a float keeps (compared as floats).
      const double v = i % 7 == 3 ? 1.0 : i % 2 ? std::round(chi2(rng) * 4) / 4 : chi2(rng);
      all.push_back(static_cast<float>(v));
      m.push(v);
      std::vector<double> last(
          all.end() - static_cast<std::ptrdiff_t>(std::min(capacity, all.size())), all.end());
      std::sort(last.begin(), last.end());
      const std::size_t n = last.size();
      const double want =
          n % 2 ? double(last[n / 2]) : 0.5 * (double(last[n / 2 - 1]) + last[n / 2]);
      ASSERT_EQ(m.median(), want) << "capacity " << capacity << " at " << i;
      ASSERT_EQ(m.size(), n);
    }
  }
}

TEST(Gate, WidensByTheMedianScaleAndByARunOfRejections) {
  GateSettings s;
  s.window = 5;
  Gate g(s);
  const double q = chi_square_2_quantile(0.9999), med = 2 * std::log(2.0);
  EXPECT_EQ(g.threshold(), q);
  for (double nis : {0.1, 0.2, 0.3})  // below chi-square(2)'s median: never narrower
    g.observe(nis, false);
  EXPECT_EQ(g.threshold(), q);
  for (double nis : {10.0, 10.0, 10.0})  // the window 0.2, 0.3, 10, 10, 10: median 10
    g.observe(nis, false);
  EXPECT_NEAR(g.scale(), 10 / med, 1e-12);
  EXPECT_NEAR(g.threshold(), q * 10 / med, 1e-9);
  g.observe(1000, true);  // window 0.3, 10, 10, 10, 1000: still 10, one rejection
  EXPECT_EQ(g.rejections_in_a_row(), 1);
  EXPECT_NEAR(g.threshold(), 2 * q * 10 / med, 1e-9);
  g.observe(1000, true);
  EXPECT_NEAR(g.threshold(), 3 * q * 10 / med, 1e-9);
  g.accepted(1.0, Vec2::Zero(), Mat2::Identity());  // a restart
  EXPECT_NEAR(g.threshold(), q * 10 / med, 1e-9);

  // Window 0: the quantile as it is, whatever the NIS.
  s.window = 0;
  Gate fixed(s);
  fixed.observe(50, true);
  fixed.observe(50, true);
  EXPECT_EQ(fixed.threshold(), q);
}

TEST(Gate, SpeedGateAllowsTheTopSpeedAndTheNoise) {
  GateSettings s = GateSettings::off();
  s.max_speed = 10;
  Gate g(s);
  const Mat2 R = Mat2::Identity() * 0.25;
  EXPECT_FALSE(g.too_fast(Vec2(1000, 0), R, 1.0)) << "no accepted state yet";
  g.accepted(0.0, Vec2::Zero(), Mat2::Identity() * 0.75);            // R + P = I: lambda_max 1
  const double allowance = std::sqrt(chi_square_2_quantile(0.999));  // no NIS gate: 99.9%
  EXPECT_FALSE(g.too_fast(Vec2(0, 5 + allowance - 1e-9), R, 0.5));
  EXPECT_TRUE(g.too_fast(Vec2(0, 5 + allowance + 1e-9), R, 0.5));
  EXPECT_FALSE(g.too_fast(Vec2(-3, 4), R, 0.5)) << "any direction";
}

// A noisy eight with 20 m outliers at known rows, one in a hundred.
struct Injected {
  PositionLog log;
  std::set<std::size_t> rows;
};

Injected eight_with_outliers(double duration, unsigned seed) {
  sim::Scenario sc = noisy_eight();
  sc.duration = duration;
  Injected x{simulated_log(sc), {}};
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> angle(0, 2 * M_PI);
  for (std::size_t i = 100; i < x.log.rows.size(); i += 100) {
    const std::size_t k = i + rng() % 50;  // not regular
    if (k >= x.log.rows.size() || !x.log.rows[k].has_position) continue;
    const double a = angle(rng);
    x.log.rows[k].z = x.log.truth[k] + 20.0 * Vec2(std::cos(a), std::sin(a));
    x.rows.insert(k);
  }
  return x;
}

template <typename Tag>
class Gating : public ::testing::Test {};
using Models = ::testing::Types<testing::Circle, testing::Cv, testing::Ctrv, testing::Imm>;
TYPED_TEST_SUITE(Gating, Models);

// The default gate (0.9999, widened) takes every injected outlier out and
// rejects no more good fixes than its 1 - p (plus three standard deviations
// of that binomial count), with each model: the same screen for all.
TYPED_TEST(Gating, RejectsEveryInjectedOutlierAndFewGoodFixes) {
  const Injected x = eight_with_outliers(600, 3);
  FilterSettings s;
  s.R = Mat2::Identity() * 0.25;  // the simulation's
  s.noise_from_log = false;
  s.q_accel = 1;  // the bank's value for the slow eights (settings.hpp)
  auto tracker = make_tracker<TypeParam>(x.log, s);
  std::size_t good = 0, good_rejected = 0;
  for (std::size_t i = 0; i < x.log.rows.size(); ++i) {
    const TrackPoint<double>& p = tracker.step(x.log.rows[i]);
    if (x.rows.count(i)) {
      EXPECT_EQ(p.status, TrackStatus::Gated) << i;
      EXPECT_EQ(p.gate, GateKind::Nis) << i;
      EXPECT_GT(p.gate_ratio, 1.0) << i;
      continue;
    }
    if (!x.log.rows[i].has_position || p.status == TrackStatus::Reset) continue;
    ++good;
    good_rejected += p.status == TrackStatus::Gated;
    if (p.status == TrackStatus::Updated) {
      EXPECT_LE(p.gate_ratio, 1.0) << i;
    }
  }
  ASSERT_GT(x.rows.size(), 100u);
  const double expected = (1 - s.gate.probability) * static_cast<double>(good);
  EXPECT_LE(static_cast<double>(good_rejected), expected + 3 * std::sqrt(expected))
      << good_rejected << " of " << good << " good fixes rejected";
  EXPECT_EQ(tracker.stats().rejected_nis, x.rows.size() + good_rejected);
  EXPECT_EQ(tracker.stats().resets_gated, 0u);
}

struct RunResult {
  double rmse = 0;
  std::size_t rejected = 0, rows = 0;
};

RunResult run(const PositionLog& log, const FilterSettings& s) {
  Tracker<double> tracker(resolve(s, log), NoiseModel<double>::from(s));
  double se = 0;
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    const TrackPoint<double>& p = tracker.step(log.rows[i]);
    se += (p.belief.x - log.truth[i]).squaredNorm();
  }
  return {std::sqrt(se / static_cast<double>(log.rows.size())), tracker.stats().rejected_nis,
          log.rows.size()};
}

// R 10x too small: the fixed threshold rejects a large share of good fixes
// and the error grows; the default gate widens, rejects about the stated
// share, and the run's error is the ungated run's.
TEST(Gating, TenTimesTooSmallAnRDoesNotWreckTheRun) {
  sim::Scenario sc = noisy_eight();
  const PositionLog log = simulated_log(sc);
  FilterSettings s;
  s.R = Mat2::Identity() * (sc.sigma * sc.sigma / 10);
  s.noise_from_log = false;
  FilterSettings open = s, fixed = s;
  open.gate = GateSettings::off();
  fixed.gate = GateSettings::off();
  fixed.gate.nis = chi_square_2_quantile(0.999);
  const RunResult a = run(log, s), b = run(log, open), c = run(log, fixed);
  EXPECT_GT(c.rejected, c.rows / 10) << "the unwidened gate, for contrast";
  EXPECT_LE(a.rejected, 5u + a.rows / 1000) << a.rejected << " of " << a.rows;
  EXPECT_NEAR(a.rmse / b.rmse, 1.0, 0.03) << a.rmse << " vs " << b.rmse << " without a gate";
}

// A fix faster than max-speed from the last accepted state is rejected as
// `speed` before the filter sees it (no NIS); at the top speed it passes.
TYPED_TEST(Gating, SpeedGateRejectsAJumpTheTargetCannotFly) {
  PositionLog log = testing::line_log(Vec2(0, 0), Vec2(5, 0), 20, 10);
  log.rows[100].z += Vec2(0, 6);  // 6 m in 0.05 s
  FilterSettings s;
  s.gate = GateSettings::off();
  s.gate.max_speed = 8;
  s.noise_from_log = false;
  auto tracker = make_tracker<TypeParam>(log, s);
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    const TrackPoint<double>& p = tracker.step(log.rows[i]);
    if (i == 100) {
      EXPECT_EQ(p.status, TrackStatus::Gated);
      EXPECT_EQ(p.gate, GateKind::Speed);
      EXPECT_TRUE(std::isnan(p.nis));
    } else {
      EXPECT_NE(p.status, TrackStatus::Gated) << i;
    }
  }
  EXPECT_EQ(tracker.stats().rejected_speed, 1u);
  EXPECT_EQ(tracker.stats().gated, 1u);
}

// Fixes outside the fence are rejected as `fence` and never start a track;
// they do not count toward max-gated.
TYPED_TEST(Gating, FenceRejectsFixesOutsideAndStartsNoTrackThere) {
  PositionLog log = testing::line_log(Vec2(-30, 0), Vec2(5, 0), 20, 12);  // -30 .. 30 m
  FilterSettings s;
  s.gate = GateSettings::off();
  s.gate.fence = {Vec2(-20, -5), Vec2(20, 5), true};
  s.noise_from_log = false;
  s.max_gap = 10;
  auto tracker = make_tracker<TypeParam>(log, s);
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    const TrackPoint<double>& p = tracker.step(log.rows[i]);
    const double e = log.rows[i].z.x();
    if (e < -20) {
      EXPECT_EQ(p.status, TrackStatus::Lost) << i;
    } else if (e > 20) {
      EXPECT_EQ(p.status, TrackStatus::Gated) << i;
    } else {
      EXPECT_NE(p.status, TrackStatus::Gated) << i;
    }
    EXPECT_EQ(p.gate, e < -20 || e > 20 ? GateKind::Fence : GateKind::None) << i;
  }
  EXPECT_EQ(tracker.stats().resets_gated, 0u) << "a fenced row never restarts a track";
  EXPECT_EQ(tracker.stats().resets_first, 1u);
  EXPECT_EQ(tracker.stats().rejected_fence,
            static_cast<std::size_t>(
                std::count_if(log.rows.begin(), log.rows.end(),
                              [](const Measurement& m) { return std::abs(m.z.x()) > 20; })));
}

// With a fixed threshold the ratio is nis / threshold, and > 1 exactly on gated rows.
TEST(Gating, TheTestRatioIsTheNisOverTheThreshold) {
  const Injected x = eight_with_outliers(60, 4);
  FilterSettings s;
  s.gate.nis = 9.21;
  Tracker<double> tracker(resolve(s, x.log), NoiseModel<double>::from(s));
  std::size_t ratios = 0;
  for (const Measurement& m : x.log.rows) {
    const TrackPoint<double>& p = tracker.step(m);
    if (p.status != TrackStatus::Updated && p.status != TrackStatus::Gated) continue;
    EXPECT_EQ(p.gate_ratio, p.nis / 9.21);
    EXPECT_EQ(p.gate_ratio > 1, p.status == TrackStatus::Gated);
    ++ratios;
  }
  EXPECT_GT(ratios, 1000u);
}

}  // namespace
}  // namespace tsp
