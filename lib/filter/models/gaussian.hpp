#pragma once
// What the model bank's filters (cv.hpp, ct.hpp, ctrv.hpp, imm.hpp) share:
// a Gaussian belief over a state of N components whose first two are the
// position [pe, pn], the update by a position fix, and the process noise a
// white noise gathers over a step. Generic over the scalar (double and
// ceres::Jet), fixed sizes, no heap.
//
//   GaussianBelief<double, 4> b = ...;                 // [pe, pn, ve, vn]
//   const StepOutcome<double> o = screen(b, z, R, gate);   // ekf.hpp
//   if (o.result == StepResult::Updated) update(b, o.innovation, R);
//
// A position fix y = H x + eta, H = [I 0], eta ~ N(0, R):
//   v = y - x[0:2],  S = P[0:2, 0:2] + R,  K = P H^T S^-1 (solved, not inverted),
//   x += K v,  P = (I - K H) P (I - K H)^T + K R K^T (Joseph form, kept symmetric).
//
// Process noise: a white noise w of PSD q that drives a state through a
// column e of the (frozen) Jacobian A, with A e = b, A b = a, A a = 0,
// reaches the state after s seconds as g(s) = e + s b + s^2/2 a (the column
// exp(A s) e), and over a step of dt gathers
//   Qd = q int_0^dt g(s) g(s)^T ds
//      = q [e e^T dt + (b e^T + e b^T) dt^2/2 + b b^T dt^3/3
//           + (a e^T + e a^T) dt^3/6 + (a b^T + b a^T) dt^4/8 + a a^T dt^5/20].
// With a = 0 and b, e a position and its velocity this is the exact
// white-noise-acceleration Qd. Common mistake: Qd = q L L^T dt, which
// leaves out how the noise moves the position within the step.

#include <Eigen/Core>
#include <cmath>

#include "filter/ekf.hpp"

