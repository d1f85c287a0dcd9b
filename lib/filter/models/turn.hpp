#pragma once
// The functions of a turn at constant speed and rate: over a step of dt at
// turn rate omega the heading turns by t = omega dt, and the position moves
// by v dt [S(t), -C(t); C(t), S(t)] times the heading at the start, with
//   S(t) = sin t / t,   C(t) = (1 - cos t) / t,
//   S'(t) = (cos t - S) / t,   C'(t) = (sin t - C) / t.
// Near t = 0 the quotients are 0/0 and lose digits; there (|t| < 1e-2) the
// Taylor series is used, whose next term is below 1e-16 relative:
//   S = 1 - t^2/6 + t^4/120 - t^6/5040,    C = t/2 - t^3/24 + t^5/720,
//   S' = -t/3 + t^3/30 - t^5/840,          C' = 1/2 - t^2/8 + t^4/144 - t^6/5760.
// The straight line is the limit t -> 0 (S = 1, C = 0), with no branch in
// the models that use them (ct.hpp, ctrv.hpp). Generic over the scalar.
//
//   const TurnFunctions<double> f = turn_functions(omega * dt);
//   const Vec2 step = v * dt * Vec2(f.S * h.x() - f.C * h.y(), f.C * h.x() + f.S * h.y());

#include <cmath>

namespace tsp {

template <typename T>
struct TurnFunctions {
  T S, C;    ///< sin t / t, (1 - cos t) / t
  T dS, dC;  ///< their derivatives in t
  T sin, cos;
};

template <typename T>
TurnFunctions<T> turn_functions(const T& t) {
  using std::abs;
  using std::cos;
  using std::sin;
  TurnFunctions<T> f;
  f.sin = sin(t);
  f.cos = cos(t);
  if (abs(t) < T(1e-2)) {
    const T t2 = t * t;
    f.S = T(1) - t2 / T(6) * (T(1) - t2 / T(20) * (T(1) - t2 / T(42)));
    f.C = t / T(2) * (T(1) - t2 / T(12) * (T(1) - t2 / T(30)));
    f.dS = -t / T(3) * (T(1) - t2 / T(10) * (T(1) - t2 / T(28)));
    f.dC = T(0.5) - t2 / T(8) * (T(1) - t2 / T(18) * (T(1) - t2 / T(40)));
    return f;
  }
  f.S = f.sin / t;
  f.C = (T(1) - f.cos) / t;
  f.dS = (f.cos - f.S) / t;
  f.dC = (f.sin - f.C) / t;
  return f;
}

}  // namespace tsp
