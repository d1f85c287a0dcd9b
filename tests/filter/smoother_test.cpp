// The RTS smoother (filter/smoother.hpp) against the dense batch solution of
// the same linear-Gaussian chain (batch_smoother.hpp), and its segments.

#include "filter/smoother.hpp"

#include <gtest/gtest.h>

#include <random>

#include "batch_smoother.hpp"

namespace tsp {
namespace {

using testing::batch_smooth;
using testing::ChainStep;
using testing::cv_step;

// A forward Kalman filter over the chain, written here: what the smoother
// is given (priors, transitions, posteriors), one row per step.
template <int N>
std::vector<SmootherRow<N>> forward(const VecT<double, N>& m0, const MatT<double, N>& P0,
                                    const std::vector<ChainStep<N>>& steps, const Mat2& R) {
  Eigen::Matrix<double, 2, N> H = Eigen::Matrix<double, 2, N>::Zero();
  H.template leftCols<2>().setIdentity();
  std::vector<SmootherRow<N>> rows(steps.size());
  VecT<double, N> x = m0;
  MatT<double, N> P = P0;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    SmootherRow<N>& row = rows[k];
    row.link = k == 0 ? SmootherLink::Start : SmootherLink::Chain;
    if (k > 0) {
      x = steps[k].F * x;
      P = steps[k].F * P * steps[k].F.transpose() + steps[k].Q;
      row.F = steps[k].F;
      row.x_prior = x;
      row.P_prior = P;
    }
    if (steps[k].z) {
      const Mat2 S = H * P * H.transpose() + R;
      const Eigen::Matrix<double, N, 2> K = P * H.transpose() * S.inverse();
      x += K * (*steps[k].z - H * x);
      P = (MatT<double, N>::Identity() - K * H) * P;
    }
    row.x = x;
    row.P = P;
  }
  return rows;
}

// A few dozen steps of irregular dt (0.02-0.3 s) with every fifth row
// without a fix, the fixes from a noisy truth.
std::vector<ChainStep<4>> cv_chain(std::mt19937& rng, const Mat2& R, int n) {
  std::uniform_real_distribution<double> dt(0.02, 0.3);
  std::normal_distribution<double> noise(0.0, 1.0);
  const Eigen::LLT<Mat2> r(R);
  std::vector<ChainStep<4>> steps;
  Vec2 p(3, -1), v(4, 2);
  for (int k = 0; k < n; ++k) {
    const double h = dt(rng);
    ChainStep<4> s = cv_step(h, 2.0);
    p += v * h;
    v += Vec2(noise(rng), noise(rng)) * 0.5;
    if (k % 5 != 3) s.z = p + r.matrixL() * Vec2(noise(rng), noise(rng));
    steps.push_back(s);
  }
  return steps;
}

TEST(RtsSmoother, ConstantVelocityEqualsTheDenseBatchSolution) {
  std::mt19937 rng(11);
  Mat2 R;
  R << 0.3, 0.05, 0.05, 0.2;
  std::vector<ChainStep<4>> steps = cv_chain(rng, R, 40);
  VecT<double, 4> m0;
  m0 << *steps[0].z, 0, 0;
  steps[0].z.reset();  // it is in m0, P0
  MatT<double, 4> P0 = MatT<double, 4>::Zero();
  P0.topLeftCorner<2, 2>() = R;
  P0.bottomRightCorner<2, 2>() = 100 * Mat2::Identity();

  std::vector<SmootherRow<4>> rows = forward<4>(m0, P0, steps, R);
  EXPECT_EQ(rts_smooth(rows), 0u);
  const auto batch = batch_smooth<4>(m0, P0, steps, R);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    SCOPED_TRACE(k);
    EXPECT_LT((rows[k].x - batch.x[k]).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((rows[k].P - batch.P[k]).cwiseAbs().maxCoeff(), 1e-9);
  }
  // The last row is the filter's own (x_N|N): it must equal the batch's too,
  // and the earlier ones must have moved from the filter's.
  EXPECT_GT((forward<4>(m0, P0, steps, R)[5].x - rows[5].x).norm(), 1e-3);
}

TEST(RtsSmoother, RandomWalkPositionEqualsTheDenseBatchSolution) {
  // x_k = x_k-1 + w, Q = q dt I: the paper's state on a still target.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> dt(0.05, 0.5);
  std::normal_distribution<double> noise(0.0, 0.4);
  const Mat2 R = 0.16 * Mat2::Identity();
  std::vector<ChainStep<2>> steps;
  for (int k = 0; k < 30; ++k) {
    ChainStep<2> s;
    const double h = dt(rng);
    s.F.setIdentity();
    s.Q << 0.5 * h, 0.1 * h, 0.1 * h, 0.3 * h;
    if (k % 7 != 2) s.z = Vec2(1 + noise(rng), 2 + noise(rng));
    steps.push_back(s);
  }
  const Vec2 m0 = *steps[0].z;
  steps[0].z.reset();  // it is in m0, P0
  std::vector<SmootherRow<2>> rows = forward<2>(m0, R, steps, R);
  rts_smooth(rows);
  const auto batch = batch_smooth<2>(m0, R, steps, R);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    SCOPED_TRACE(k);
    EXPECT_LT((rows[k].x - batch.x[k]).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((rows[k].P - batch.P[k]).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(RtsSmoother, ARestartSplitsTheChainAndALostRowIsLeftAlone) {
  std::mt19937 rng(5);
  const Mat2 R = 0.25 * Mat2::Identity();
  std::vector<ChainStep<4>> a = cv_chain(rng, R, 20), b = cv_chain(rng, R, 15);
  VecT<double, 4> m0a, m0b;
  m0a << *a[0].z, 0, 0;
  m0b << *b[0].z, 0, 0;
  a[0].z.reset();  // each in its m0, P0
  b[0].z.reset();
  MatT<double, 4> P0 = MatT<double, 4>::Identity() * 100;
  P0.topLeftCorner<2, 2>() = R;
  std::vector<SmootherRow<4>> ra = forward<4>(m0a, P0, a, R), rb = forward<4>(m0b, P0, b, R);
  SmootherRow<4> lost;  // SmootherLink::None, between the two tracks
  std::vector<SmootherRow<4>> both = ra;
  both.push_back(lost);
  both.insert(both.end(), rb.begin(), rb.end());
  std::vector<SmootherRow<4>> no_lost = ra;  // a restart right after the first track
  no_lost.insert(no_lost.end(), rb.begin(), rb.end());
  rts_smooth(ra);
  rts_smooth(rb);
  rts_smooth(both);
  rts_smooth(no_lost);
  const auto batch_a = batch_smooth<4>(m0a, P0, a, R), batch_b = batch_smooth<4>(m0b, P0, b, R);
  for (std::size_t k = 0; k < ra.size(); ++k) {
    EXPECT_EQ(both[k].x, ra[k].x) << k;
    EXPECT_EQ(no_lost[k].x, ra[k].x) << k;
    EXPECT_LT((ra[k].x - batch_a.x[k]).cwiseAbs().maxCoeff(), 1e-9) << k;
  }
  EXPECT_EQ(both[ra.size()].x, lost.x);
  for (std::size_t k = 0; k < rb.size(); ++k) {
    EXPECT_EQ(both[ra.size() + 1 + k].x, rb[k].x) << k;
    EXPECT_EQ(no_lost[ra.size() + k].P, rb[k].P) << k;
    EXPECT_LT((rb[k].x - batch_b.x[k]).cwiseAbs().maxCoeff(), 1e-9) << k;
  }
}

}  // namespace
}  // namespace tsp
