// The EKF steps (eq. 13, 16-18) against hand-worked cases and a numerical
// integration of the covariance equation.
#include "filter/ekf.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>

namespace tsp {
namespace {

TEST(EkfUpdate, HandWorkedDiagonalCase) {
  // P = diag(4, 1), R = I: S = diag(5, 2), L = diag(0.8, 0.5).
  Belief<double> b;
  b.x = Vec2(0, 0);
  b.P = Vec2(4, 1).asDiagonal();
  const Mat2 R = Mat2::Identity();
  const Innovation<double> in = innovation(b, Vec2(1, 2), R);
  ASSERT_TRUE(in.ok);
  EXPECT_DOUBLE_EQ(in.nis, 1.0 / 5 + 4.0 / 2);
  update(b, in, R);
  EXPECT_NEAR(b.x.x(), 0.8, 1e-15);
  EXPECT_NEAR(b.x.y(), 1.0, 1e-15);
  // Joseph: (1-0.8)^2 4 + 0.8^2 = 0.8 and (0.5)^2 + 0.5^2 = 0.5.
  EXPECT_NEAR(b.P(0, 0), 0.8, 1e-15);
  EXPECT_NEAR(b.P(1, 1), 0.5, 1e-15);
  EXPECT_NEAR(b.P(0, 1), 0.0, 1e-15);
}

TEST(EkfUpdate, FullCovarianceMatchesTheTextbookFormWithAnInverse) {
  Belief<double> b;
  b.x = Vec2(3, -1);
  b.P << 2.0, 0.7, 0.7, 1.5;
  Mat2 R;
  R << 0.5, -0.2, -0.2, 0.8;
  const Vec2 y(3.5, -2.0);
  // Independent: L = P (P + R)^-1, P+ = (I - L) P (eq. 18 as printed).
  const Mat2 L = b.P * (b.P + R).inverse();
  const Vec2 x_expected = b.x + L * (y - b.x);
  const Mat2 P_expected = (Mat2::Identity() - L) * b.P;
  const double nis_expected = (y - b.x).dot((b.P + R).inverse() * (y - b.x));
  const Innovation<double> in = innovation(b, y, R);
  EXPECT_NEAR(in.nis, nis_expected, 1e-12);
  update(b, in, R);
  EXPECT_TRUE(b.x.isApprox(x_expected, 1e-12));
  EXPECT_TRUE(b.P.isApprox(P_expected, 1e-12));
  EXPECT_EQ(b.P(0, 1), b.P(1, 0));  // exactly symmetric
}

TEST(EkfUpdate, NotPositiveDefiniteInnovationIsReportedNotUsed) {
  Belief<double> b;
  b.P << 1, 0, 0, -1;  // broken
  const Innovation<double> in = innovation(b, Vec2(1, 1), Mat2::Zero().eval());
  EXPECT_FALSE(in.ok);
}

TEST(EkfPropagate, StillAndStraightAddQdt) {
  Belief<double> b;
  b.P << 1, 0.1, 0.1, 2;
  Mat2 Q;
  Q << 0.4, 0.1, 0.1, 0.2;
  MotionInput<double> u;  // Still
  propagate(b, u, 0.5, Q);
  Mat2 expected;
  expected << 1.2, 0.15, 0.15, 2.1;
  EXPECT_TRUE(b.P.isApprox(expected, 1e-15));
  u.kind = MotionKind::Straight;
  u.speed = 2;
  u.heading = Vec2(0, 1);
  b.x = Vec2(1, 1);
  propagate(b, u, 0.5, Q);
  EXPECT_TRUE(b.x.isApprox(Vec2(1, 2)));
  EXPECT_TRUE(b.P.isApprox(expected + 0.5 * Q, 1e-15));
}

// eq. 13 integrated with RK4 along eq. 11 in fine steps, against one step
// of Phi P Phi^T + trapezoidal Qd.
TEST(EkfPropagate, CircleCovarianceMatchesIntegratedEquation13) {
  MotionInput<double> u;
  u.kind = MotionKind::Circle;
  u.speed = 5;
  u.centre = Vec2(10, -5);
  u.direction = -1;
  Mat2 Q;
  Q << 0.3, 0.05, 0.05, 0.6;
  Belief<double> b;
  b.x = Vec2(22, 3);
  b.P << 0.5, 0.1, 0.1, 0.2;
  for (double dt : {0.01, 0.05, 0.2}) {
    Vec2 x = b.x;
    Mat2 P = b.P;
    const int n = 4000;
    const double h = dt / n;
    auto dP = [&](const Vec2& xs, const Mat2& Ps) {
      const Mat2 A = circle_jacobian(xs, u);
      return Mat2(A * Ps + Ps * A.transpose() + Q);
    };
    for (int k = 0; k < n; ++k) {
      // RK4 on the joint (x, P) system.
      const Vec2 kx1 = circle_velocity(x, u);
      const Mat2 kp1 = dP(x, P);
      const Vec2 x2 = x + 0.5 * h * kx1;
      const Mat2 P2 = P + 0.5 * h * kp1;
      const Vec2 kx2 = circle_velocity(x2, u);
      const Mat2 kp2 = dP(x2, P2);
      const Vec2 x3 = x + 0.5 * h * kx2;
      const Mat2 P3 = P + 0.5 * h * kp2;
      const Vec2 kx3 = circle_velocity(x3, u);
      const Mat2 kp3 = dP(x3, P3);
      const Vec2 x4 = x + h * kx3;
      const Mat2 P4 = P + h * kp3;
      const Vec2 kx4 = circle_velocity(x4, u);
      const Mat2 kp4 = dP(x4, P4);
      x += h / 6 * (kx1 + 2 * kx2 + 2 * kx3 + kx4);
      P += h / 6 * (kp1 + 2 * kp2 + 2 * kp3 + kp4);
    }
    Belief<double> one = b;
    propagate(one, u, dt, Q);
    EXPECT_NEAR((one.x - x).norm(), 0.0, 1e-9) << "dt " << dt;
    // The trapezoidal Qd is second order in dt: tight at filter rates.
    EXPECT_NEAR((one.P - P).norm(), 0.0, 2e-3 * dt * dt + 1e-10) << "dt " << dt;
  }
}

}  // namespace
}  // namespace tsp

