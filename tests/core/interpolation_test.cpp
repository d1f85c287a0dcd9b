// The one time interpolation, against values worked by hand.
#include "core/interpolation.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "core/types.hpp"

namespace tsp {
namespace {

TEST(Interpolation, LinearBetweenTheSamplesAroundT) {
  EXPECT_EQ(interpolate(1.0, 10.0, 3.0, 20.0, 1.5), 12.5);
  EXPECT_EQ(interpolate(0.0, Vec2(0, 4), 2.0, Vec2(2, 0), 0.5), Vec2(0.5, 3));
}

TEST(Interpolation, ForwardCursorOverQueriesInTimeOrder) {
  const std::vector<double> t{0, 1, 2, 4};
  const std::vector<double> v{0, 10, 30, 70};
  const auto time = [&](std::size_t i) { return t[i]; };
  const auto value = [&](std::size_t i) { return v[i]; };
  std::size_t at = 0;
  double out = -1;
  EXPECT_TRUE(interpolate_forward(t.size(), time, value, 0.5, at, out));
  EXPECT_EQ(out, 5);
  EXPECT_TRUE(interpolate_forward(t.size(), time, value, 3.0, at, out));
  EXPECT_EQ(out, 50);
  EXPECT_EQ(at, 2u);
  EXPECT_TRUE(interpolate_forward(t.size(), time, value, 4.0, at, out));  // the last sample
  EXPECT_EQ(out, 70);
  out = -1;
  EXPECT_FALSE(interpolate_forward(t.size(), time, value, 4.5, at, out));  // past the end
  EXPECT_EQ(out, -1);
  std::size_t fresh = 0;
  EXPECT_FALSE(interpolate_forward(t.size(), time, value, -0.1, fresh, out));  // before
}

}  // namespace
}  // namespace tsp
