// The model bank's filters against independent computations: the CV
// filter's covariance against the closed form of white-noise acceleration
// and against the batch (information form) posterior of the same linear
// model, the CT and CTRV Jacobians against central differences, their
// closed forms against the arc they fly, and the turn functions' series
// against long-double evaluation on both sides of the switch.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <vector>

#include "filter/models/ct.hpp"
#include "filter/models/ctrv.hpp"
#include "filter/models/cv.hpp"
#include "filter/models/turn.hpp"

namespace tsp {
namespace {

using Vec4 = Eigen::Matrix<double, 4, 1>;
using Mat4 = Eigen::Matrix<double, 4, 4>;
using Vec5 = Eigen::Matrix<double, 5, 1>;
using Mat5 = Eigen::Matrix<double, 5, 5>;

// The white-noise-acceleration model written out here, not taken from cv.hpp.
Mat4 wna_phi(double dt) {
  Mat4 F = Mat4::Identity();
  F(0, 2) = F(1, 3) = dt;
  return F;
}
Mat4 wna_q(double q, double dt) {
  Mat4 Q = Mat4::Zero();
  for (int a = 0; a < 2; ++a) {
    Q(a, a) = q * dt * dt * dt / 3;
    Q(a, a + 2) = Q(a + 2, a) = q * dt * dt / 2;
    Q(a + 2, a + 2) = q * dt;
  }
  return Q;
}

Mat4 random_spd(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0, 1);
  Mat4 A;
  for (int i = 0; i < 16; ++i)
    A(i) = n(rng);
  return A * A.transpose() + Mat4::Identity() * 0.1;
}

TEST(Cv, PredictionsOfAnyLengthsAddUpToTheClosedFormOfTheirSum) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> step(0.005, 0.4);
  GaussianBelief<double, 4> b;
  b.x << 1, -2, 3, 0.5;
  b.P = random_spd(rng);
  const GaussianBelief<double, 4> b0 = b;
  const double q = 0.7;
  double T = 0;
  for (int k = 0; k < 37; ++k) {
    const double dt = step(rng);
    cv_predict(b, dt, q);
    T += dt;
  }
  // x(T) = Phi(T) x0, P(T) = Phi(T) P0 Phi(T)^T + Qd(T): one step of the sum.
  const Mat4 F = wna_phi(T);
  EXPECT_LT((b.x - F * b0.x).norm(), 1e-12);
  const Mat4 expected = F * b0.P * F.transpose() + wna_q(q, T);
  EXPECT_LT((b.P - expected).norm(), 1e-10 * expected.norm()) << b.P << "\n\n" << expected;
}

// The filter's posterior after n fixes at irregular times is the batch
// least-squares posterior of the whole linear-Gaussian problem: the
// information matrix over all states x0..xn, its inverse's last block.
TEST(Cv, KalmanPosteriorIsTheBatchInformationFormPosterior) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> step(0.02, 0.3);
  std::normal_distribution<double> noise(0, 0.4);
  const int n = 15;
  const double q = 0.3;
  Mat2 R;
  R << 0.16, 0.03, 0.03, 0.25;
  const Vec2 z0(2, -1);
  GaussianBelief<double, 4> b = cv_start(z0, R);
  const GaussianBelief<double, 4> prior = b;

  const int N = 4 * (n + 1);
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(N, N);  // information
  Eigen::VectorXd eta = Eigen::VectorXd::Zero(N);
  L.topLeftCorner<4, 4>() += prior.P.inverse();
  eta.head<4>() += prior.P.inverse() * prior.x;
  Eigen::Matrix<double, 2, 4> H = Eigen::Matrix<double, 2, 4>::Zero();
  H(0, 0) = H(1, 1) = 1;
  for (int k = 1; k <= n; ++k) {
    const double dt = step(rng);
    const Vec2 z(2 + 3.0 * k * 0.1 + noise(rng), -1 + 0.5 * k + noise(rng));
    cv_predict(b, dt, q);
    const StepOutcome<double> o = screen(b, z, R, 0.0);
    ASSERT_EQ(o.result, StepResult::Updated);
    update(b, o.innovation, R);
    // x_k - Phi x_(k-1) ~ N(0, Qd): the rows [-Phi, I] weighted by Qd^-1.
    Eigen::Matrix<double, 4, 8> D;
    D << -wna_phi(dt), Mat4::Identity();
    L.block<8, 8>(4 * (k - 1), 4 * (k - 1)) += D.transpose() * wna_q(q, dt).inverse() * D;
    L.block<4, 4>(4 * k, 4 * k) += H.transpose() * R.inverse() * H;
    eta.segment<4>(4 * k) += H.transpose() * R.inverse() * z;
  }
  const Eigen::MatrixXd cov = L.inverse();
  const Eigen::VectorXd mean = L.ldlt().solve(eta);
  EXPECT_LT((b.x - mean.tail<4>()).norm(), 1e-9);
  EXPECT_LT((b.P - cov.bottomRightCorner<4, 4>()).norm(), 1e-9 * b.P.norm());
}