namespace tsp {

/// A fresh track knows its position only: the model bank starts it at rest,
/// with this standard deviation of each velocity component (a fast UAV)...
constexpr double kStartSpeedSigma = 10.0;  // [m/s]
/// ... and flying straight, with this one of the turn rate.
constexpr double kStartTurnRateSigma = 1.0;  // [rad/s]

template <typename T, int N>
using VecT = Eigen::Matrix<T, N, 1>;
template <typename T, int N>
using MatT = Eigen::Matrix<T, N, N>;

/// Mean and covariance of a state [pe, pn, ...] of N components.
template <typename T, int N>
struct GaussianBelief {
  VecT<T, N> x = VecT<T, N>::Zero();
  MatT<T, N> P = MatT<T, N>::Identity();
  /// The position's marginal, as the paper's filter holds it.
  Belief<T> position() const {
    Belief<T> b;
    b.x = x.template head<2>();
    b.P = P.template topLeftCorner<2, 2>();
    return b;
  }
};

/// P = (P + P^T) / 2, exactly symmetric (METHOD.md item 8).
template <typename T, int N>
void symmetrize(MatT<T, N>& P) {
  for (int i = 0; i < N; ++i)
    for (int j = i + 1; j < N; ++j)
      P(i, j) = P(j, i) = T(0.5) * (P(i, j) + P(j, i));
}

/// A fresh track at the fix z: x = [z, 0, ...], P = [P_pos, 0; 0, diag(rest)],
/// the other components (velocity, heading, turn rate) at 0 with the
/// variances `rest`, uncorrelated.
template <typename T, int N>
GaussianBelief<T, N> at_fix(const Vec2T<T>& z, const Mat2T<T>& P_pos, const VecT<T, N - 2>& rest) {
  GaussianBelief<T, N> b;
  b.x.template head<2>() = z;
  b.P.setZero();
  b.P.template topLeftCorner<2, 2>() = P_pos;
  b.P.template bottomRightCorner<N - 2, N - 2>() = rest.asDiagonal();
  return b;
}

/// One step of a model: the state after it, x' = f(x), and its Jacobian F = dx'/dx.
template <typename T, int N>
struct StateFlow {
  VecT<T, N> x;
  MatT<T, N> F;
};

/// The prediction over a step: x = x', P = F P F^T + Qd (Qd of the step).
template <typename T, int N>
void predict(GaussianBelief<T, N>& b, const StateFlow<T, N>& f, const MatT<T, N>& Qd) {
  b.x = f.x;
  b.P = f.F * b.P * f.F.transpose() + Qd;
  symmetrize(b.P);
}

/// The innovation of a position fix y against b: that of its position marginal.
template <typename T, int N>
Innovation<T> innovation(const GaussianBelief<T, N>& b, const Vec2T<T>& y, const Mat2T<T>& R) {
  return innovation(b.position(), y, R);
}

/// The update by a position fix of innovation `in` (screened, S positive
/// definite): K from K S = P H^T by Cramer's rule, then the Joseph form.
template <typename T, int N>
void update(GaussianBelief<T, N>& b, const Innovation<T>& in, const Mat2T<T>& R) {
  const T s00 = in.S(0, 0), s01 = in.S(0, 1), s11 = in.S(1, 1);
  const T inv_det = T(1) / (s00 * s11 - s01 * s01);
  const Eigen::Matrix<T, N, 2> PH = b.P.template leftCols<2>();
  Eigen::Matrix<T, N, 2> K;
  K.col(0) = (PH.col(0) * s11 - PH.col(1) * s01) * inv_det;
  K.col(1) = (PH.col(1) * s00 - PH.col(0) * s01) * inv_det;
  b.x += K * in.v;
  MatT<T, N> I_KH = MatT<T, N>::Identity();
  I_KH.template leftCols<2>() -= K;
  b.P = I_KH * b.P * I_KH.transpose() + K * R * K.transpose();
  symmetrize(b.P);
}

/// Q += q int_0^dt g(s) g(s)^T ds, g(s) = e + s b + s^2/2 a (the header's
/// equation): the noise of PSD q entering along e over a step of dt.
template <typename T, int N>
void add_process_noise(MatT<T, N>& Q, const T& q, const VecT<T, N>& a, const VecT<T, N>& b,
                       const VecT<T, N>& e, const T& dt) {
  const T dt2 = dt * dt, dt3 = dt2 * dt;
  const T k_ee = dt, k_be = dt2 / T(2), k_bb = dt3 / T(3), k_ae = dt3 / T(6);
  const T k_ab = dt3 * dt / T(8), k_aa = dt3 * dt2 / T(20);
  const MatT<T, N> be = b * e.transpose(), ae = a * e.transpose(), ab = a * b.transpose();
  Q += q * (k_ee * e * e.transpose() + k_be * (be + be.transpose()) + k_bb * b * b.transpose() +
            k_ae * (ae + ae.transpose()) + k_ab * (ab + ab.transpose()) + k_aa * a * a.transpose());
}

/// The mixture w_a N(a) + w_b N(b) (weights summing to 1) as one Gaussian
/// of the same mean and covariance:
///   x = w_a x_a + w_b x_b,  P = sum_i w_i (P_i + (x_i - x)(x_i - x)^T).
template <typename T, int N>
GaussianBelief<T, N> mixture(const GaussianBelief<T, N>& a, const T& w_a,
                             const GaussianBelief<T, N>& b, const T& w_b) {
  GaussianBelief<T, N> m;
  m.x = w_a * a.x + w_b * b.x;
  const VecT<T, N> da = a.x - m.x, db = b.x - m.x;
  m.P = w_a * (a.P + da * da.transpose()) + w_b * (b.P + db * db.transpose());
  symmetrize(m.P);
  return m;
}

/// A state's motion in the terms of the paper's input (track.csv's columns):
/// speed |v|, heading v/|v|, the turn rate, and where it turns faster than
/// `min_turn_rate` [rad/s], the centre of its arc a radius |v|/|omega| to
/// the side it turns to. Still when v = 0.
template <typename T>
void describe_motion(const Vec2T<T>& position, const Vec2T<T>& velocity, const T& turn_rate,
                     double min_turn_rate, MotionInput<T>& u) {
  using std::abs;
  using std::sqrt;
  u = MotionInput<T>{};
  const T v2 = velocity.squaredNorm();
  if (!(v2 > T(0))) return;
  u.speed = sqrt(v2);
  u.heading = velocity / u.speed;
  u.turn_rate = turn_rate;
  u.direction = turn_rate < T(0) ? -1 : 1;
  u.kind = MotionKind::Straight;
  if (!(abs(turn_rate) > T(min_turn_rate))) return;
  const T signed_radius = u.speed / turn_rate;
  u.radius = abs(signed_radius);
  u.centre = position + signed_radius * perp(u.heading);
  u.kind = MotionKind::Circle;
}

}  // namespace tsp
