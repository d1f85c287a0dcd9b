#include "evaluation/interception.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/interpolation.hpp"

namespace tsp::eval {

namespace {

// The first s in [0, length] with a s^2 + 2 b s + c <= 0, knowing c > 0
// (not reachable at the piece's start). Where it exists it is the smallest
// positive root: for a > 0 the quadratic is <= 0 between two roots of one
// sign (both positive when b < 0), for a < 0 beyond its one positive root,
// for a = 0 beyond -c / 2b when b < 0. The roots in the form that does not
// cancel: k = -(b + sign(b) sqrt(b^2 - a c)), roots k / a and c / k.
std::optional<double> first_root(double a, double b, double c, double length) {
  const double discriminant = b * b - a * c;
  if (discriminant < 0) return std::nullopt;
  const double k = -(b + std::copysign(std::sqrt(discriminant), b));
  std::optional<double> first;
  for (const double s : {k / a, c / k})  // 0/0 and x/0 are NaN or infinite: never kept
    if (s > 0 && std::isfinite(s) && (!first || s < *first)) first = s;
  // A root a rounding past the piece's end is the end itself.
  if (!first || *first > length * (1 + 1e-12)) return std::nullopt;
  return std::min(*first, length);
}

void check_path(const std::vector<PathPoint>& path, double speed) {
  if (path.size() < 2) throw std::invalid_argument("intercept: a path needs two points or more");
  if (path.front().h != 0) throw std::invalid_argument("intercept: the path must start at h = 0");
  for (std::size_t k = 1; k < path.size(); ++k)
    if (!(path[k].h > path[k - 1].h))
      throw std::invalid_argument("intercept: the path's h must increase strictly");
  if (!(speed > 0) || !std::isfinite(speed))
    throw std::invalid_argument("intercept: the speed must be positive and finite");
}

}  // namespace

std::optional<Intercept> intercept(const std::vector<PathPoint>& path, const Vec2& interceptor,
                                   double speed) {
  check_path(path, speed);
  const double v2 = speed * speed;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const PathPoint& from = path[k];
    const PathPoint& to = path[k + 1];
    const double length = to.h - from.h;
    const Vec2 v = (to.p - from.p) / length;
    const Vec2 d = from.p - interceptor;
    const double c = d.squaredNorm() - v2 * from.h * from.h;
    if (c <= 0) return Intercept{from.h, from.p, k};  // there already, or in time for it
    const std::optional<double> s =
        first_root(v.squaredNorm() - v2, d.dot(v) - v2 * from.h, c, length);
    if (s) return Intercept{from.h + *s, from.p + *s * v, k};
  }
  return std::nullopt;
}

std::optional<Vec2> Interceptor::at(double t) const {
  if (log.t.empty()) return fixed;
  if (t < log.t.front() || t > log.t.back()) return std::nullopt;
  const auto it = std::upper_bound(log.t.begin(), log.t.end(), t);
  if (it == log.t.end()) return log.p.back();
  const std::size_t i = static_cast<std::size_t>(it - log.t.begin());
  return interpolate(log.t[i - 1], log.p[i - 1], log.t[i], log.p[i], t);
}

}  // namespace tsp::eval
