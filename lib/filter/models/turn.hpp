#pragma once
// The functions of a turn at constant speed and rate: over a step of dt at
// turn rate omega the heading turns by t = omega dt, and the position moves
// by v dt [S(t), -C(t); C(t), S(t)] times the heading at the start, with
//   S(t) = sin t / t,   C(t) = (1 - cos t) / t = 2 sin^2(t/2) / t,
//   S'(t) = (cos t - S) / t,   C'(t) = (sin t - C) / t.
// Near t = 0 the quotients are 0/0, and S' loses digits to cancellation;
// there (|t| < 0.1) the Taylor series is used, to the term whose successor
// is below 1e-17:
//   S  = 1 - t^2/6 + t^4/120 - t^6/5040 + t^8/362880,
//   C  = t/2 - t^3/24 + t^5/720 - t^7/40320 + t^9/3628800,
//   S' = -t/3 + t^3/30 - t^5/840 + t^7/45360 - t^9/3991680,
//   C' = 1/2 - t^2/8 + t^4/144 - t^6/5760 + t^8/403200.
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
  if (abs(t) < T(0.1)) {
    // Horner in t^2, each factor the ratio of successive terms.
    const T u = t * t;
    f.S = T(1) - u / T(6) * (T(1) - u / T(20) * (T(1) - u / T(42) * (T(1) - u / T(72))));
    f.C = t / T(2) *
          (T(1) - u / T(12) * (T(1) - u / T(30) * (T(1) - u / T(56) * (T(1) - u / T(90)))));
    f.dS = -t / T(3) *
           (T(1) - u / T(10) * (T(1) - u / T(28) * (T(1) - u / T(54) * (T(1) - u / T(88)))));
    f.dC = T(0.5) - u / T(8) * (T(1) - u / T(18) * (T(1) - u / T(40) * (T(1) - u / T(70))));
    return f;
  }
  const T h = sin(t / T(2));
  f.S = f.sin / t;
  f.C = T(2) * h * h / t;
  f.dS = (f.cos - f.S) / t;
  f.dC = (f.sin - f.C) / t;
  return f;
}

}  // namespace tsp
