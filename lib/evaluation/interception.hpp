#pragma once
// Where an interceptor should aim: the earliest point of the target's
// predicted path that it can reach in time.
//
// The predicted path at a decision time is piecewise linear in the time h
// after it, through (h_0 = 0, the filtered position) and (h_k, the
// prediction h_k ahead). An interceptor leaving I at speed V reaches P(h)
// by then when |P(h) - I| <= V h. On the piece from (h_a, P_a) to
// (h_b, P_b), P(h) = P_a + (h - h_a) v with v = (P_b - P_a) / (h_b - h_a),
// so with s = h - h_a and d = P_a - I the condition is the quadratic
//   (v.v - V^2) s^2 + 2 (d.v - V^2 h_a) s + (d.d - V^2 h_a^2) <= 0,
// solved exactly; h* is its first root over the pieces in order.
//
//   const std::vector<PathPoint> path = {{0, {0, 0}}, {1, {10, 0}}, {2, {20, 0}}};
//   if (const auto hit = intercept(path, {10, -10}, 15.0)) aim_at(hit->aim);
//
// Common mistake: a path that does not start at h = 0. The interceptor
// leaves at the decision time, so the first point must be the target now.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "evaluation/association.hpp"

namespace tsp::eval {

/// A point of the predicted path: the target's position h seconds after
/// the decision.
struct PathPoint {
  double h = 0;           ///< [s]
  Vec2 p = Vec2::Zero();  ///< [m]
};

/// The earliest reachable point of a path.
struct Intercept {
  double h = 0;             ///< h*, time from the decision to the meeting [s]
  Vec2 aim = Vec2::Zero();  ///< P(h*) [m]
  std::size_t piece = 0;    ///< the piece it lies on: between path[piece] and path[piece + 1]
};

/// The earliest h in [0, path.back().h] with |P(h) - interceptor| <= speed h,
/// or nothing when there is none (the target outruns the interceptor over
/// every horizon). `path` needs at least two points, the first at h = 0,
/// h strictly increasing; `speed` > 0 [m/s]. Throws std::invalid_argument
/// otherwise.
std::optional<Intercept> intercept(const std::vector<PathPoint>& path, const Vec2& interceptor,
                                   double speed);

/// An interceptor: its speed, and where it is, fixed or over time.
struct Interceptor {
  double speed = 0;           ///< [m/s], > 0
  Vec2 fixed = Vec2::Zero();  ///< its position, when `log` is empty [m]
  TimedPath log;              ///< its positions over time, linear between samples
  std::string log_name;       ///< the file `log` came from, for messages
  /// Its position at time t; nothing when `log` does not cover t.
  std::optional<Vec2> at(double t) const;
};

}  // namespace tsp::eval