// ------------------------------------------------------------- turn functions

TEST(TurnFunctions, SeriesAndQuotientsAgreeWithLongDoubleOnBothSidesOfTheSwitch) {
  const TurnFunctions<double> zero = turn_functions(0.0);
  EXPECT_EQ(zero.S, 1.0);
  EXPECT_EQ(zero.C, 0.0);
  EXPECT_EQ(zero.dS, 0.0);
  EXPECT_EQ(zero.dC, 0.5);
  for (double t : {1e-9, -3e-5, 0.004, -0.0999999, 0.1, 0.1000001, -0.2, 0.3, 2.5}) {
    const TurnFunctions<double> f = turn_functions(t);
    const long double x = t, s = std::sin(x), c = std::cos(x), h = std::sin(x / 2);
    const long double S = s / x, C = 2 * h * h / x;
    const long double dS = (c - S) / x, dC = (s - C) / x;
    // dS in long double cancels to ~1e-19 / t; the rest is double rounding.
    const double tol = 5e-15 + 1e-18 / std::abs(t);
    EXPECT_NEAR(f.S, static_cast<double>(S), tol) << t;
    EXPECT_NEAR(f.C, static_cast<double>(C), 5e-15 * std::abs(t)) << t;
    EXPECT_NEAR(f.dS, static_cast<double>(dS), tol) << t;
    EXPECT_NEAR(f.dC, static_cast<double>(dC), tol) << t;
  }
}

// ------------------------------------------------------------- CT and CTRV

// Central differences of a flow's x' in each component of x.
template <typename Flow>
Mat5 numeric_jacobian(const Flow& flow, const Vec5& x, double dt) {
  Mat5 J;
  for (int j = 0; j < 5; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(x(j)));
    Vec5 up = x, down = x;
    up(j) += h;
    down(j) -= h;
    J.col(j) = (flow(up, dt).x - flow(down, dt).x) / (2 * h);
  }
  return J;
}

// States turning fast, slowly (the series: |omega dt| < 1e-2), not at all,
// and on the switch.
std::vector<Vec5> turning_states(bool cartesian) {
  std::vector<Vec5> xs;
  for (double omega : {0.7, -0.35, 0.05, -0.001, 0.0, 0.1999}) {
    Vec5 x;
    if (cartesian)
      x << 3, -4, 4.2, -1.3, omega;
    else
      x << 3, -4, 5.5, 2.1, omega;
    xs.push_back(x);
  }
  return xs;
}

// The analytic F of `flow` against central differences, on every state of
// turning_states and two step lengths.
template <typename Flow>
void expect_jacobian_of(const Flow& flow, bool cartesian) {
  for (const Vec5& x : turning_states(cartesian))
    for (double dt : {0.05, 0.5}) {
      const Mat5 F = flow(x, dt).F, N = numeric_jacobian(flow, x, dt);
      EXPECT_LT((F - N).cwiseAbs().maxCoeff(), 1e-7) << "omega " << x(4) << " dt " << dt << "\n"
                                                     << F << "\n\n"
                                                     << N;
    }
}

TEST(Ct, JacobianIsTheCentralDifferenceOfTheFlow) {
  expect_jacobian_of([](const Vec5& x, double dt) { return ct_flow(x, dt); }, true);
}

TEST(Ctrv, JacobianIsTheCentralDifferenceOfTheFlow) {
  expect_jacobian_of([](const Vec5& x, double dt) { return ctrv_flow(x, dt); }, false);
}

// A point on a circle of centre c and radius r at angle phi, flown at rate w.
struct Arc {
  Vec2 c{12, -7};
  double r = 15, w = 0.3;
  Vec2 at(double phi) const { return c + r * Vec2(std::cos(phi), std::sin(phi)); }
  Vec2 velocity(double phi) const { return r * w * Vec2(-std::sin(phi), std::cos(phi)); }
};

