// Every metric on a case small enough to work out by hand.
#include "evaluation/metrics.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace tsp::eval {
namespace {

TEST(Percentile, InterpolatesBetweenClosestRanks) {
  EXPECT_DOUBLE_EQ(percentile({4, 1, 3, 2}, 50), 2.5);
  EXPECT_DOUBLE_EQ(percentile({4, 1, 3, 2}, 95), 3.85);  // rank 2.85: 3 + 0.85
  EXPECT_DOUBLE_EQ(percentile({4, 1, 3, 2}, 0), 1);
  EXPECT_DOUBLE_EQ(percentile({4, 1, 3, 2}, 100), 4);
  EXPECT_DOUBLE_EQ(percentile({7}, 95), 7);
  EXPECT_THROW(percentile({}, 50), std::invalid_argument);
}

// By selection, not a sort: repeated values, and a rank whose neighbour
// above is not the next value written.
TEST(Percentile, BySelectionAsBySort) {
  EXPECT_DOUBLE_EQ(percentile({5, 1, 4, 1, 3}, 30), 1.4);  // 1 1 3 4 5: rank 1.2, 1 + 0.2 * 2
  EXPECT_DOUBLE_EQ(percentile({2, 2, 2}, 60), 2);
  EXPECT_DOUBLE_EQ(percentile({10, 0, 30, 20}, 25), 7.5);  // rank 0.75 between 0 and 10
}

TEST(ErrorStats, OfTenValuesInNoOrder) {
  const ErrorStats s = error_stats({9, 1, 8, 2, 7, 3, 6, 4, 5, 10});
  EXPECT_DOUBLE_EQ(s.median, 5.5);  // rank 4.5
  EXPECT_DOUBLE_EQ(s.p5, 1.45);     // rank 0.45
  EXPECT_DOUBLE_EQ(s.p95, 9.55);    // rank 8.55
  EXPECT_DOUBLE_EQ(s.mean, 5.5);
  EXPECT_DOUBLE_EQ(s.max, 10);
}

TEST(ErrorStats, OfTwoValues) {
  const ErrorStats s = error_stats({3, 4});
  EXPECT_EQ(s.count, 2u);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(12.5));
  EXPECT_DOUBLE_EQ(s.mean, 3.5);
  EXPECT_DOUBLE_EQ(s.median, 3.5);
  EXPECT_DOUBLE_EQ(s.p5, 3.05);
  EXPECT_DOUBLE_EQ(s.p95, 3.95);
  EXPECT_DOUBLE_EQ(s.max, 4);
  EXPECT_THROW(error_stats({}), std::invalid_argument);
}

TEST(PositionErrors, PerAxisAndNorm) {
  const PositionErrors e = position_errors({{3, 0}, {0, -4}, {3, 4}}, {{0, 0}, {0, 0}, {0, 0}});
  EXPECT_EQ(e.norm.count, 3u);
  EXPECT_DOUBLE_EQ(e.norm.rmse, std::sqrt((9 + 16 + 25) / 3.0));
  EXPECT_DOUBLE_EQ(e.norm.median, 4);
  EXPECT_DOUBLE_EQ(e.norm.max, 5);
  EXPECT_DOUBLE_EQ(e.east.rmse, std::sqrt(18 / 3.0));
  EXPECT_DOUBLE_EQ(e.east.mean, 2);
  EXPECT_DOUBLE_EQ(e.north.max, 4);
  EXPECT_DOUBLE_EQ(e.north.mean, 8 / 3.0);
  EXPECT_DOUBLE_EQ(e.bias.x(), 2);
  EXPECT_DOUBLE_EQ(e.bias.y(), 0);
  EXPECT_THROW(position_errors({}, {}), std::invalid_argument);
  EXPECT_THROW(position_errors({{0, 0}}, {}), std::invalid_argument);
}

TEST(TrackErrors, RatioIsFilteredOverRawRmse) {
  const PositionErrors filtered = position_errors({{1, 0}}, {{0, 0}});
  const PositionErrors raw = position_errors({{0, 4}}, {{0, 0}});
  EXPECT_DOUBLE_EQ(track_errors(filtered, raw).ratio, 0.25);
}

TEST(HorizonErrors, SplitsAlongAndAcrossTheTruthsDirection) {
  // Truth heading east: along = error east, cross = error north (+ left).
  const HorizonErrors h =
      horizon_errors(2.0, {{1, 2}, {-3, -1}, {0, 5}}, {{0, 0}, {0, 0}, {0, 0}},
                     {{1, 0}, {1, 0}, {0, 0}});  // the third stands still: no split
  EXPECT_EQ(h.horizon, 2.0);
  EXPECT_EQ(h.norm.count, 3u);
  EXPECT_DOUBLE_EQ(h.norm.rmse, std::sqrt((5 + 10 + 25) / 3.0));
  EXPECT_EQ(h.along.count, 2u);
  EXPECT_DOUBLE_EQ(h.along.rmse, std::sqrt(5.0));
  EXPECT_DOUBLE_EQ(h.along_bias, -1);
  EXPECT_DOUBLE_EQ(h.cross.rmse, std::sqrt(2.5));
  // Heading north: along = error north, and an error east is to the right.
  const HorizonErrors n = horizon_errors(1.0, {{2, -1}}, {{0, 0}}, {{0, 1}});
  EXPECT_DOUBLE_EQ(n.along_bias, -1);
  EXPECT_DOUBLE_EQ(n.along.max, 1);
  EXPECT_DOUBLE_EQ(n.cross.max, 2);
}

