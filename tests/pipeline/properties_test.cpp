// Numerical properties of whole runs (issue 11, item 6): over many random
// and adversarial logs, every model's track and predictions stay finite,
// every covariance stays symmetric positive definite, and the degenerate
// motions (a target that stops, a straight line, a circle of radius near
// zero, GNSS-sized coordinates, gaps of a million seconds) give the
// behaviour documented for them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "../filter/test_logs.hpp"
#include "checked_rows.hpp"
#include "pipeline/filter_run.hpp"

namespace tsp {
namespace {

using testing::CheckedRows;
using testing::rmse;

const FilterModel kModels[] = {FilterModel::Circle, FilterModel::Cv, FilterModel::Ctrv,
                               FilterModel::Imm};

// Runs every model over `log` with the defaults and checks every row.
void expect_sound(const PositionLog& log, const std::string& what,
                  FilterSettings settings = FilterSettings{}) {
  for (FilterModel model : kModels) {
    settings.model = model;
    CheckedRows rows;
    const FilterRun run = run_filter(log, settings, &rows, {}, RunThreads::One);
    EXPECT_EQ(rows.tracks, log.rows.size()) << what << ", " << to_string(model);
    EXPECT_GT(rows.predictions, 0u) << what << ", " << to_string(model);
    for (const std::string& f : rows.faults)
      ADD_FAILURE() << what << ", " << to_string(model) << ": " << f;
    if (run.has_truth) {
      EXPECT_TRUE(std::isfinite(run.truth.filtered_rmse)) << what << ", " << to_string(model);
    }
  }
}

// Random logs: shapes, speeds, rates, noise, timestamp jitter, dropouts,
// bursts and outliers drawn from wide ranges, 40 of them, every model.
TEST(RunProperties, RandomLogsKeepEveryCovarianceSymmetricPositiveDefinite) {
  std::mt19937_64 rng(20261216);
  auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<>(lo, hi)(rng);
  };
  auto log_uniform = [&](double lo, double hi) {
    return std::exp(uniform(std::log(lo), std::log(hi)));
  };
  const sim::Shape shapes[] = {sim::Shape::Gerono, sim::Shape::Bernoulli, sim::Shape::Circle,
                               sim::Shape::StraightTurnStraight};
  for (int k = 0; k < 40; ++k) {
    sim::Scenario sc;
    sc.shape = shapes[k % 4];
    sc.speed = log_uniform(0.2, 40);
    sc.size = log_uniform(1, 200);
    sc.rate = log_uniform(2, 200);
    sc.duration = std::max(4.0, 600.0 / sc.rate);  // about 600 rows
    sc.sigma = log_uniform(1e-4, 5);
    sc.jitter = uniform(0, 0.2) / sc.rate;
    sc.dropout = uniform(0, 0.3);
    sc.burst_rate = uniform(0, 0.05);
    sc.outliers = uniform(0, 0.05);
    sc.clockwise = k % 3 == 0;
    sc.seed = 100 + k;
    std::ostringstream what;
    what << "random log " << k << " (speed " << sc.speed << ", size " << sc.size << ", rate "
         << sc.rate << ", sigma " << sc.sigma << ")";
    expect_sound(testing::simulated_log(sc), what.str());
  }
}

// A log of `n` rows at `rate` Hz from position(t), with Gaussian noise `sigma`.
template <typename Path>
PositionLog log_of(Path position, int n, double rate, double sigma, std::uint64_t seed,
                   double t0 = 0) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<> noise(0, 1);
  PositionLog log;
  log.path = "made";
  for (int k = 0; k < n; ++k) {
    Measurement m;
    m.t = t0 + k / rate;
    const Vec2 truth = position(m.t - t0);
    m.z = truth + sigma * Vec2(noise(rng), noise(rng));
    log.rows.push_back(m);
    log.truth.push_back(truth);
    log.line.push_back(k + 2);
  }
  return log;
}

