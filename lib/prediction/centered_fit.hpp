#pragma once
// A position smoothed over its neighbours in time on both sides: the least
// squares quadratic x(tau) = b0 + b1 tau + b2 tau^2 through the samples
// within `half` seconds of t, evaluated at t (b0). A quadratic follows a
// turn where a moving average would cut it. Used where the samples after t
// are known already: an earlier lap (lap_predictor.cpp), and the reference
// a prediction is scored against once the measurements around its time are
// in (ledger.cpp).

#include <Eigen/Cholesky>
#include <cstddef>

#include "core/types.hpp"

namespace tsp {

struct CenteredFit {
  Vec2 x = Vec2::Zero();  ///< the smoothed position at t
  /// Var(b0) per unit variance of the samples: (A^T A)^-1 (0, 0), about
  /// 2.25 / n for n samples spread evenly.
  double variance_factor = 0;
  std::size_t samples = 0;
  bool ok = false;
};

/// `n` samples, sample i at time_at(i) with position pos_at(i); those
/// within `half` of t count; at least `min_samples` of them.
template <typename TimeAt, typename PosAt>
CenteredFit centered_fit(std::size_t n, const TimeAt& time_at, const PosAt& pos_at, double t,
                         double half, std::size_t min_samples = 5) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Matrix<double, 3, 2> rhs = Eigen::Matrix<double, 3, 2>::Zero();
  CenteredFit f;
  for (std::size_t i = 0; i < n; ++i) {
    const double tau = time_at(i) - t;
    if (tau < -half || tau > half) continue;
    const Eigen::Vector3d r(1, tau, tau * tau);
    A += r * r.transpose();
    rhs += r * Vec2(pos_at(i)).transpose();
    ++f.samples;
  }
  if (f.samples < min_samples) return f;
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(A);
  if (ldlt.info() != Eigen::Success) return f;
  const Eigen::Matrix<double, 3, 2> b = ldlt.solve(rhs);
  const Eigen::Vector3d e0 = ldlt.solve(Eigen::Vector3d::UnitX());
  if (!b.allFinite() || !(e0(0) > 0)) return f;
  f.x = b.row(0).transpose();
  f.variance_factor = e0(0);
  f.ok = true;
  return f;
}

}  // namespace tsp
