// The smoothed track of a log (pipeline/smooth_run.hpp): through the
// Tracker's own recording against the dense batch solution, segments at a
// gap and a restart, and the error on the figure of eight.
#include "pipeline/smooth_run.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../filter/batch_smoother.hpp"
#include "../filter/test_logs.hpp"
#include "core/error.hpp"
#include "pipeline/filter_run.hpp"

namespace tsp {
namespace {

using testing::batch_smooth;
using testing::ChainStep;
using testing::cv_step;

double rmse_against_truth(const PositionLog& log, const std::vector<SmoothedPoint>& s) {
  double se = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (std::isfinite(s[i].x.x()) && log.truth[i].allFinite()) {
      se += (s[i].x - log.truth[i]).squaredNorm();
      ++n;
    }
  return std::sqrt(se / static_cast<double>(n));
}

// --model cv is a linear KF: its smoothed track must be the batch solution
// of the chain it assumes, written out here (a track starts at its fix, at
// rest with kStartSpeedSigma, white acceleration of PSD q-accel, Phi and
// Qd exact for each irregular dt; rows without a fix are predicted only).
TEST(SmoothTrack, ConstantVelocityModelEqualsTheDenseBatchSolution) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> dt(0.03, 0.4);
  std::normal_distribution<double> noise(0.0, 0.5);
  PositionLog log;
  log.path = "cv";
  double t = 0;
  for (int k = 0; k < 36; ++k) {
    Measurement m;
    m.t = t += dt(rng);
    m.has_position = k % 6 != 4;
    if (m.has_position) m.z = Vec2(2 * t + noise(rng), std::sin(t) + noise(rng));
    log.rows.push_back(m);
  }
  FilterSettings s;
  s.model = FilterModel::Cv;
  const double q = s.q_accel;
  const std::vector<SmoothedPoint> smoothed = smooth_track(log, s);

  std::vector<ChainStep<4>> steps(log.rows.size());
  for (std::size_t k = 1; k < steps.size(); ++k) {
    steps[k] = cv_step(log.rows[k].t - log.rows[k - 1].t, q);
    if (log.rows[k].has_position) steps[k].z = log.rows[k].z;
  }
  Eigen::Vector4d m0;
  m0 << log.rows[0].z, 0, 0;
  Eigen::Matrix4d P0 = Eigen::Matrix4d::Zero();
  P0.topLeftCorner<2, 2>() = s.R;
  P0.bottomRightCorner<2, 2>() = 100 * Mat2::Identity();  // 10 m/s per axis
  const auto batch = batch_smooth<4>(m0, P0, steps, s.R);
  ASSERT_EQ(smoothed.size(), log.rows.size());
  for (std::size_t k = 0; k < smoothed.size(); ++k) {
    SCOPED_TRACE(k);
    EXPECT_EQ(smoothed[k].t, log.rows[k].t);
    EXPECT_LT((smoothed[k].x - batch.x[k].head<2>()).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((smoothed[k].P - batch.P[k].topLeftCorner<2, 2>()).cwiseAbs().maxCoeff(), 1e-9);
  }
}

// A gap longer than max-gap (lost rows, then a restart): the part before it
// is smoothed as the log cut there, the part after as the log from the
// restart on, and the lost rows have no value.
TEST(SmoothTrack, AGapAndARestartSmoothTheSegmentsIndependently) {
  for (FilterModel model : {FilterModel::Circle, FilterModel::Cv, FilterModel::Ctrv}) {
    SCOPED_TRACE(to_string(model));
    sim::Scenario sc = testing::noisy_eight();
    sc.duration = 60;
    PositionLog log = testing::simulated_log(sc);
    const std::size_t gap_from = 600, gap_to = 700;  // 30-35 s, max-gap 3 s
    for (std::size_t i = gap_from; i < gap_to; ++i)
      log.rows[i].has_position = false;
    FilterSettings s;
    s.model = model;
    // R and Q given: the pieces would each estimate their own.
    s.noise_from_log = false;
    s.process_noise_from_log = false;
    const std::vector<SmoothedPoint> whole = smooth_track(log, s);

    PositionLog before = log, after = log;
    before.rows.resize(gap_from);
    before.truth.resize(gap_from);
    after.rows.erase(after.rows.begin(), after.rows.begin() + gap_to);
    after.truth.erase(after.truth.begin(), after.truth.begin() + gap_to);
    const std::vector<SmoothedPoint> a = smooth_track(before, s), b = smooth_track(after, s);

    for (std::size_t i = 0; i < gap_from; ++i) {
      ASSERT_TRUE(whole[i].has_estimate()) << i;
      EXPECT_EQ(whole[i].x, a[i].x) << i;
      EXPECT_EQ(whole[i].P, a[i].P) << i;
    }
    std::size_t lost = 0;
    for (std::size_t i = gap_from; i < gap_to; ++i)
      if (!whole[i].has_estimate()) {
        ++lost;
        EXPECT_TRUE(std::isnan(whole[i].P(0, 0))) << i;
      }
    EXPECT_GT(lost, 30u) << "the gap should lose the track";
    for (std::size_t i = gap_to; i < log.rows.size(); ++i) {
      EXPECT_EQ(whole[i].x, b[i - gap_to].x) << i;
      EXPECT_EQ(whole[i].P, b[i - gap_to].P) << i;
    }
    // ... and the rows predicted through the gap's first 3 s are smoothed
    // as part of the first track, not left as they were.
    EXPECT_TRUE(whole[gap_from + 10].has_estimate());
  }
}

// The bar: below 0.8 x the forward filter's RMSE on the eight.
TEST(SmoothTrack, BelowFourFifthsOfTheForwardErrorOnTheSimulatedEight) {
  const PositionLog log = testing::simulated_log(testing::noisy_eight());
  for (FilterModel model : {FilterModel::Circle, FilterModel::Cv, FilterModel::Ctrv}) {
    SCOPED_TRACE(to_string(model));
    FilterSettings s;
    s.model = model;
    const double forward = run_filter(log, s).truth.filtered_rmse;
    const double smoothed = rmse_against_truth(log, smooth_track(log, s));
    EXPECT_LT(smoothed, 0.8 * forward) << smoothed << " m against " << forward << " m";
  }
}

TEST(SmoothTrack, TheImmIsRefusedNamingBothOptions) {
  FilterSettings s;
  s.model = FilterModel::Imm;
  const PositionLog log = testing::line_log({0, 0}, {1, 0}, 10, 5);
  try {
    smooth_track(log, s);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--smooth"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--model imm"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tsp
