#pragma once
// The smoothed states of a linear-Gaussian chain computed the long way, as
// the tests' independent reference for the RTS smoother: the whole track's
// posterior from one dense information-form system,
//   minimise  |x_0 - m_0|^2_P0^-1 + sum_k |x_k - F_k x_k-1|^2_Qk^-1
//             + sum_{k with a fix} |z_k - H x_k|^2_R^-1,
// whose normal equations Lambda X = eta give the means (the solution) and
// the covariances (the diagonal blocks of Lambda^-1).

#include <Eigen/Dense>
#include <optional>
#include <vector>

namespace tsp::testing {

template <int N>
struct ChainStep {
  Eigen::Matrix<double, N, N> F, Q;  ///< from the previous state (unused at k = 0)
  std::optional<Eigen::Vector2d> z;  ///< a position fix, H = [I 0]
};

// Constant velocity [pe, pn, ve, vn] under white acceleration of PSD q:
// the exact Phi and Qd for each dt (Bar-Shalom et al., sec. 6.2.2).
inline ChainStep<4> cv_step(double dt, double q) {
  ChainStep<4> s;
  s.F.setIdentity();
  s.F(0, 2) = s.F(1, 3) = dt;
  s.Q.setZero();
  for (int a = 0; a < 2; ++a) {
    s.Q(a, a) = q * dt * dt * dt / 3;
    s.Q(a, a + 2) = s.Q(a + 2, a) = q * dt * dt / 2;
    s.Q(a + 2, a + 2) = q * dt;
  }
  return s;
}

template <int N>
struct BatchSmoothed {
  std::vector<Eigen::Matrix<double, N, 1>> x;
  std::vector<Eigen::Matrix<double, N, N>> P;
};

template <int N>
BatchSmoothed<N> batch_smooth(const Eigen::Matrix<double, N, 1>& m0,
                              const Eigen::Matrix<double, N, N>& P0,
                              const std::vector<ChainStep<N>>& steps, const Eigen::Matrix2d& R) {
  using Mat = Eigen::Matrix<double, N, N>;
  const int n = static_cast<int>(steps.size());
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(N * n, N * n);
  Eigen::VectorXd eta = Eigen::VectorXd::Zero(N * n);
  const Mat P0i = P0.inverse();
  L.block<N, N>(0, 0) += P0i;
  eta.segment<N>(0) += P0i * m0;
  Eigen::Matrix<double, 2, N> H = Eigen::Matrix<double, 2, N>::Zero();
  H.template leftCols<2>().setIdentity();
  const Eigen::Matrix2d Ri = R.inverse();
  for (int k = 0; k < n; ++k) {
    if (k > 0) {  // the residual x_k - F x_k-1 = [-F I] [x_k-1; x_k]
      Eigen::Matrix<double, N, 2 * N> J;
      J << -steps[k].F, Mat::Identity();
      L.block<2 * N, 2 * N>(N * (k - 1), N * (k - 1)) += J.transpose() * steps[k].Q.inverse() * J;
    }
    if (steps[k].z) {
      L.block<N, N>(N * k, N * k) += H.transpose() * Ri * H;
      eta.segment<N>(N * k) += H.transpose() * Ri * *steps[k].z;
    }
  }
  const Eigen::LDLT<Eigen::MatrixXd> solve(L);
  const Eigen::VectorXd X = solve.solve(eta);
  const Eigen::MatrixXd C = solve.solve(Eigen::MatrixXd::Identity(N * n, N * n));
  BatchSmoothed<N> out;
  for (int k = 0; k < n; ++k) {
    out.x.push_back(X.segment<N>(N * k));
    out.P.push_back(C.block<N, N>(N * k, N * k));
  }
  return out;
}

}  // namespace tsp::testing
