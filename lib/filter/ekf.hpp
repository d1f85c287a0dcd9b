#pragma once
// The continuous-discrete EKF of the paper (eq. 11-18; Beard & McLain,
// "Small Unmanned Aircraft", ch. 8) on the planar state x = [pe, pn] with
// H = C = I. Generic over the scalar for automatic differentiation.

#include <Eigen/Core>
#include <cmath>

#include "models/motion_model.hpp"

namespace tsp {

/// The filter's belief: mean and covariance.
template <typename T>
struct Belief {
  Vec2T<T> x = Vec2T<T>::Zero();
  Mat2T<T> P = Mat2T<T>::Identity();
};

/// Stores [p00, off; off, p11] with off = (p01 + p10)/2: P exactly
/// symmetric (item 8).
template <typename T>
void set_symmetric(Mat2T<T>& P, const T& p00, const T& p01, const T& p10, const T& p11) {
  const T off = T(0.5) * (p01 + p10);
  P(0, 0) = p00;
  P(0, 1) = off;
  P(1, 0) = off;
  P(1, 1) = p11;
}

/// Propagates over dt with the exact flow of x' = F(x, u) (eq. 11) and
/// P' = A P + P A^T + Q (eq. 13) solved as Phi P Phi^T + Qd, where Qd, the
/// integral of Phi(s) Q Phi(s)^T over the step, is taken by the trapezoidal
/// rule (exact for Still and Straight, where Phi = I).
///
/// The 2x2 algebra here and below is spelt out in scalars, and inline (the
/// tracker's step is one body then): with Eigen's packets and single-entry
/// writes mixed, P went through memory and its loads waited on the stores
/// (failed store forwarding). The sums are Eigen's, term for term, so the
/// results are the same to the bit.
template <typename T>
inline void propagate(Belief<T>& b, const MotionInput<T>& u, const T& dt, const Mat2T<T>& Q) {
  const Flow<T> f = flow(b.x, u, dt);
  b.x = f.x;
  const T p00 = b.P(0, 0), p01 = b.P(0, 1), p10 = b.P(1, 0), p11 = b.P(1, 1);
  T n00, n01, n10, n11;
  if (u.kind == MotionKind::Circle) {
    // Phi (P + Qdt/2) Phi^T + Qdt/2 (one product fewer than the two terms).
    const T h = T(0.5) * dt;
    const T q00 = h * Q(0, 0), q01 = h * Q(0, 1), q10 = h * Q(1, 0), q11 = h * Q(1, 1);
    const T x00 = p00 + q00, x01 = p01 + q01, x10 = p10 + q10, x11 = p11 + q11;
    const T f00 = f.Phi(0, 0), f01 = f.Phi(0, 1), f10 = f.Phi(1, 0), f11 = f.Phi(1, 1);
    const T m00 = f00 * x00 + f01 * x10, m01 = f00 * x01 + f01 * x11;  // M = Phi X
    const T m10 = f10 * x00 + f11 * x10, m11 = f10 * x01 + f11 * x11;
    n00 = (m00 * f00 + m01 * f01) + q00;  // M Phi^T + Qdt/2
    n01 = (m00 * f10 + m01 * f11) + q01;
    n10 = (m10 * f00 + m11 * f01) + q10;
    n11 = (m10 * f10 + m11 * f11) + q11;
  } else {
    n00 = p00 + dt * Q(0, 0);
    n01 = p01 + dt * Q(0, 1);
    n10 = p10 + dt * Q(1, 0);
    n11 = p11 + dt * Q(1, 1);
  }
  set_symmetric(b.P, n00, n01, n10, n11);
}

/// The innovation of a position measurement, v = y - x, S = R + P (eq. 17),
/// and its normalised square NIS = v^T S^-1 v.
template <typename T>
struct Innovation {
  Vec2T<T> v = Vec2T<T>::Zero();
  Mat2T<T> S = Mat2T<T>::Identity();
  T nis = T(0);
  bool ok = false;  ///< false when S is not positive definite (numerical trouble)
};

template <typename T>
inline Innovation<T> innovation(const Belief<T>& b, const Vec2T<T>& y, const Mat2T<T>& R) {
  Innovation<T> in;
  const T v0 = y.x() - b.x.x(), v1 = y.y() - b.x.y();
  const T s00 = b.P(0, 0) + R(0, 0), s01 = b.P(0, 1) + R(0, 1);
  const T s10 = b.P(1, 0) + R(1, 0), s11 = b.P(1, 1) + R(1, 1);
  in.v(0) = v0;
  in.v(1) = v1;
  in.S(0, 0) = s00;
  in.S(0, 1) = s01;
  in.S(1, 0) = s10;
  in.S(1, 1) = s11;
  // 2x2 Cholesky by hand: fixed cost, and it works for ceres::Jet unchanged.
  const T det = s00 * s11 - s01 * s01;
  if (!(s00 > T(0)) || !(det > T(0))) return in;
  // v^T S^-1 v = (s11 v0^2 - 2 s01 v0 v1 + s00 v1^2) / det
  in.nis = (s11 * v0 * v0 - T(2) * s01 * v0 * v1 + s00 * v1 * v1) / det;
  in.ok = true;
  return in;
}

/// -log N(v; 0, S) of an innovation without the constant log 2 pi:
/// 1/2 (v^T S^-1 v + log det S), the term of tsp-tune's likelihood.
template <typename T>
T neg_log_likelihood(const Innovation<T>& in) {
  using std::log;
  const Mat2T<T>& S = in.S;
  const T det = S(0, 0) * S(1, 1) - S(0, 1) * S(1, 0);
  return T(0.5) * (in.nis + log(det));
}

/// The update (eq. 16-18): L = P S^-1, x += L v, and the Joseph form
/// P = (I - L) P (I - L)^T + L R L^T, which stays symmetric positive
/// definite under rounding where eq. 18 as written need not.
template <typename T>
inline void update(Belief<T>& b, const Innovation<T>& in, const Mat2T<T>& R) {
  // L solves L S = P. For 2x2 that is Cramer's rule on the determinant
  // innovation() checked (> 0): 20x cheaper than a general solver, and no
  // explicit inverse is formed.
  const T s00 = in.S(0, 0), s01 = in.S(0, 1), s11 = in.S(1, 1);
  const T p00 = b.P(0, 0), p01 = b.P(0, 1), p10 = b.P(1, 0), p11 = b.P(1, 1);
  const T inv_det = T(1) / (s00 * s11 - s01 * s01);
  const T l00 = (p00 * s11 - p01 * s01) * inv_det;
  const T l01 = (p01 * s00 - p00 * s01) * inv_det;
  const T l10 = (p10 * s11 - p11 * s01) * inv_det;
  const T l11 = (p11 * s00 - p10 * s01) * inv_det;
  const T v0 = in.v(0), v1 = in.v(1);
  b.x(0) += l00 * v0 + l01 * v1;
  b.x(1) += l10 * v0 + l11 * v1;
  // Joseph form: (I - L) P (I - L)^T + L R L^T.
  const T i00 = T(1) - l00, i01 = T(0) - l01, i10 = T(0) - l10, i11 = T(1) - l11;
  const T a00 = i00 * p00 + i01 * p10, a01 = i00 * p01 + i01 * p11;  // (I - L) P
  const T a10 = i10 * p00 + i11 * p10, a11 = i10 * p01 + i11 * p11;
  const T r00 = R(0, 0), r01 = R(0, 1), r10 = R(1, 0), r11 = R(1, 1);
  const T c00 = l00 * r00 + l01 * r10, c01 = l00 * r01 + l01 * r11;  // L R
  const T c10 = l10 * r00 + l11 * r10, c11 = l10 * r01 + l11 * r11;
  set_symmetric(b.P, (a00 * i00 + a01 * i01) + (c00 * l00 + c01 * l01),
                (a00 * i10 + a01 * i11) + (c00 * l10 + c01 * l11),
                (a10 * i00 + a11 * i01) + (c10 * l00 + c11 * l01),
                (a10 * i10 + a11 * i11) + (c10 * l10 + c11 * l11));
}

/// The belief a track starts from at a measurement z of covariance R:
/// x = z, P = P0, or R when P0 is zero (the first fix's own noise).
template <typename T>
Belief<T> start_belief(const Vec2T<T>& z, const Mat2T<T>& R, const Mat2T<T>& P0) {
  Belief<T> b;
  b.x = z;
  b.P = P0.isZero() ? R : P0;
  return b;
}

/// What one EKF step did with its row.
enum class StepResult : unsigned char {
  Predicted,  ///< no measurement: propagated only
  Updated,    ///< propagated and corrected
  Gated,      ///< the innovation's NIS exceeded the gate: propagated only
  Failed,     ///< S not positive definite or the state not finite: restart
};

template <typename T>
struct StepOutcome {
  StepResult result = StepResult::Predicted;
  Innovation<T> innovation;  ///< of the measurement (Updated, Gated)
};

/// The verdict on a position measurement `z` of covariance `R` against the
/// prior `b` (any belief with an `innovation` overload: this file's, or the
/// model bank's GaussianBelief): its innovation (eq. 17), Failed when S is
/// not positive definite or anything is not finite, Gated when its NIS
/// exceeds `gate` (0: no gate), else Updated: the caller applies the update.
template <typename B, typename T>
inline StepOutcome<T> screen(const B& b, const Vec2T<T>& z, const Mat2T<T>& R, double gate) {
  using std::isfinite;  // ceres::isfinite for Jets, by ADL
  StepOutcome<T> out;
  out.innovation = innovation(b, z, R);
  if (!out.innovation.ok || !isfinite(out.innovation.nis) || !b.x.allFinite()) {
    out.result = StepResult::Failed;  // item 8: data, not a crash
    return out;
  }
  if (gate > 0 && out.innovation.nis > T(gate)) {
    out.result = StepResult::Gated;
    return out;
  }
  out.result = StepResult::Updated;
  return out;
}

/// One step of the continuous-discrete EKF, the one the tracker and tuning's
/// replay both run: propagate `b` over `dt` with the input `u` and process
/// noise PSD `Q` (eq. 11, 13); with a measurement `z` (nullptr: none) of
/// covariance `R`, its innovation (eq. 17), and, unless its NIS exceeds
/// `gate` (0: no gate), the update (eq. 16-18). On Gated and Failed `b`
/// keeps the propagated prior.
template <typename T>
inline StepOutcome<T> ekf_step(Belief<T>& b, const MotionInput<T>& u, const T& dt,
                               const Mat2T<T>& Q, const Vec2T<T>* z, const Mat2T<T>& R,
                               double gate = 0) {
  propagate(b, u, dt, Q);
  if (!z) return {};
  StepOutcome<T> out = screen(b, *z, R, gate);
  if (out.result == StepResult::Updated) update(b, out.innovation, R);
  return out;
}

}  // namespace tsp
