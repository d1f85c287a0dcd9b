#pragma once
// Least-squares quadratics in time through a sliding window of positions,
// x(tau) = b0 + b1 tau + b2 tau^2, kept as running sums of the normal
// equations (O(1) per sample added or removed) about a base time that is
// moved now and then (resum) so that tau stays small and rounding bounded.
// - centred: the window on both sides of t, evaluated at t: a position
//   smoothed over its neighbours (a quadratic follows a turn where a moving
//   average cuts it) where the samples after t are known already: an
//   earlier lap (lap_predictor.cpp), the reference a prediction is scored
//   against (ledger.cpp);
// - trailing: the window ending now, evaluated and extrapolated from now
//   (the cv and ct predictors, local_predictors.cpp).
//
//   QuadraticSums q;
//   q.add(t, x);  q.remove(t_old, x_old);
//   QuadraticFit f = q.solve(t, 2);     // degree 2 about t; f.ok when solvable

#include <Eigen/Cholesky>
#include <algorithm>
#include <cstddef>

#include "core/types.hpp"

namespace tsp {

struct QuadraticFit {
  Vec2 b[3] = {Vec2::Zero(), Vec2::Zero(), Vec2::Zero()};  ///< about the time asked
  /// (A^T A)^-1 about the time asked: Var(b) per unit variance of the samples.
  Eigen::Matrix3d inverse = Eigen::Matrix3d::Zero();
  double rss = 0;  ///< sum of squared residuals [m^2], both axes
  std::size_t samples = 0;
  bool ok = false;
  /// Var(b0) per unit variance: about 2.25 / n for n samples spread evenly.
  double variance_factor() const { return inverse(0, 0); }
};

class QuadraticSums {
 public:
  void add(double t, const Vec2& x) { accumulate(t, x, 1.0); }
  void remove(double t, const Vec2& x) { accumulate(t, x, -1.0); }
  void clear() { *this = QuadraticSums{}; }
  /// Moves the base to `base` (call with the samples re-added after clear()).
  void rebase(double base) {
    clear();
    base_ = base;
  }
  double base() const { return base_; }
  std::size_t samples() const { return static_cast<std::size_t>(n_ + 0.5); }

  /// What solve() works out besides the coefficients.
  enum class Inverse : unsigned char { None, First, All };

  /// The fit of `degree` (1 or 2) about time t; `inverse` says how much of
  /// (A^T A)^-1 it needs (None: inverse stays zero and ok only says solved;
  /// First: its first column, for variance_factor()).
  QuadraticFit solve(double t, int degree, Inverse inverse = Inverse::All) const {
    QuadraticFit f;
    f.samples = samples();
    const int p = degree + 1;
    if (f.samples < static_cast<std::size_t>(p + 1)) return f;
    Eigen::Matrix3d A;
    A << n_, t1_, t2_, t1_, t2_, t3_, t2_, t3_, t4_;
    Eigen::Matrix<double, 3, 2> rhs;
    rhs.row(0) = y0_.transpose();
    rhs.row(1) = y1_.transpose();
    rhs.row(2) = y2_.transpose();
    if (p == 2) {  // the unused quadratic term: an identity block
      A.row(2).setZero();
      A.col(2).setZero();
      A(2, 2) = 1;
      rhs.row(2).setZero();
    }
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(A);
    if (ldlt.info() != Eigen::Success) return f;
    const Eigen::Matrix<double, 3, 2> c = ldlt.solve(rhs);
    if (!c.allFinite()) return f;
    // sum |x - fit|^2 = sum |x|^2 - c . rhs
    f.rss = std::max(0.0, xx_ - (c.array() * rhs.array()).sum());
    // The inverse a column at a time: solving for the identity whole went
    // through Eigen's general blocked path, a tenth of a run.
    const double s = t - base_;
    Eigen::Matrix3d inv = Eigen::Matrix3d::Zero();
    if (inverse == Inverse::All)
      for (int i = 0; i < 3; ++i)
        inv.col(i) = ldlt.solve(Eigen::Vector3d::Unit(i));
    if (p == 2) inv.row(2).setZero(), inv.col(2).setZero();
    // About t rather than the base: b = T c with the shift of tau by s.
    Eigen::Matrix3d T;
    T << 1, s, s * s, 0, 1, 2 * s, 0, 0, 1;
    const Eigen::Matrix<double, 3, 2> b = T * c;
    for (int i = 0; i < 3; ++i)
      f.b[i] = b.row(i).transpose();
    if (inverse == Inverse::All) {
      f.inverse = T * inv * T.transpose();
    } else if (inverse == Inverse::First) {
      // Var(b0 about t) = g^T (A^T A)^-1 g, g the first row of T: one solve.
      const Eigen::Vector3d g(1, s, p == 3 ? s * s : 0.0);
      f.inverse(0, 0) = g.dot(ldlt.solve(g));
    }
    f.ok = inverse == Inverse::None || f.inverse(0, 0) > 0;
    return f;
  }

 private:
  void accumulate(double t, const Vec2& x, double sign) {
    const double tau = t - base_, tau2 = tau * tau;
    n_ += sign;
    t1_ += sign * tau;
    t2_ += sign * tau2;
    t3_ += sign * tau2 * tau;
    t4_ += sign * tau2 * tau2;
    xx_ += sign * x.squaredNorm();
    y0_ += sign * x;
    y1_ += (sign * tau) * x;
    y2_ += (sign * tau2) * x;
  }
  double base_ = 0;
  double n_ = 0, t1_ = 0, t2_ = 0, t3_ = 0, t4_ = 0, xx_ = 0;
  Vec2 y0_ = Vec2::Zero(), y1_ = Vec2::Zero(), y2_ = Vec2::Zero();
};

}  // namespace tsp
