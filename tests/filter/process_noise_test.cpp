// The process noise matched to a log's innovations, against the process
// noise the test put in, and the median it promises checked on a run of
// its own.
#include "filter/process_noise.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "filter/model_bank.hpp"
#include "test_logs.hpp"

namespace tsp {
namespace {

// A target whose acceleration is white noise of PSD q per axis (exactly the
// CV model's assumption), sampled every dt, seen with noise sigma. The
// discrete process noise of one step is q [dt^3/3, dt^2/2; dt^2/2, dt] per
// axis (Bar-Shalom, Li & Kirubarajan, eq. 6.2.2-12), drawn by its Cholesky
// factor.
PositionLog white_acceleration_log(double q, double sigma, double dt, std::size_t n,
                                   std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0, 1);
  const double a = std::sqrt(q * dt * dt * dt / 3);  // L = [a 0; b c]
  const double b = q * dt * dt / 2 / a;
  const double c = std::sqrt(q * dt - b * b);
  PositionLog log;
  double p[2] = {0, 0}, v[2] = {3, -1};
  for (std::size_t k = 0; k < n; ++k) {
    Measurement m;
    m.t = dt * static_cast<double>(k);
    m.z = Vec2(p[0] + sigma * g(rng), p[1] + sigma * g(rng));
    log.rows.push_back(m);
    for (int i = 0; i < 2; ++i) {
      const double u = g(rng), w = g(rng);
      p[i] += v[i] * dt + a * u;
      v[i] += b * u + c * w;
    }
  }
  return log;
}

ResolvedSettings given_r(FilterModel model, double sigma, const PositionLog& log) {
  FilterSettings s;
  s.model = model;
  s.noise_from_log = false;
  s.process_noise_from_log = false;
  s.R = Mat2::Identity() * sigma * sigma;
  return resolve(s, log);
}

// Where the model is the truth, matching the median NIS finds the truth's q.
TEST(MatchProcessNoise, RecoversTheWhiteAccelerationOfAConstantVelocityTarget) {
  for (const double q : {0.2, 2.0, 20.0}) {
    const PositionLog log = white_acceleration_log(q, 0.3, 0.05, 20000, 7);
    const ProcessNoiseMatch m = match_process_noise(log, given_r(FilterModel::Cv, 0.3, log));
    ASSERT_TRUE(m.ok) << q;
    EXPECT_EQ(m.at_bound, 0);
    EXPECT_NEAR(m.q / q, 1.0, 0.15) << q;  // one seed: a 20000-row median
    EXPECT_NEAR(m.median_nis, kChiSquare2Median, 0.02 * kChiSquare2Median);
    EXPECT_LE(m.passes, 12);
  }
}

// The median NIS at the matched q, from a run of the filter with that q
// given and its track's own NIS: the chi-square(2) median.
TEST(MatchProcessNoise, TheCircleFiltersMedianNisAtTheMatchIsTheChiSquareMedian) {
  const PositionLog log = testing::simulated_log(testing::noisy_eight());
  FilterSettings s;
  s.noise_from_log = false;
  s.process_noise_from_log = false;
  s.R = Mat2::Identity() * 0.25;  // the scenario's 0.5 m
  const ProcessNoiseMatch m = match_process_noise(log, resolve(s, log));
  ASSERT_TRUE(m.ok);
  s.Q = Mat2::Identity() * m.q;
  std::vector<double> nis;
  Tracker<double> tracker(resolve(s, log), NoiseModel<double>::from(s));
  for (const Measurement& row : log.rows) {
    const TrackPoint<double>& p = tracker.step(row);
    if (p.status == TrackStatus::Updated) nis.push_back(p.nis);
  }
  std::sort(nis.begin(), nis.end());
  const double median = nis[nis.size() / 2];
  EXPECT_NEAR(median, 2 * std::log(2.0), 0.02);
  // And the match is not the old default's q = 1: the eight is slow.
  EXPECT_LT(m.q, 0.8);
}

// A target at rest: the CV model explains it with next to no process
// noise, and the match finds next to none (at its lower bound, or where the
// median of chi-square samples happens to cross 2 ln 2 there).
TEST(MatchProcessNoise, ATargetAtRestNeedsNextToNoProcessNoise) {
  PositionLog log = white_acceleration_log(1e-12, 0.2, 0.1, 3000, 3);
  for (Measurement& m : log.rows)
    m.z -= Vec2(3, -1) * m.t;  // no drift either
  const ProcessNoiseMatch m = match_process_noise(log, given_r(FilterModel::Cv, 0.2, log));
  ASSERT_TRUE(m.ok);
  EXPECT_LT(m.q, 1e-3);  // against 0.2 of the moving targets above
  if (m.at_bound == -1)
    EXPECT_NEAR(m.q, kMinMatchedQ, 1e-12);
  else
    EXPECT_NEAR(m.median_nis, kChiSquare2Median, 0.02);
}

// A long log is matched on blocks of it: the same q as the whole, to the
// median's sampling error.
TEST(MatchProcessNoise, ALongLogIsMatchedOnBlocksOfIt) {
  const PositionLog log = white_acceleration_log(2.0, 0.3, 0.05, 3 * kMatchRows, 11);
  const ProcessNoiseMatch m = match_process_noise(log, given_r(FilterModel::Cv, 0.3, log));
  ASSERT_TRUE(m.ok);
  EXPECT_LE(m.innovations, kMatchRows);
  EXPECT_GT(m.innovations, kMatchRows - 10 * kMatchBlocks);
  EXPECT_NEAR(m.q / 2.0, 1.0, 0.15);
}

TEST(MatchProcessNoise, TooFewUpdatesCannotTell) {
  const PositionLog log = white_acceleration_log(1.0, 0.3, 0.05, 20, 1);
  EXPECT_FALSE(match_process_noise(log, given_r(FilterModel::Circle, 0.3, log)).ok);
}

// resolve() puts the match in place by default, and leaves a given Q alone.
TEST(MatchProcessNoise, ResolveMatchesByDefaultAndKeepsAGivenQ) {
  const PositionLog log = white_acceleration_log(2.0, 0.3, 0.05, 4000, 5);
  FilterSettings s;
  s.model = FilterModel::Cv;
  const ResolvedSettings matched = resolve(s, log);
  EXPECT_EQ(matched.process_noise_source, ProcessNoiseSource::Matched);
  EXPECT_EQ(matched.settings.q_accel, matched.process_noise.q);
  EXPECT_NE(matched.settings.q_accel, s.q_accel);
  s.process_noise_from_log = false;
  const ResolvedSettings given = resolve(s, log);
  EXPECT_EQ(given.process_noise_source, ProcessNoiseSource::Given);
  EXPECT_EQ(given.settings.q_accel, s.q_accel);
  s.model = FilterModel::Circle;
  s.process_noise_from_log = true;
  const ResolvedSettings circle = resolve(s, log);
  EXPECT_EQ(circle.settings.Q, Mat2::Identity() * circle.process_noise.q);
}

}  // namespace
}  // namespace tsp
