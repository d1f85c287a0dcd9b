#pragma once
// Constant turn rate and velocity (CTRV): an EKF on x = [pe, pn, v, psi,
// omega] (speed, heading counter-clockwise from east, turn rate), the
// target flying an arc at constant v and omega between measurements.
// Closed-form propagation over dt, with t = omega dt, S and C of turn.hpp
// (whose series is the small-omega branch: the straight line is t -> 0):
//   pe' = pe + v dt (cos psi S - sin psi C),    v' = v,
//   pn' = pn + v dt (sin psi S + cos psi C),    psi' = psi + omega dt,  omega' = omega,
// the same as pe' = pe + v/omega (sin(psi + t) - sin psi), ... for omega != 0.
// Analytic Jacobian F = dx'/dx (ctrv_flow): F = I, and
//   d[pe', pn']/dv     = dt [cos psi S - sin psi C, sin psi S + cos psi C],
//   d[pe', pn']/dpsi   = [-(pn' - pn), pe' - pe],
//   d[pe', pn']/domega = v dt^2 [cos psi S' - sin psi C', sin psi S' + cos psi C'],
//   dpsi'/domega       = dt.
// Process noise: white noise of PSD q_a [m^2/s^3] on v' (along the track)
// and of PSD q_w [rad^2/s^3] on omega', gathered as in gaussian.hpp through
// the Jacobian at the step's start (nilpotent here, so that is exact for it):
//   speed: e = v, b = [cos psi, sin psi, 0, 0, 0], a = 0;
//   turn:  e = omega, b = psi, a = [-v sin psi, v cos psi, 0, 0, 0].
//
//   GaussianBelief<double, 5> b = ctrv_start(z, R);
//   ctrv_predict(b, dt, q_a, q_w);            // then screen() and update()
//   ctrv_two_point(b, innovation, z, R, P_first, elapsed);   // instead, at a track's second fix
//
// Common mistake: starting the heading at 0 and trusting the EKF to find
// it. At v = 0 the position does not depend on psi (d[pe', pn']/dpsi = 0), so
// a target flying north would not turn psi for many steps. The second fix
// of a track sets v and psi from the two points instead (ctrv_two_point).

#include <cmath>
#include <numbers>

#include "filter/models/gaussian.hpp"
#include "filter/models/turn.hpp"

namespace tsp {

/// x' and F = dx'/dx of one CTRV step.
template <typename T>
StateFlow<T, 5> ctrv_flow(const VecT<T, 5>& x, const T& dt) {
  using std::cos;
  using std::sin;
  const T v = x(2), c = cos(x(3)), s = sin(x(3));
  const TurnFunctions<T> f = turn_functions(T(x(4) * dt));
  const T along = c * f.S - s * f.C, across = s * f.S + c * f.C;  // the step's direction
  StateFlow<T, 5> out;
  out.x = x;
  out.x(0) += v * dt * along;
  out.x(1) += v * dt * across;
  out.x(3) += x(4) * dt;
  MatT<T, 5>& F = out.F;
  F.setIdentity();
  F(0, 2) = dt * along;
  F(1, 2) = dt * across;
  F(0, 3) = -v * dt * across;
  F(1, 3) = v * dt * along;
  F(0, 4) = v * dt * dt * (c * f.dS - s * f.dC);
  F(1, 4) = v * dt * dt * (s * f.dS + c * f.dC);
  F(3, 4) = dt;
  return out;
}

/// Qd of the header at the state x (its speed and heading at the step's start).
template <typename T>
MatT<T, 5> ctrv_process_noise(const VecT<T, 5>& x, const T& dt, const T& q_a, const T& q_w) {
  using std::cos;
  using std::sin;
  const T c = cos(x(3)), s = sin(x(3));
  MatT<T, 5> Q = MatT<T, 5>::Zero();
  VecT<T, 5> none = VecT<T, 5>::Zero(), heading = VecT<T, 5>::Zero(), a = VecT<T, 5>::Zero();
  heading(0) = c;
  heading(1) = s;
  a(0) = -x(2) * s;
  a(1) = x(2) * c;
  add_process_noise(Q, q_a, none, heading, VecT<T, 5>(VecT<T, 5>::Unit(2)), dt);
  add_process_noise(Q, q_w, a, VecT<T, 5>(VecT<T, 5>::Unit(3)), VecT<T, 5>(VecT<T, 5>::Unit(4)),
                    dt);
  return Q;
}

/// x = [z, 0, 0, 0]: at rest (kStartSpeedSigma), heading east (unknown:
/// pi), flying straight (kStartTurnRateSigma); ctrv_two_point replaces v
/// and psi at the second fix.
template <typename T>
GaussianBelief<T, 5> ctrv_start(const Vec2T<T>& z, const Mat2T<T>& P_pos) {
  return at_fix<T, 5>(
      z, P_pos,
      VecT<T, 3>(T(kStartSpeedSigma * kStartSpeedSigma), T(std::numbers::pi * std::numbers::pi),
                 T(kStartTurnRateSigma * kStartTurnRateSigma)));
}

/// One prediction: x = x', P = F P F^T + Qd.
template <typename T>
void ctrv_predict(GaussianBelief<T, 5>& b, const T& dt, const T& q_a, const T& q_w) {
  predict(b, ctrv_flow(b.x, dt), ctrv_process_noise(b.x, dt, q_a, q_w));
}

/// A track's second fix z (covariance R), `elapsed` seconds after its first
/// (whose position covariance was P_first), against the prior b (still at
/// the first fix's position: v = 0): the difference d = z - x[0:2] of
/// covariance D = P_first + R gives
///   x = [z, |d| / elapsed, atan2(d_n, d_e), omega],
///   P[0:2, 0:2] = R,  P[v psi, v psi] = J D J^T,  P[0:2, v psi] = R J^T,
/// J = d[v, psi]/dd = [d^T / (|d| elapsed); J d^T / |d|^2]; omega keeps its prior
/// and is uncorrelated. A fix on the first one (d = 0) is the usual update.
template <typename T>
void ctrv_two_point(GaussianBelief<T, 5>& b, const Innovation<T>& in, const Vec2T<T>& z,
                    const Mat2T<T>& R, const Mat2T<T>& P_first, const T& elapsed) {
  using std::atan2;
  using std::sqrt;
  const Vec2T<T> d = in.v;
  const T d2 = d.squaredNorm();
  if (!(d2 > T(0)) || !(elapsed > T(0))) {
    update(b, in, R);
    return;
  }
  const T norm = sqrt(d2);
  const Mat2T<T> D = P_first + R;
  Mat2T<T> J;
  J << d.x() / (norm * elapsed), d.y() / (norm * elapsed), -d.y() / d2, d.x() / d2;
  const T omega_var = b.P(4, 4);
  b.x.template head<2>() = z;
  b.x(2) = norm / elapsed;
  b.x(3) = atan2(d.y(), d.x());
  b.P.setZero();
  b.P.template topLeftCorner<2, 2>() = R;
  b.P.template block<2, 2>(2, 2) = J * D * J.transpose();
  b.P.template block<2, 2>(0, 2) = R * J.transpose();
  b.P.template block<2, 2>(2, 0) = J * R;
  b.P(4, 4) = omega_var;
  symmetrize(b.P);
}

}  // namespace tsp
