#pragma once
// One time interpolation for every place that needs a value between samples
// (truth at a prediction's time in tsp-filter's summary and in tuning, truth
// at an estimate's time in tsp-report): linear between the two samples
// around t.
//
//   std::size_t at = 0;                    // a cursor: queries in time order
//   Vec2 truth;
//   if (interpolate_forward(n, [&](size_t i) { return rows[i].t; },
//                           [&](size_t i) { return truth_of[i]; }, t, at, truth)) ...

#include <cstddef>

namespace tsp {

/// The value at t on the line through (t0, v0) and (t1, v1), t0 < t1.
template <typename V>
V interpolate(double t0, const V& v0, double t1, const V& v1, double t) {
  const double f = (t - t0) / (t1 - t0);
  return (1 - f) * v0 + f * v1;
}

/// The value at time t of n samples at strictly increasing times, linear
/// between the two around t. `at` is a cursor that only moves forward, so a
/// run of queries in time order costs O(n) in all. False when t lies
/// outside the samples' span (then `out` is unchanged).
template <typename TimeAt, typename ValueAt, typename V>
bool interpolate_forward(std::size_t n, const TimeAt& time_at, const ValueAt& value_at, double t,
                         std::size_t& at, V& out) {
  while (at + 1 < n && time_at(at + 1) < t)
    ++at;
  if (at + 1 >= n || time_at(at) > t) return false;
  out = interpolate(time_at(at), value_at(at), time_at(at + 1), value_at(at + 1), t);
  return true;
}

}  // namespace tsp
