#pragma once
// Coordinated turn: an EKF on x = [pe, pn, ve, vn, omega], the velocity
// turning at the rate omega, which is a random walk (the IMM's turning mode,
// imm.hpp; Bar-Shalom, Li and Kirubarajan, "Estimation with Applications to
// Tracking and Navigation", sec. 11.7). Closed-form propagation over dt,
// with t = omega dt and S, C of turn.hpp (no branch at omega = 0):
//   pe' = pe + dt (S ve - C vn),    ve' = cos t ve - sin t vn,
//   pn' = pn + dt (C ve + S vn),    vn' = sin t ve + cos t vn,    omega' = omega.
// Its Jacobian F = dx'/dx is analytic (ct_flow), with the omega column
//   d[pe', pn']/domega = dt^2 [S' ve - C' vn, C' ve + S' vn],
//   d[ve', vn']/domega = dt [-vn', ve'].
// Process noise: white acceleration of PSD q_a on each axis and white noise
// of PSD q_w on omega's derivative, gathered as in gaussian.hpp through the
// Jacobian at the step's start with the velocity's own turning left out
// (A at omega = 0, which makes A nilpotent and Qd a polynomial in dt):
//   acceleration: e = velocity axis, b = position axis, a = 0 (CV's Qd);
//   turn:         e = omega, b = [0, 0, -vn, ve, 0], a = [-vn, ve, 0, 0, 0].
//
//   GaussianBelief<double, 5> b = ct_start(z, R);
//   ct_predict(b, dt, q_a, q_w);          // then screen() and update() (gaussian.hpp)
//
// Common mistake: Jacobians by hand without a check; tests/filter compare
// ct_flow's F with central differences of its x'.

#include "filter/models/cv.hpp"
#include "filter/models/turn.hpp"

namespace tsp {

/// x' and F = dx'/dx of one step of the coordinated turn.
template <typename T>
StateFlow<T, 5> ct_flow(const VecT<T, 5>& x, const T& dt) {
  const T ve = x(2), vn = x(3);
  const TurnFunctions<T> f = turn_functions(T(x(4) * dt));
  StateFlow<T, 5> out;
  out.x = x;
  out.x(0) += dt * (f.S * ve - f.C * vn);
  out.x(1) += dt * (f.C * ve + f.S * vn);
  out.x(2) = f.cos * ve - f.sin * vn;
  out.x(3) = f.sin * ve + f.cos * vn;
  MatT<T, 5>& F = out.F;
  F.setIdentity();
  F(0, 2) = dt * f.S;
  F(0, 3) = -dt * f.C;
  F(1, 2) = dt * f.C;
  F(1, 3) = dt * f.S;
  F(2, 2) = f.cos;
  F(2, 3) = -f.sin;
  F(3, 2) = f.sin;
  F(3, 3) = f.cos;
  F(0, 4) = dt * dt * (f.dS * ve - f.dC * vn);
  F(1, 4) = dt * dt * (f.dC * ve + f.dS * vn);
  F(2, 4) = -dt * out.x(3);
  F(3, 4) = dt * out.x(2);
  return out;
}

/// Qd of the header at the state x (its velocity at the step's start).
template <typename T>
MatT<T, 5> ct_process_noise(const VecT<T, 5>& x, const T& dt, const T& q_a, const T& q_w) {
  MatT<T, 5> Q = cv_process_noise<T, 5>(q_a, dt);
  VecT<T, 5> a = VecT<T, 5>::Zero(), b = VecT<T, 5>::Zero();
  a(0) = b(2) = -x(3);
  a(1) = b(3) = x(2);
  add_process_noise(Q, q_w, a, b, VecT<T, 5>(VecT<T, 5>::Unit(4)), dt);
  return Q;
}

/// x = [z, 0, 0, 0]: at rest (kStartSpeedSigma per axis), flying straight
/// (kStartTurnRateSigma).
template <typename T>
GaussianBelief<T, 5> ct_start(const Vec2T<T>& z, const Mat2T<T>& P_pos) {
  const T v2 = T(kStartSpeedSigma * kStartSpeedSigma);
  return at_fix<T, 5>(z, P_pos, VecT<T, 3>(v2, v2, T(kStartTurnRateSigma * kStartTurnRateSigma)));
}

/// One prediction: x = x', P = F P F^T + Qd.
template <typename T>
void ct_predict(GaussianBelief<T, 5>& b, const T& dt, const T& q_a, const T& q_w) {
  predict(b, ct_flow(b.x, dt), ct_process_noise(b.x, dt, q_a, q_w));
}

}  // namespace tsp