// A target that hovers: positions with noise only, and exactly repeated
// positions (no noise at all: the noise estimate is zero, and the motion fit
// has nothing to rotate).
TEST(RunProperties, ATargetThatStopsStaysWhereItIs) {
  const Vec2 at(3, -4);
  const PositionLog noisy = log_of([&](double) { return at; }, 400, 20, 0.3, 1);
  expect_sound(noisy, "hovering with 0.3 m noise");
  CheckedRows rows;
  run_filter(noisy, FilterSettings{}, &rows, {}, RunThreads::One);
  // Averaging many fixes of one point: better than one fix (0.3 sqrt 2 = 0.42 m).
  EXPECT_LT(rmse(rows, noisy, 100, noisy.rows.size()), 0.3) << "hovering, circle";

  const PositionLog still = log_of([&](double) { return at; }, 400, 20, 0.0, 1);
  expect_sound(still, "hovering, no noise");
  CheckedRows exact;
  run_filter(still, FilterSettings{}, &exact, {}, RunThreads::One);
  EXPECT_LT(rmse(exact, still, 0, still.rows.size()), 1e-6) << "hovering exactly, circle";

  // Flies east at 5 m/s for 10 s, then stops dead for 20 s.
  const PositionLog stops =
      log_of([](double t) { return Vec2(5 * std::min(t, 10.0), 0); }, 600, 20, 0.1, 2);
  expect_sound(stops, "flies then stops");
  CheckedRows after;
  run_filter(stops, FilterSettings{}, &after, {}, RunThreads::One);
  // Settled again 5 s after the stop: within the noise.
  EXPECT_LT(rmse(after, stops, 300, stops.rows.size()), 0.1) << "after the stop, circle";
}

// A noiseless straight line: the circle fit sees no rotation (straight,
// METHOD.md item 2) and the track is exact once the fit has its window.
TEST(RunProperties, ANoiselessStraightLineIsTrackedExactly) {
  const PositionLog line = testing::line_log(Vec2(10, -20), Vec2(3, 4), 20, 30);
  expect_sound(line, "noiseless line");
  CheckedRows rows;
  run_filter(line, FilterSettings{}, &rows, {}, RunThreads::One);
  // Until the fit window (2 s, 40 rows) fills, the model has no motion
  // input and lags by less than a step (0.25 m); from then on, exact.
  EXPECT_LT(rmse(rows, line, 0, 40), 0.25);
  EXPECT_LT(rmse(rows, line, 40, line.rows.size()), 1e-9);
}

// Circles of radius 1 mm to 10 cm flown in well under a second: the fitted
// centre lies within the noise of every fix, the turn rate is large.
TEST(RunProperties, ACircleOfRadiusNearZeroStaysFinite) {
  for (double radius : {1e-3, 1e-2, 1e-1}) {
    const double w = 6.0;  // rad/s
    const PositionLog tiny = testing::circle_log(Vec2(1, 1), radius, w, 30, 20);
    expect_sound(tiny, "noiseless circle of radius " + std::to_string(radius));
    const PositionLog noisy = log_of(
        [&](double t) { return Vec2(1 + radius * std::cos(w * t), 1 + radius * std::sin(w * t)); },
        600, 30, 0.05, 3);
    expect_sound(noisy, "noisy circle of radius " + std::to_string(radius));
    CheckedRows rows;
    run_filter(noisy, FilterSettings{}, &rows, {}, RunThreads::One);
    // The track stays near the point the target circles: within the radius
    // and the noise (0.05 m per axis) of it.
    EXPECT_LT(rmse(rows, noisy, 100, noisy.rows.size()), radius + 0.05) << radius;
  }
}

