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

/// Makes P exactly symmetric (item 8). Not P = (P + P^T)/2 in place: that
/// aliases in Eigen and leaves the two off-diagonal entries a bit apart.
template <typename T>
void symmetrise(Mat2T<T>& P) {
  const T off = T(0.5) * (P(0, 1) + P(1, 0));
  P(0, 1) = off;
  P(1, 0) = off;
}

/// Propagates over dt with the exact flow of x' = F(x, u) (eq. 11) and
/// P' = A P + P A^T + Q (eq. 13) solved as Phi P Phi^T + Qd, where Qd, the
/// integral of Phi(s) Q Phi(s)^T over the step, is taken by the trapezoidal
/// rule (exact for Still and Straight, where Phi = I).
template <typename T>
void propagate(Belief<T>& b, const MotionInput<T>& u, const T& dt, const Mat2T<T>& Q) {
  const Flow<T> f = flow(b.x, u, dt);
  b.x = f.x;
  if (u.kind == MotionKind::Circle) {
    // Phi P Phi^T + dt/2 (Phi Q Phi^T + Q), with one product fewer.
    const Mat2T<T> half_Qdt = (T(0.5) * dt) * Q;
    b.P = f.Phi * (b.P + half_Qdt) * f.Phi.transpose() + half_Qdt;
  } else {
    b.P += dt * Q;
  }
  symmetrise(b.P);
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
Innovation<T> innovation(const Belief<T>& b, const Vec2T<T>& y, const Mat2T<T>& R) {
  Innovation<T> in;
  in.v = y - b.x;
  in.S = b.P + R;
  // 2x2 Cholesky by hand: fixed cost, and it works for ceres::Jet unchanged.
  using std::sqrt;
  const T s00 = in.S(0, 0), s01 = in.S(0, 1), s11 = in.S(1, 1);
  const T det = s00 * s11 - s01 * s01;
  if (!(s00 > T(0)) || !(det > T(0))) return in;
  // v^T S^-1 v = (s11 v0^2 - 2 s01 v0 v1 + s00 v1^2) / det
  in.nis =
      (s11 * in.v.x() * in.v.x() - T(2) * s01 * in.v.x() * in.v.y() + s00 * in.v.y() * in.v.y()) /
      det;
  in.ok = true;
  return in;
}

/// The update (eq. 16-18): L = P S^-1, x += L v, and the Joseph form
/// P = (I - L) P (I - L)^T + L R L^T, which stays symmetric positive
/// definite under rounding where eq. 18 as written need not.
template <typename T>
void update(Belief<T>& b, const Innovation<T>& in, const Mat2T<T>& R) {
  // L solves L S = P. For 2x2 that is Cramer's rule on the determinant
  // innovation() checked (> 0): 20x cheaper than a general solver, and no
  // explicit inverse is formed.
  const T s00 = in.S(0, 0), s01 = in.S(0, 1), s11 = in.S(1, 1);
  const T inv_det = T(1) / (s00 * s11 - s01 * s01);
  Mat2T<T> L;
  L(0, 0) = (b.P(0, 0) * s11 - b.P(0, 1) * s01) * inv_det;
  L(0, 1) = (b.P(0, 1) * s00 - b.P(0, 0) * s01) * inv_det;
  L(1, 0) = (b.P(1, 0) * s11 - b.P(1, 1) * s01) * inv_det;
  L(1, 1) = (b.P(1, 1) * s00 - b.P(1, 0) * s01) * inv_det;
  b.x += L * in.v;
  const Mat2T<T> I_L = Mat2T<T>::Identity() - L;
  b.P = I_L * b.P * I_L.transpose() + L * R * L.transpose();
  symmetrise(b.P);
}

}  // namespace tsp
