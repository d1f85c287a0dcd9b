// The interception point against geometry worked by hand: each case is the
// quadratic |P(h) - I|^2 = V^2 h^2 written out for that path and solved on
// paper, never the code's own earlier output.
#include "evaluation/interception.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace tsp::eval {
namespace {

// A target at the origin going east at `speed` [m/s], predicted at h = 0..n.
std::vector<PathPoint> east_line(double speed, int n) {
  std::vector<PathPoint> path;
  for (int k = 0; k <= n; ++k)
    path.push_back({double(k), {speed * k, 0}});
  return path;
}

TEST(Intercept, StraightLineMeetsOnALaterPiece) {
  // Target (10h, 0), interceptor (30, -40) at 20 m/s:
  // (10h - 30)^2 + 40^2 = 400 h^2  <=>  3h^2 + 6h - 25 = 0, h = -1 + sqrt(336)/6 = 2.0551.
  const auto hit = intercept(east_line(10, 3), {30, -40}, 20);
  ASSERT_TRUE(hit);
  const double h = -1 + std::sqrt(336.0) / 6;
  EXPECT_NEAR(hit->h, h, 1e-9);
  EXPECT_NEAR(hit->aim.x(), 10 * h, 1e-9);
  EXPECT_NEAR(hit->aim.y(), 0, 1e-9);
  EXPECT_EQ(hit->piece, 2u);  // between h = 2 and h = 3
}

TEST(Intercept, AFasterTargetIsMetAtTheFirstOfTwoRoots) {
  // Target (20h, 0), interceptor (20, 5) at 10 m/s: it can be where the
  // target is only between two times, the roots of
  // (20h - 20)^2 + 25 = 100 h^2  <=>  12h^2 - 32h + 17 = 0.
  const auto hit = intercept({{0, {0, 0}}, {3, {60, 0}}}, {20, 5}, 10);
  ASSERT_TRUE(hit);
  const double h = (32 - std::sqrt(208.0)) / 24;  // 0.7324; the other root is 1.9343
  EXPECT_NEAR(hit->h, h, 1e-9);
  EXPECT_NEAR(hit->aim.x(), 20 * h, 1e-9);
  EXPECT_NEAR(hit->aim.y(), 0, 1e-9);
}

TEST(Intercept, SameSpeedAsTheTargetIsLinear) {
  // Target (10h, 0), interceptor (20, 10) at 10 m/s: the h^2 terms cancel,
  // (10h - 20)^2 + 100 = 100 h^2  <=>  h = 500 / 400 = 1.25.
  const auto hit = intercept({{0, {0, 0}}, {2, {20, 0}}}, {20, 10}, 10);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->h, 1.25, 1e-9);
  EXPECT_NEAR(hit->aim.x(), 12.5, 1e-9);
  EXPECT_NEAR(hit->aim.y(), 0, 1e-9);
}

TEST(Intercept, UnreachableWithinTheHorizonsButReachableLater) {
  // Target (10h, 0) going away from an interceptor at (-10, 0) at 15 m/s:
  // 10h + 10 = 15h at h = 2, after the last horizon of 1.5 s.
  EXPECT_FALSE(intercept({{0, {0, 0}}, {1.5, {15, 0}}}, {-10, 0}, 15));
  const auto later = intercept({{0, {0, 0}}, {1.5, {15, 0}}, {3, {30, 0}}}, {-10, 0}, 15);
  ASSERT_TRUE(later);
  EXPECT_NEAR(later->h, 2, 1e-9);
  EXPECT_NEAR(later->aim.x(), 20, 1e-9);
  // A target faster than the interceptor, going away: never.
  EXPECT_FALSE(intercept(east_line(20, 3), {-10, 0}, 15));
}

TEST(Intercept, AnInterceptorOnTheTargetMeetsItAtOnce) {
  const auto hit = intercept(east_line(10, 3), {0, 0}, 5);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->h, 0);
  EXPECT_EQ(hit->aim, Vec2(0, 0));
  EXPECT_EQ(hit->piece, 0u);
  // Waiting ahead on the path at (10, 0), at 5 m/s it meets the target
  // coming at 10 m/s halfway in time: 10 - 10h = 5h, h = 2/3.
  const auto ahead = intercept(east_line(10, 3), {10, 0}, 5);
  ASSERT_TRUE(ahead);
  EXPECT_NEAR(ahead->h, 2.0 / 3.0, 1e-9);
  EXPECT_NEAR(ahead->aim.x(), 20.0 / 3.0, 1e-9);
}

TEST(Intercept, CrossesFromOnePieceToTheNext) {
  // East at 10 m/s for 1 s, then north at 20 m/s; interceptor (20, 10) at
  // 10 m/s. The first piece alone would meet at h = 1.25 (same speed:
  // (10h - 20)^2 + 100 = 100h^2), past its end. On the second,
  // P(h) = (10, 20(h - 1)): 100 + (20h - 30)^2 = 100 h^2
  // <=>  3h^2 - 12h + 10 = 0,  h = 2 - sqrt(24)/6 = 1.1835.
  const auto hit = intercept({{0, {0, 0}}, {1, {10, 0}}, {2, {10, 20}}}, {20, 10}, 10);
  ASSERT_TRUE(hit);
  const double h = 2 - std::sqrt(24.0) / 6;
  EXPECT_NEAR(hit->h, h, 1e-9);
  EXPECT_NEAR(hit->aim.x(), 10, 1e-9);
  EXPECT_NEAR(hit->aim.y(), 20 * (h - 1), 1e-9);
  EXPECT_EQ(hit->piece, 1u);
}

TEST(Intercept, RefusesPathsAndSpeedsItCannotUse) {
  EXPECT_THROW(intercept({{0, {0, 0}}}, {0, 0}, 1), std::invalid_argument);
  EXPECT_THROW(intercept({{0.5, {0, 0}}, {1, {1, 0}}}, {0, 0}, 1), std::invalid_argument);
  EXPECT_THROW(intercept({{0, {0, 0}}, {1, {1, 0}}, {1, {2, 0}}}, {0, 0}, 1),
               std::invalid_argument);
  EXPECT_THROW(intercept(east_line(1, 2), {5, 5}, 0), std::invalid_argument);
  EXPECT_THROW(intercept(east_line(1, 2), {5, 5}, -1), std::invalid_argument);
}

TEST(Interceptor, FixedOrInterpolatedAlongItsLog) {
  Interceptor fixed;
  fixed.fixed = {3, -4};
  EXPECT_EQ(*fixed.at(-100), Vec2(3, -4));
  Interceptor moving;
  moving.log = {{0, 2, 3}, {{0, 0}, {4, 2}, {4, 6}}};
  EXPECT_NEAR((*moving.at(0.5) - Vec2(1, 0.5)).norm(), 0, 1e-12);
  EXPECT_NEAR((*moving.at(2.5) - Vec2(4, 4)).norm(), 0, 1e-12);
  EXPECT_EQ(*moving.at(3), Vec2(4, 6));
  EXPECT_FALSE(moving.at(-0.1));
  EXPECT_FALSE(moving.at(3.1));
}

}  // namespace
}  // namespace tsp::eval