// The same flight at the origin and 4.5e6 m from it (UTM-sized northings,
// ECEF-sized offsets): the errors agree to well within the noise, so
// nothing is lost to cancellation in the differences of large coordinates.
TEST(RunProperties, GnssSizedCoordinatesTrackAsWellAsLocalOnes) {
  sim::Scenario sc = testing::noisy_eight();
  sc.duration = 60;
  const PositionLog local = testing::simulated_log(sc);
  PositionLog far = local;
  const Vec2 offset(4.5e6, 4.5e6);
  for (Measurement& m : far.rows)
    m.z += offset;
  for (Vec2& p : far.truth)
    p += offset;
  expect_sound(far, "eight 4.5e6 m from the origin");
  for (FilterModel model : kModels) {
    FilterSettings s;
    s.model = model;
    for (const char* predictor : {"paper", "cv", "ct", "lap", "auto"}) {
      s.predictor = predictor;
      const FilterRun a = run_filter(local, s, nullptr, {}, RunThreads::One);
      const FilterRun b = run_filter(far, s, nullptr, {}, RunThreads::One);
      // Coordinates of 4.5e6 m carry about 1e-9 m of rounding: the two runs
      // agree to 1e-4 of the noise (0.5 m).
      EXPECT_NEAR(b.truth.filtered_rmse, a.truth.filtered_rmse, 5e-5) << to_string(model);
      // auto weighs its members by their records and skips one that weighed
      // nothing until its record is due: a threshold that rounding can tip,
      // so its error may move by a little, never by cancellation's
      // metres (measured: 0.6% at 3 s).
      const bool chooses = std::string(predictor) == "auto";
      for (std::size_t h = 0; h < a.truth.prediction_rmse.size(); ++h)
        EXPECT_NEAR(b.truth.prediction_rmse[h], a.truth.prediction_rmse[h],
                    chooses ? 0.02 * a.truth.prediction_rmse[h] : 5e-4)
            << to_string(model) << ", " << predictor << ", horizon " << h;
    }
  }
}

// Gaps of a million seconds, and times of 1e9 s: the track is lost at
// max-gap and restarts on the next fix (one Gap reset per gap), and the
// times' magnitude costs no accuracy.
TEST(RunProperties, AMillionSecondGapRestartsTheTrack) {
  sim::Scenario sc;
  sc.shape = sim::Shape::Circle;
  sc.duration = 30;
  sc.sigma = 0.2;
  const PositionLog piece = testing::simulated_log(sc);
  const int pieces = 3;
  auto flights_from = [&](double t0) {
    PositionLog log;
    log.path = "gapped";
    for (int k = 0; k < pieces; ++k) {
      for (std::size_t i = 0; i < piece.rows.size(); ++i) {
        Measurement m = piece.rows[i];
        m.t += t0 + k * 1e6;
        log.rows.push_back(m);
        log.truth.push_back(piece.truth[i]);
        log.line.push_back(log.rows.size() + 1);
      }
    }
    return log;
  };
  const PositionLog late = flights_from(1e9), early = flights_from(0);
  expect_sound(late, "three flights a million seconds apart at t = 1e9 s");
  for (FilterModel model : kModels) {
    FilterSettings s;
    s.model = model;
    const FilterRun gapped = run_filter(late, s, nullptr, {}, RunThreads::One);
    EXPECT_EQ(gapped.stats.resets_first, 1u) << to_string(model);
    EXPECT_EQ(gapped.stats.resets_gap, static_cast<std::size_t>(pieces - 1)) << to_string(model);
    EXPECT_EQ(gapped.time_gaps, static_cast<std::size_t>(pieces - 1)) << to_string(model);
    EXPECT_NEAR(gapped.longest_gap, 1e6 - (piece.rows.back().t - piece.rows.front().t), 1e-3);
    // At 1e9 s a double resolves 1.2e-7 s, against steps of 0.05 s: the same
    // flights from t = 0 give the same errors.
    const FilterRun from_zero = run_filter(early, s, nullptr, {}, RunThreads::One);
    EXPECT_NEAR(gapped.truth.filtered_rmse, from_zero.truth.filtered_rmse, 1e-5)
        << to_string(model);
    // With the noise given (not estimated from the whole log), each flight
    // after a gap is filtered as if it were alone: the restart forgets.
    s.noise_from_log = s.process_noise_from_log = false;
    s.R = Mat2::Identity() * 0.04;
    const FilterRun fixed = run_filter(late, s, nullptr, {}, RunThreads::One);
    const FilterRun alone = run_filter(piece, s, nullptr, {}, RunThreads::One);
    EXPECT_NEAR(fixed.truth.filtered_rmse, alone.truth.filtered_rmse, 1e-6) << to_string(model);
  }
}

}  // namespace
}  // namespace tsp