TEST(Nees, IsTheMahalanobisSquare) {
  EXPECT_DOUBLE_EQ(nees({1, 2}, Mat2{{1, 0}, {0, 4}}), 2);
  // P = [2 1; 1 2], P^-1 = [2 -1; -1 2] / 3: (1,1) gives 2/3.
  EXPECT_NEAR(nees({1, 1}, Mat2{{2, 1}, {1, 2}}), 2.0 / 3.0, 1e-15);
  EXPECT_TRUE(std::isnan(nees({1, 1}, Mat2{{1, 2}, {2, 1}})));  // not positive definite
}

TEST(ChiSquareTest, FractionInsideAndTheRunsInterval) {
  const ChiSquareTest c = chi_square_test({0.01, 1, 2, 10}, 2);
  EXPECT_EQ(c.count, 4u);
  EXPECT_DOUBLE_EQ(c.mean, 13.01 / 4);
  EXPECT_NEAR(c.lower, 0.050636, 1e-6);
  EXPECT_NEAR(c.upper, 7.377759, 1e-6);
  EXPECT_DOUBLE_EQ(c.fraction_inside, 0.5);
  // Mean of 4 values of 2 dof: chi2(8) quantiles 2.179731 and 17.534546, over 4.
  EXPECT_NEAR(c.mean_lower, 2.179731 / 4, 1e-6);
  EXPECT_NEAR(c.mean_upper, 17.534546 / 4, 1e-6);
  EXPECT_TRUE(c.mean_inside);
  EXPECT_FALSE(chi_square_test({10, 10, 10, 10}, 2).mean_inside);
  EXPECT_THROW(chi_square_test({}, 2), std::invalid_argument);
}

TEST(PredictionCoverage, FractionInsideTheEllipseAndTheMeansInterval) {
  // 2 dof: chi2inv(p, 2) = -2 ln(1 - p), 5.991 at 95%. 1 and 5.99 lie
  // inside, 6 and 10 outside.
  const PredictionCoverage c = prediction_coverage({1, 5.99, 6, 10});
  EXPECT_EQ(c.count, 4u);
  EXPECT_NEAR(c.ellipse, -2 * std::log(0.05), 1e-9);
  EXPECT_DOUBLE_EQ(c.inside, 0.5);
  EXPECT_DOUBLE_EQ(c.nees.mean, 22.99 / 4);
  // The mean of 4 values of 2 dof: chi2(8) quantiles 2.179731 and 17.534546, over 4.
  EXPECT_NEAR(c.nees.mean_lower, 2.179731 / 4, 1e-6);
  EXPECT_NEAR(c.nees.mean_upper, 17.534546 / 4, 1e-6);
  // At 90%: the ellipse -2 ln 0.1 = 4.605 holds 1 only.
  const PredictionCoverage c90 = prediction_coverage({1, 5.99, 6, 10}, 0.90);
  EXPECT_NEAR(c90.ellipse, -2 * std::log(0.1), 1e-9);
  EXPECT_DOUBLE_EQ(c90.inside, 0.25);
  EXPECT_THROW(prediction_coverage({}), std::invalid_argument);
}

TEST(Autocorrelation, OfAnAlternatingSequence) {
  std::vector<double> x;
  for (int i = 0; i < 12; ++i)
    x.push_back(i % 2 ? -1.0 : 1.0);
  const Autocorrelation a = autocorrelation(x, 3);
  EXPECT_EQ(a.n, 12u);
  EXPECT_DOUBLE_EQ(a.band, 2 / std::sqrt(12.0));
  EXPECT_THAT(
      a.rho, ::testing::ElementsAre(::testing::DoubleEq(-11.0 / 12), ::testing::DoubleEq(10.0 / 12),
                                    ::testing::DoubleEq(-9.0 / 12)));
  EXPECT_EQ(a.outside, 3u);
  EXPECT_THROW(autocorrelation({1, 2, 3}, 3), std::invalid_argument);
}

TEST(Autocorrelation, OfASpikeIsInsideTheBand) {
  std::vector<double> x(20, 0.0);
  x[10] = 1;
  const Autocorrelation a = autocorrelation(x, 5);
  // Mean 1/20: each lag pairs the spike with two background values (sum
  // -2 * 0.95 * 0.05) and 18 - k background pairs.
  const double c0 = 0.95 * 0.95 + 19 * 0.05 * 0.05;
  for (std::size_t k = 1; k <= 5; ++k)
    EXPECT_NEAR(a.rho[k - 1], (-2 * 0.95 * 0.05 + (18.0 - k) * 0.05 * 0.05) / c0, 1e-14);
  EXPECT_EQ(a.outside, 0u);
}

TEST(CountStatuses, CountsRowsAndResetCauses) {
  using S = TrackStatus;
  using C = ResetCause;
  const StatusCounts c =
      count_statuses({S::Reset, S::Updated, S::Updated, S::Predicted, S::Gated, S::Reset, S::Lost},
                     {C::FirstFix, C::None, C::None, C::None, C::None, C::Gap, C::None});
  EXPECT_EQ(c.rows, 7u);
  EXPECT_EQ(c.updated, 2u);
  EXPECT_EQ(c.predicted, 1u);
  EXPECT_EQ(c.gated, 1u);
  EXPECT_EQ(c.reset, 2u);
  EXPECT_EQ(c.lost, 1u);
  EXPECT_EQ(c.reset_first_fix, 1u);
  EXPECT_EQ(c.reset_gap, 1u);
  EXPECT_EQ(c.reset_gated + c.reset_numerical, 0u);
  EXPECT_THROW(count_statuses({S::Reset}, {C::None}), std::invalid_argument);
  EXPECT_THROW(count_statuses({S::Updated, S::Lost}, {C::None}), std::invalid_argument);
}

}  // namespace
}  // namespace tsp::eval