TEST(Ct, FlowFliesTheArcAndTheLineExactly) {
  for (double w : {0.3, -0.3, 1e-4}) {
    Arc arc;
    arc.w = w;
    arc.r = 4.5 / std::abs(w);
    Vec5 x;
    x << arc.at(0.4), arc.velocity(0.4), w;
    for (double dt : {0.01, 0.7, 3.0}) {
      const StateFlow<double, 5> f = ct_flow(x, dt);
      const double phi = 0.4 + w * dt;
      EXPECT_LT((f.x.head<2>() - arc.at(phi)).norm(), 1e-9 * arc.r) << w << " " << dt;
      EXPECT_LT((f.x.segment<2>(2) - arc.velocity(phi)).norm(), 1e-12) << w << " " << dt;
    }
  }
  Vec5 line;
  line << 1, 2, 3, -4, 0;
  EXPECT_LT((ct_flow(line, 2.0).x.head<2>() - Vec2(7, -6)).norm(), 1e-15);
}

TEST(Ctrv, FlowFliesTheArcAndTheLineExactly) {
  for (double w : {0.3, -0.3, 1e-4}) {
    Arc arc;
    arc.w = w;
    arc.r = 4.5 / std::abs(w);
    const Vec2 v0 = arc.velocity(0.4);
    Vec5 x;
    x << arc.at(0.4), v0.norm(), std::atan2(v0.y(), v0.x()), w;
    for (double dt : {0.01, 0.7, 3.0}) {
      const StateFlow<double, 5> f = ctrv_flow(x, dt);
      EXPECT_LT((f.x.head<2>() - arc.at(0.4 + w * dt)).norm(), 1e-9 * arc.r) << w << " " << dt;
      EXPECT_EQ(f.x(2), x(2));
      EXPECT_NEAR(f.x(3), x(3) + w * dt, 1e-15);
    }
  }
  Vec5 line;
  line << 1, 2, 5, std::atan2(-4.0, 3.0), 0;
  EXPECT_LT((ctrv_flow(line, 2.0).x.head<2>() - Vec2(7, -6)).norm(), 1e-14);
}

// The process noise integral against a quadrature of its definition,
// int_0^dt Phi(s) L q L^T Phi(s)^T ds with Phi(s) = exp(A s), A the
// Jacobian the header names (here: CTRV's at the step's start).
TEST(Ctrv, ProcessNoiseIsTheIntegralOfTheFrozenJacobiansFlow) {
  Vec5 x;
  x << 0, 0, 6.0, 0.8, 0.4;
  const double dt = 0.9, q_a = 1.3, q_w = 0.2;
  Mat5 A = Mat5::Zero();
  A(0, 2) = std::cos(x(3));
  A(0, 3) = -x(2) * std::sin(x(3));
  A(1, 2) = std::sin(x(3));
  A(1, 3) = x(2) * std::cos(x(3));
  A(3, 4) = 1;
  Mat5 Lq = Mat5::Zero();
  Lq(2, 2) = q_a;
  Lq(4, 4) = q_w;
  Mat5 integral = Mat5::Zero();
  const int steps = 2000;  // Simpson's rule: exact for the polynomial of degree 4 here
  for (int i = 0; i <= steps; ++i) {
    const double s = dt * i / steps;
    const Mat5 Phi = Mat5::Identity() + A * s + A * A * s * s / 2;  // A^3 = 0
    const double w = (i == 0 || i == steps) ? 1 : (i % 2 ? 4 : 2);
    integral += w * Phi * Lq * Phi.transpose();
  }
  integral *= dt / steps / 3;
  ASSERT_LT((A * A * A).norm(), 1e-15);
  const Mat5 Q = ctrv_process_noise(x, dt, q_a, q_w);
  EXPECT_LT((Q - integral).norm(), 1e-12 * integral.norm()) << Q << "\n\n" << integral;
}

// The CT filter alone on a noiseless circle: after the start-up it is on
// the circle to rounding.
TEST(Ct, NoiselessConstantTurnIsTrackedExactly) {
  Arc arc;
  const double rate = 20, R_sigma = 0.5;
  const Mat2 R = Mat2::Identity() * R_sigma * R_sigma;
  GaussianBelief<double, 5> b = ct_start(arc.at(0), R);
  double worst = 0;
  for (int k = 1; k <= 60 * rate; ++k) {
    const double t = k / rate, phi = arc.w * t;
    ct_predict(b, 1 / rate, 1.0, 0.1);
    const StepOutcome<double> o = screen(b, arc.at(phi), R, 0.0);
    ASSERT_EQ(o.result, StepResult::Updated);
    update(b, o.innovation, R);
    if (t > 40) {
      worst = std::max(worst, (b.x.head<2>() - arc.at(phi)).norm());
      EXPECT_NEAR(b.x(4), arc.w, 1e-8);
    }
  }
  EXPECT_LT(worst, 1e-7);
}

}  // namespace
}  // namespace tsp
