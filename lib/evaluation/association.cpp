#include "evaluation/association.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>

#include "core/error.hpp"
#include "core/interpolation.hpp"

namespace tsp::eval {

namespace {

// Times closer than this are the same sample (track.csv rounds t to 1 us).
constexpr double kSameTime = 1e-9;

Vec2 unit(const Vec2& d) {
  const double n = d.norm();
  return n > 1e-12 ? Vec2(d / n) : Vec2(Vec2::Zero());
}

// The direction of travel of the truth at sample i: through its neighbours.
Vec2 direction_at(const TimedPath& truth, std::size_t i) {
  const std::size_t n = truth.size();
  const std::size_t i0 = i > 0 ? i - 1 : i, i1 = i + 1 < n ? i + 1 : i;
  return unit(truth.p[i1] - truth.p[i0]);
}

// The index of the time in `sorted_t` (ascending) nearest to t; the earlier
// of two equally near, as numpy's argmin in evo takes the first.
std::size_t nearest(const std::vector<double>& sorted_t, double t) {
  const auto it = std::lower_bound(sorted_t.begin(), sorted_t.end(), t);
  const std::size_t k = static_cast<std::size_t>(it - sorted_t.begin());
  if (k == sorted_t.size()) return k - 1;
  if (k == 0) return 0;
  return t - sorted_t[k - 1] <= sorted_t[k] - t ? k - 1 : k;
}

double median_spacing(std::vector<double> t) {
  std::sort(t.begin(), t.end());
  if (t.size() < 2) return 0;
  std::vector<double> d(t.size() - 1);
  for (std::size_t i = 1; i < t.size(); ++i)
    d[i - 1] = t[i] - t[i - 1];
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

// x rounded up to three significant digits (0.30000000000000004 -> 0.3).
double round_up(double x) {
  if (!(x > 0)) return x;
  const double q = std::pow(10.0, std::floor(std::log10(x)) - 2);
  return std::ceil(x / q - 1e-6) * q;
}

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

Association associate_nearest(const std::vector<double>& times, const TimedPath& truth,
                              const AssociationSettings& settings) {
  Association a;
  const std::size_t n = truth.size();
  if (n == 0 || times.empty()) {
    a.unmatched = times.size();
    return a;
  }
  std::vector<double> shifted(n);
  for (std::size_t i = 0; i < n; ++i)
    shifted[i] = truth.t[i] + settings.time_offset;
  // The query times in time order, for the walk from the truth's side.
  std::vector<std::size_t> order(times.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t x, std::size_t y) { return times[x] < times[y]; });
  std::vector<double> sorted_times(times.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    sorted_times[k] = times[order[k]];

  std::vector<std::pair<std::size_t, std::size_t>> pairs;  // (query, truth)
  const double tolerance = settings.max_dt + kSameTime;
  if (n < times.size()) {
    // Truth is the shorter side: each truth stamp finds its estimate.
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t k = nearest(sorted_times, shifted[i]);
      if (std::abs(sorted_times[k] - shifted[i]) <= tolerance) pairs.emplace_back(order[k], i);
    }
  } else {
    for (std::size_t q = 0; q < times.size(); ++q) {
      const std::size_t i = nearest(shifted, times[q]);
      if (std::abs(shifted[i] - times[q]) <= tolerance) pairs.emplace_back(q, i);
    }
  }
  std::stable_sort(pairs.begin(), pairs.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<bool> paired(times.size(), false);
  for (const auto& [q, i] : pairs) {
    a.index.push_back(q);
    a.truth.push_back(truth.p[i]);
    a.direction.push_back(direction_at(truth, i));
    paired[q] = true;
  }
  a.unmatched = static_cast<std::size_t>(std::count(paired.begin(), paired.end(), false));
  return a;
}

}  // namespace

AssociationMethod parse_association_method(const std::string& text) {
  if (text == "interpolate") return AssociationMethod::Interpolate;
  if (text == "nearest") return AssociationMethod::Nearest;
  throw ConfigError("--association: expected interpolate or nearest, got '" + text + "'");
}

const char* to_string(AssociationMethod m) {
  return m == AssociationMethod::Nearest ? "nearest" : "interpolate";
}

std::string no_match_hint(const std::vector<double>& times, const TimedPath& truth,
                          const AssociationSettings& settings) {
  if (times.empty() || truth.size() == 0) return {};
  const auto [t0, t1] = std::minmax_element(times.begin(), times.end());
  const double first = truth.t.front() + settings.time_offset;
  const double last = truth.t.back() + settings.time_offset;
  if (*t1 < first || *t0 > last) return {};  // the spans do not overlap
  const double spacing = median_spacing(truth.t);
  std::string hint = "truth spacing " + number(spacing) + " s, --max-dt " +
                     number(settings.max_dt) + " s: try --max-dt ";
  if (settings.method == AssociationMethod::Interpolate) {
    if (spacing <= settings.max_dt) return {};  // a gap in the truth, not its rate
    return hint + number(round_up(spacing)) + " or --association nearest";
  }
  // Nearest: each sample of the sparser side lies within half its spacing of
  // one of the denser side.
  const double enough = std::max(spacing, median_spacing(times)) / 2;
  if (enough <= settings.max_dt) return {};
  return hint + number(round_up(enough));
}

Association associate(const std::vector<double>& times, const TimedPath& truth,
                      const AssociationSettings& settings) {
  if (settings.method == AssociationMethod::Nearest)
    return associate_nearest(times, truth, settings);
  Association a;
  const std::size_t n = truth.size();
  // Estimate time of truth sample i.
  auto tt = [&](std::size_t i) { return truth.t[i] + settings.time_offset; };
  std::vector<double> shifted(n);
  for (std::size_t i = 0; i < n; ++i)
    shifted[i] = tt(i);
  a.index.reserve(times.size());
  a.truth.reserve(times.size());
  a.direction.reserve(times.size());
  // Where the last query's search ended: queries come in time order nearly
  // always, and a search onward from there (doubling its step) stays in the
  // cache, where a binary search of the whole truth for each of a million
  // queries missed it at every step. Every sample before it is at or before
  // the last key, so the answer is the same.
  std::size_t from = 0;
  double last_key = -std::numeric_limits<double>::infinity();
  for (std::size_t q = 0; q < times.size(); ++q) {
    const double t = times[q];
    const double key = t + kSameTime;
    // First truth sample after t, then step back to the one at or before it.
    auto it = shifted.begin();
    if (key >= last_key) {
      std::size_t lo = from, hi = from, step = 1;
      while (hi < n && shifted[hi] <= key) {
        lo = hi + 1;
        hi += step;
        step *= 2;
      }
      it = std::upper_bound(shifted.begin() + static_cast<std::ptrdiff_t>(lo),
                            shifted.begin() + static_cast<std::ptrdiff_t>(std::min(hi, n)), key);
    } else {
      it = std::upper_bound(shifted.begin(), shifted.end(), key);
    }
    from = static_cast<std::size_t>(it - shifted.begin());
    last_key = key;
    if (it == shifted.begin()) {
      ++a.unmatched;
      continue;
    }
    const std::size_t i = static_cast<std::size_t>(it - shifted.begin()) - 1;
    if (std::abs(t - shifted[i]) <= kSameTime) {
      a.index.push_back(q);
      a.truth.push_back(truth.p[i]);
      a.direction.push_back(direction_at(truth, i));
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