namespace tsp {
namespace {

// ekf_step is propagate, innovation, gate and update in that order: checked
// against the three called by hand, and its outcomes.
TEST(EkfStep, IsPropagateThenInnovationThenUpdate) {
  MotionInput<double> u;
  u.kind = MotionKind::Straight;
  u.speed = 2.0;
  u.heading = Vec2(0.6, 0.8);
  const Mat2 Q = Mat2::Identity() * 0.5, R = Mat2::Identity() * 0.25;
  Belief<double> a, b;
  a.x = b.x = Vec2(1, 2);
  a.P = b.P = Mat2::Identity();
  const Vec2 z(1.4, 2.3);
  const StepOutcome<double> o = ekf_step(a, u, 0.1, Q, &z, R);
  propagate(b, u, 0.1, Q);  // x + 0.2 heading, P + 0.05 I
  EXPECT_EQ(b.x, Vec2(1.12, 2.16));
  const Innovation<double> in = innovation(b, z, R);
  update(b, in, R);
  EXPECT_EQ(o.result, StepResult::Updated);
  EXPECT_EQ(o.innovation.nis, in.nis);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.P, b.P);
}

TEST(EkfStep, WithoutAMeasurementOrPastTheGateItKeepsThePrior) {
  MotionInput<double> still;
  const Mat2 Q = Mat2::Identity(), R = Mat2::Identity();
  Belief<double> b;
  const Vec2* none = nullptr;
  EXPECT_EQ(ekf_step(b, still, 0.5, Q, none, R).result, StepResult::Predicted);
  EXPECT_EQ(b.P, Mat2::Identity() * 1.5);
  // NIS of (3, 0) against S = P + R = 3.5 I is 9/3.5 = 2.57.
  const Vec2 far(3, 0);
  EXPECT_EQ(ekf_step(b, still, 0.5, Q, &far, R, 2.5).result, StepResult::Gated);
  EXPECT_EQ(b.x, Vec2::Zero());
  EXPECT_EQ(b.P, Mat2::Identity() * 2.0);
  EXPECT_EQ(ekf_step(b, still, 0.0, Q, &far, R, 3.5).result, StepResult::Updated);
  const Mat2 bad = -Mat2::Identity() * 5;  // S not positive definite
  EXPECT_EQ(ekf_step(b, still, 0.0, Q, &far, bad).result, StepResult::Failed);
}

TEST(EkfStep, StartBeliefTakesP0OrTheFixsOwnR) {
  const Mat2 R = Mat2::Identity() * 0.3, P0 = Mat2::Identity() * 7;
  EXPECT_EQ(start_belief(Vec2(1, 2), R, Mat2::Zero().eval()).P, R);
  EXPECT_EQ(start_belief(Vec2(1, 2), R, P0).P, P0);
  EXPECT_EQ(start_belief(Vec2(1, 2), R, P0).x, Vec2(1, 2));
}

}  // namespace
}  // namespace tsp
