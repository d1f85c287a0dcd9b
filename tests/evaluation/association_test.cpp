// Time association: interpolation, offset, tolerance and gaps, by hand.
#include "evaluation/association.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"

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

// The search goes on from where the last query's ended (queries are in time
// order nearly always); one that goes back, repeats, or leaps far along a
// long truth finds the same samples as if asked alone.
TEST(Associate, QueriesOutOfOrderFindTheSameTruthAsInOrder) {
  std::vector<double> t;
  std::vector<Vec2> p;
  for (int i = 0; i <= 1000; ++i) {
    t.push_back(i);
    p.emplace_back(2.0 * i, 0);  // x = 2 t along the whole path
  }
  const TimedPath truth = path(t, p);
  const Association a =
      associate({999.5, 0.25, 0.25, 500.0, 3.75, 1000.0, 1000.5, 2.5, 999.0}, truth, {0.0, 1.0});
  EXPECT_THAT(a.index, ElementsAre(0, 1, 2, 3, 4, 5, 7, 8));
  EXPECT_EQ(a.unmatched, 1u);  // 1000.5, past the end
  for (std::size_t k = 0; k < a.matched(); ++k) {
    const double q[] = {999.5, 0.25, 0.25, 500.0, 3.75, 1000.0, 1000.5, 2.5, 999.0};
    expect_vec(a.truth[k], {2.0 * q[a.index[k]], 0});
  }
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

// Truth from another system every 0.3 s, estimates every 0.1 s, no stamp
// shared: truth at 0.02, 0.32, 0.62, 0.92 s, estimates at 0.0, 0.1, ..., 1.0 s.
std::vector<double> ten_hz() {
  std::vector<double> t;
  for (int k = 0; k <= 10; ++k)
    t.push_back(0.1 * k);
  return t;
}
const TimedPath kSlowTruth = path({0.02, 0.32, 0.62, 0.92}, {{0, 0}, {3, 0}, {6, 1}, {9, 1}});

AssociationSettings nearest_within(double max_dt) {
  return {0.0, max_dt, AssociationMethod::Nearest};
}

TEST(AssociateSlowTruth, InterpolationAtTheDefaultMaxDtMatchesNothingAndSaysWhy) {
  // 0.1 s is 0.08 s after 0.02 but 0.22 s before 0.32: no estimate has truth
  // within 0.1 s on both sides, although the spans overlap.
  const AssociationSettings s{0.0, 0.1};
  const Association a = associate(ten_hz(), kSlowTruth, s);
  EXPECT_EQ(a.matched(), 0u);
  EXPECT_EQ(a.unmatched, 11u);
  EXPECT_EQ(no_match_hint(ten_hz(), kSlowTruth, s),
            "truth spacing 0.3 s, --max-dt 0.1 s: try --max-dt 0.3 or --association nearest");
}

TEST(AssociateSlowTruth, TheHintedMaxDtInterpolatesEveryEstimateInsideTheTruth) {
  const Association a = associate(ten_hz(), kSlowTruth, {0.0, 0.3});
  // 0.0 is before the first truth and 1.0 after the last.
  EXPECT_THAT(a.index, ElementsAre(1, 2, 3, 4, 5, 6, 7, 8, 9));
  expect_vec(a.truth[0], {0.8, 0});    // 0.08 s of 0.3 s from (0,0) to (3,0)
  expect_vec(a.truth[4], {4.8, 0.6});  // 0.5: 0.18 s of 0.3 s from (3,0) to (6,1)
}

TEST(AssociateSlowTruth, NearestPairsEachTruthStampWithItsNearestEstimateAsEvo) {
  // Truth is the shorter side (4 stamps against 11), so evo walks it:
  // 0.02 -> 0.0, 0.32 -> 0.3, 0.62 -> 0.6, 0.92 -> 0.9 (each 0.02 s off).
  const Association a = associate(ten_hz(), kSlowTruth, nearest_within(0.1));
  EXPECT_THAT(a.index, ElementsAre(0, 3, 6, 9));
  EXPECT_EQ(a.unmatched, 7u);
  expect_vec(a.truth[0], {0, 0});  // the truth sample itself, not interpolated
  expect_vec(a.truth[1], {3, 0});
  expect_vec(a.truth[2], {6, 1});
  expect_vec(a.truth[3], {9, 1});
  // At (3,0): through its neighbours (0,0) and (6,1).
  expect_vec(a.direction[1], Vec2(6, 1) / std::sqrt(37.0));
}

TEST(AssociateSlowTruth, NearestBeyondItsMaxDtHintsHalfTheSpacing) {
  // evo's default 0.01 s: every truth stamp is 0.02 s from its estimate.
  const Association a = associate(ten_hz(), kSlowTruth, nearest_within(0.01));
  EXPECT_EQ(a.matched(), 0u);
  EXPECT_EQ(no_match_hint(ten_hz(), kSlowTruth, nearest_within(0.01)),
            "truth spacing 0.3 s, --max-dt 0.01 s: try --max-dt 0.15");
}

TEST(AssociateSlowTruth, NoHintWhenTheSpansDoNotOverlapOrTheSpacingIsNotTheCause) {
  EXPECT_EQ(no_match_hint({5.0, 5.1}, kSlowTruth, {0.0, 0.1}), "");
  // Truth every 0.1 s with a gap over the estimates: the rate is not the cause.
  const TimedPath gappy =
      path({0, 0.1, 0.2, 5, 5.1, 5.2}, {{0, 0}, {1, 0}, {2, 0}, {3, 0}, {4, 0}, {5, 0}});
  EXPECT_EQ(no_match_hint({2.5, 2.6}, gappy, {0.0, 0.1}), "");
}

TEST(AssociateNearest, SparserEstimatesEachTakeTheNearestTruthTheEarlierOnATie) {
  // 3 estimates against 5 truth stamps: evo walks the estimates.
  const TimedPath truth = path({0, 0.25, 0.5, 0.75, 1}, {{0, 0}, {1, 0}, {2, 0}, {3, 0}, {4, 0}});
  const Association a = associate({0.125, 0.6, 2.0}, truth, nearest_within(0.2));
  EXPECT_THAT(a.index, ElementsAre(0, 1));  // 2.0 is 1 s from the last truth
  EXPECT_EQ(a.unmatched, 1u);
  expect_vec(a.truth[0], {0, 0});  // 0.125 s from 0 and from 0.25: the earlier
  expect_vec(a.truth[1], {2, 0});  // 0.6: 0.1 s from 0.5
}

TEST(AssociateNearest, AnEstimateNearestToTwoTruthStampsIsPairedTwiceAsInEvo) {
  // Truth (3 stamps) is walked: 0.75 and 0.875 both have the estimate at 1
  // nearest; evo keeps both pairs.
  const TimedPath truth = path({0.75, 0.875, 5}, {{7, 0}, {8, 0}, {9, 0}});
  const Association a = associate({0, 1, 1.5, 2, 9}, truth, nearest_within(0.5));
  EXPECT_THAT(a.index, ElementsAre(1, 1));
  EXPECT_EQ(a.unmatched, 4u);
  expect_vec(a.truth[0], {7, 0});
  expect_vec(a.truth[1], {8, 0});
}

TEST(AssociateNearest, TheOffsetShiftsTruthBeforePairing) {
  // Truth 0.5 s late: shifted by -0.5 it lands on the estimates.
  const TimedPath truth = path({0.5, 1.5}, {{1, 1}, {2, 2}});
  const Association a = associate({0, 1, 2}, truth, {-0.5, 0.01, AssociationMethod::Nearest});
  EXPECT_THAT(a.index, ElementsAre(0, 1));
}

TEST(AssociateNearest, MethodNamesReadBack) {
  EXPECT_EQ(parse_association_method("nearest"), AssociationMethod::Nearest);
  EXPECT_EQ(parse_association_method("interpolate"), AssociationMethod::Interpolate);
  EXPECT_STREQ(to_string(AssociationMethod::Nearest), "nearest");
  try {
    parse_association_method("closest");
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "--association: expected interpolate or nearest, got 'closest'");
  }
}

}  // namespace
}  // namespace tsp::eval
