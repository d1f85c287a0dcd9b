// Time association: interpolation, offset, tolerance and gaps, by hand.
#include "evaluation/association.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace tsp::eval {
namespace {

using ::testing::ElementsAre;

TimedPath path(std::vector<double> t, std::vector<Vec2> p) {
  return {std::move(t), std::move(p)};
}

void expect_vec(const Vec2& a, const Vec2& b) {
  EXPECT_NEAR(a.x(), b.x(), 1e-12);
  EXPECT_NEAR(a.y(), b.y(), 1e-12);
}

const TimedPath kTruth = path({0, 1, 2, 3}, {{0, 0}, {10, 0}, {20, 10}, {30, 10}});

TEST(Associate, InterpolatesTruthBetweenSamples) {
  const Association a = associate({0.5, 1.0, 2.25, 3.5, -1.0}, kTruth, {0.0, 1.0});
  EXPECT_THAT(a.index, ElementsAre(0, 1, 2));
  EXPECT_EQ(a.unmatched, 2u);  // 3.5 after the end, -1 before the start
  expect_vec(a.truth[0], {5, 0});
  expect_vec(a.truth[1], {10, 0});  // an exact hit
  expect_vec(a.truth[2], {22.5, 10});
  expect_vec(a.direction[0], {1, 0});
  // At a sample the direction is the one through its neighbours: (20, 10).
  expect_vec(a.direction[1], Vec2(2, 1) / std::sqrt(5.0));
  expect_vec(a.direction[2], {1, 0});
}

TEST(Associate, OffsetShiftsTruthTimes) {
  // Truth clock + 0.5 = estimate clock: estimate time 1.0 is truth time 0.5.
  const Association a = associate({1.0, 0.2}, kTruth, {0.5, 1.0});
  EXPECT_THAT(a.index, ElementsAre(0));
  EXPECT_EQ(a.unmatched, 1u);  // 0.2 is before the shifted start 0.5
  expect_vec(a.truth[0], {5, 0});
}

TEST(Associate, TruthFartherThanMaxDtDoesNotMatch) {
  // Samples 1 s apart, max_dt 0.4: only times within 0.4 of both sides, or
  // on a sample, match.
  const Association a = associate({0.5, 1.0, 1.3, 2.0 + 1e-12}, kTruth, {0.0, 0.4});
  EXPECT_THAT(a.index, ElementsAre(1, 3));
  EXPECT_EQ(a.unmatched, 2u);
}

TEST(Associate, GapsInTruthAreNotBridged) {
  const TimedPath gappy = path({0, 1, 5, 6}, {{0, 0}, {1, 0}, {5, 0}, {6, 0}});
  const Association a = associate({0.5, 1.5, 3.0, 4.5, 5.5}, gappy, {0.0, 1.0});
  EXPECT_THAT(a.index, ElementsAre(0, 4));
  EXPECT_EQ(a.unmatched, 3u);
  expect_vec(a.truth[1], {5.5, 0});
}

TEST(Associate, EmptyTruthMatchesNothing) {
  const Association a = associate({0.0, 1.0}, TimedPath{}, {});
  EXPECT_EQ(a.matched(), 0u);
  EXPECT_EQ(a.unmatched, 2u);
}

TEST(Associate, StandingTruthHasNoDirection) {
  const TimedPath still = path({0, 1}, {{3, 4}, {3, 4}});
  const Association a = associate({0.5}, still, {0.0, 1.0});
  ASSERT_EQ(a.matched(), 1u);
  EXPECT_TRUE(a.direction[0].isZero());
}

}  // namespace
}  // namespace tsp::eval
