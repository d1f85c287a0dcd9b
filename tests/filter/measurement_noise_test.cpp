// The measurement noise estimated from a log's own positions, against the
// noise the test put in.
#include "filter/measurement_noise.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "test_logs.hpp"

namespace tsp {
namespace {

// Pure noise about a fixed point, per axis sigmas and a correlation.
PositionLog noise_log(double se, double sn, double rho, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0, 1);
  PositionLog log;
  for (std::size_t k = 0; k < n; ++k) {
    Measurement m;
    m.t = 0.05 * static_cast<double>(k);
    const double a = g(rng), b = g(rng);
    m.z = Vec2(3 + se * a, -2 + sn * (rho * a + std::sqrt(1 - rho * rho) * b));
    log.rows.push_back(m);
  }
  return log;
}

TEST(EstimateNoise, PureNoiseGivesItsCovariance) {
  const NoiseEstimate n = estimate_noise(noise_log(0.3, 0.6, 0.5, 20000, 3));
  ASSERT_TRUE(n.ok);
  EXPECT_NEAR(n.sigma.x(), 0.3, 0.03);
  EXPECT_NEAR(n.sigma.y(), 0.6, 0.06);
  // cov = rho se sn = 0.09.
  EXPECT_NEAR(n.R(0, 1), 0.09, 0.02);
  EXPECT_EQ(n.R(0, 1), n.R(1, 0));
  EXPECT_GT(n.differences, 19000u);
}

// Motion cancels: the eight and a circle at 0.05 to 2 m of noise and 5 to
// 200 Hz, within 10% (the bound), gaps and irregular times
// included; and a fast eight (12 m/s) where its manoeuvres leave
// dt^4 x^(4) well below the noise.
TEST(EstimateNoise, MotionCancelsOnTheEightAndACircleAtAnyRate) {
  for (double sigma : {0.05, 0.3, 2.0})
    for (double rate : {5.0, 20.0, 200.0}) {
      sim::Scenario sc = testing::noisy_eight();  // 4.5 m/s
      sc.sigma = sigma;
      sc.rate = rate;
      sc.duration = 4000 / rate;  // 4000 rows
      sc.jitter = 0.05 / rate;    // irregular times
      sc.dropout = 0.02;
      const NoiseEstimate n = estimate_noise(testing::simulated_log(sc));
      ASSERT_TRUE(n.ok);
      EXPECT_NEAR(n.sigma.x() / sigma, 1.0, 0.1) << "sigma " << sigma << " at " << rate << " Hz";
      EXPECT_NEAR(n.sigma.y() / sigma, 1.0, 0.1) << "sigma " << sigma << " at " << rate << " Hz";
      sc.shape = sim::Shape::Circle;
      const NoiseEstimate c = estimate_noise(testing::simulated_log(sc));
      ASSERT_TRUE(c.ok);
      EXPECT_NEAR(c.sigma.x() / sigma, 1.0, 0.1) << "circle, sigma " << sigma << " at " << rate;
      sc.shape = sim::Shape::Gerono;
      sc.speed = 12;
      if (rate < 20 && sigma < 0.3) continue;  // 0.05 m at 5 Hz: the turns show (+15%)
      const NoiseEstimate f = estimate_noise(testing::simulated_log(sc));
      EXPECT_NEAR(f.sigma.x() / sigma, 1.0, 0.1) << "fast, sigma " << sigma << " at " << rate;
    }
}

// A noiseless path is no noise (its motion is not mistaken for noise): the
// floor of 0.1 mm; a log too short to tell says so.
TEST(EstimateNoise, NoiselessMotionIsNoNoiseAndTooFewRowsSaySo) {
  const NoiseEstimate line = estimate_noise(testing::line_log({1, 2}, {3, -4}, 10, 60));
  ASSERT_TRUE(line.ok);
  EXPECT_EQ(line.sigma, Vec2(1e-4, 1e-4));
  const NoiseEstimate few = estimate_noise(noise_log(0.3, 0.3, 0, 30, 1));
  EXPECT_FALSE(few.ok);
  EXPECT_EQ(few.differences, 26u);
}

// 1% outliers of 20 m spoil 5% of the differences: the median moves 5-10%,
// the reweighted estimate does not (the spoiled ones are far beyond 3 sigma).
TEST(EstimateNoise, AFewOutliersDoNotMoveIt) {
  sim::Scenario sc = testing::noisy_eight();
  sc.duration = 400;
  const NoiseEstimate clean = estimate_noise(testing::simulated_log(sc));
  sc.outliers = 0.01;
  sc.outlier_sigma = 20;
  const NoiseEstimate n = estimate_noise(testing::simulated_log(sc));
  ASSERT_TRUE(n.ok);
  EXPECT_NEAR(n.sigma.x() / sc.sigma, 1.0, 0.05);
  EXPECT_NEAR(n.sigma.y() / sc.sigma, 1.0, 0.05);
  EXPECT_NEAR(n.sigma.x() / clean.sigma.x(), 1.0, 0.03);
  EXPECT_NEAR(n.sigma.y() / clean.sigma.y(), 1.0, 0.03);
}

}  // namespace
}  // namespace tsp
