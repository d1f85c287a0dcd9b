#include "evaluation/association.hpp"

#include <algorithm>
#include <cmath>

#include "core/interpolation.hpp"

namespace tsp::eval {

namespace {

// Times closer than this are the same sample (track.csv rounds t to 1 us).
constexpr double kSameTime = 1e-9;

Vec2 unit(const Vec2& d) {
  const double n = d.norm();
  return n > 1e-12 ? Vec2(d / n) : Vec2(Vec2::Zero());
}

}  // namespace

Association associate(const std::vector<double>& times, const TimedPath& truth,
                      const AssociationSettings& settings) {
  Association a;
  const std::size_t n = truth.size();
  // Estimate time of truth sample i.
  auto tt = [&](std::size_t i) { return truth.t[i] + settings.time_offset; };
  std::vector<double> shifted(n);
  for (std::size_t i = 0; i < n; ++i)
    shifted[i] = tt(i);
  for (std::size_t q = 0; q < times.size(); ++q) {
    const double t = times[q];
    // First truth sample after t, then step back to the one at or before it.
    const auto it = std::upper_bound(shifted.begin(), shifted.end(), t + kSameTime);
    if (it == shifted.begin()) {
      ++a.unmatched;
      continue;
    }
    const std::size_t i = static_cast<std::size_t>(it - shifted.begin()) - 1;
    if (std::abs(t - shifted[i]) <= kSameTime) {
      a.index.push_back(q);
      a.truth.push_back(truth.p[i]);
      const std::size_t i0 = i > 0 ? i - 1 : i, i1 = i + 1 < n ? i + 1 : i;
      a.direction.push_back(unit(truth.p[i1] - truth.p[i0]));
      continue;
    }
    if (i + 1 >= n || t - shifted[i] > settings.max_dt || shifted[i + 1] - t > settings.max_dt) {
      ++a.unmatched;
      continue;
    }
    a.index.push_back(q);
    a.truth.push_back(interpolate(shifted[i], truth.p[i], shifted[i + 1], truth.p[i + 1], t));
    a.direction.push_back(unit(truth.p[i + 1] - truth.p[i]));
  }
  return a;
}

}  // namespace tsp::eval
