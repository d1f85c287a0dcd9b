#pragma once
// Constant velocity: a linear Kalman filter on x = [pe, pn, ve, vn] whose
// velocity is driven by white acceleration of PSD q [m^2/s^3] on each axis
// (the continuous white-noise acceleration model; Bar-Shalom, Li and
// Kirubarajan, "Estimation with Applications to Tracking and Navigation",
// sec. 6.2.2), discretised exactly for each step's own dt:
//   x(k+1) = Phi x(k),      Phi = [I, dt I; 0, I],
//   P(k+1) = Phi P Phi^T + Qd,  Qd = q [dt^3/3 I, dt^2/2 I; dt^2/2 I, dt I],
// with the position fix of gaussian.hpp (H = [I 0]). Phi(a) Phi(b) =
// Phi(a + b) and the noise adds up the same way, so n steps of any lengths
// give exactly one step of their sum (tests/filter/models_test.cpp).
//
//   GaussianBelief<double, 4> b = cv_start(z, R);   // at rest, kStartSpeedSigma
//   cv_predict(b, dt, q);
//   const StepOutcome<double> o = screen(b, z, R, gate);
//   if (o.result == StepResult::Updated) update(b, o.innovation, R);
//
// Common mistake: a fixed dt. Logs jitter and drop rows; Phi and Qd are
// made for the time between this row and the previous one.

#include "filter/models/gaussian.hpp"

namespace tsp {

/// x = [z, 0, 0], P = [P_pos, 0; 0, kStartSpeedSigma^2 I].
template <typename T>
GaussianBelief<T, 4> cv_start(const Vec2T<T>& z, const Mat2T<T>& P_pos) {
  return at_fix<T, 4>(z, P_pos, Vec2T<T>::Constant(T(kStartSpeedSigma * kStartSpeedSigma)));
}

/// Qd of the header for the first four components of a state of N >= 4.
template <typename T, int N>
MatT<T, N> cv_process_noise(const T& q, const T& dt) {
  MatT<T, N> Q = MatT<T, N>::Zero();
  const VecT<T, N> none = VecT<T, N>::Zero();
  for (int axis = 0; axis < 2; ++axis)  // acceleration along e = velocity, b = position
    add_process_noise(Q, q, none, VecT<T, N>(VecT<T, N>::Unit(axis)),
                      VecT<T, N>(VecT<T, N>::Unit(axis + 2)), dt);
  return Q;
}

/// One prediction over dt: x = Phi x, P = Phi P Phi^T + Qd on the first four
/// components [pe, pn, ve, vn]; any further ones (the IMM's turn rate) keep
/// their value and get no noise.
template <typename T, int N>
void cv_predict(GaussianBelief<T, N>& b, const T& dt, const T& q) {
  static_assert(N >= 4, "cv_predict: a state [pe, pn, ve, vn, ...]");
  StateFlow<T, N> f;
  f.F.setIdentity();
  f.F(0, 2) = f.F(1, 3) = dt;
  f.x = f.F * b.x;
  predict(b, f, cv_process_noise<T, N>(q, dt));
}

}  // namespace tsp
