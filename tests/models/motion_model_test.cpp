// eq. 10-12 and the exact flow, against finite differences and closed forms.
#include "models/motion_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace tsp {
namespace {

MotionInput<double> circle_input(double speed, Vec2 centre, int direction) {
  MotionInput<double> u;
  u.kind = MotionKind::Circle;
  u.speed = speed;
  u.centre = centre;
  u.direction = direction;
  return u;
}

// eq. 12 against central differences of eq. 10 at many random points.
TEST(CircularMotion, JacobianMatchesFiniteDifferences) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(-50, 50), speed(0.5, 20);
  for (int i = 0; i < 500; ++i) {
    const auto u = circle_input(speed(rng), Vec2(pos(rng), pos(rng)), i % 2 ? 1 : -1);
    Vec2 x(pos(rng), pos(rng));
    if ((x - u.centre).norm() < 1.0) continue;  // F is singular at the centre
    const Mat2 A = circle_jacobian(x, u);
    const double h = 1e-6;
    for (int j = 0; j < 2; ++j) {
      Vec2 dx = Vec2::Zero();
      dx[j] = h;
      const Vec2 col =
          (circle_velocity<double>(x + dx, u) - circle_velocity<double>(x - dx, u)) / (2 * h);
      const double scale = u.speed / (x - u.centre).norm();
      EXPECT_NEAR(A(0, j), col(0), 1e-6 * scale) << "point " << i;
      EXPECT_NEAR(A(1, j), col(1), 1e-6 * scale) << "point " << i;
    }
  }
}

// The paper's A (eq. 12) written out literally, independent of our code.
TEST(CircularMotion, JacobianIsThePapersEquation12) {
  const double Va = 3.0, pe0 = 1.0, pn0 = -2.0, pe = 4.0, pn = 2.0;
  const auto u = circle_input(Va, Vec2(pe0, pn0), 1);
  const double de = pe - pe0, dn = pn - pn0, r3 = std::pow(de * de + dn * dn, 1.5);
  Mat2 paper;
  paper << dn * de, -de * de, dn * dn, -de * dn;
  paper *= Va / r3;
  EXPECT_TRUE(circle_jacobian(Vec2(pe, pn), u).isApprox(paper, 1e-14));
  EXPECT_NEAR(paper.trace(), 0.0, 1e-15);  // nilpotent: trace and det vanish
  EXPECT_NEAR(paper(0, 0) * paper(1, 1) - paper(0, 1) * paper(1, 0), 0.0, 1e-15);
}

TEST(CircularMotion, VelocityIsTangentAtSpeedAndTurnsBothWays) {
  const auto ccw = circle_input(5.0, Vec2(10, 10), 1);
  const auto cw = circle_input(5.0, Vec2(10, 10), -1);
  const Vec2 x(13, 14);  // 5 m from the centre
  EXPECT_NEAR(circle_velocity(x, ccw).norm(), 5.0, 1e-12);
  EXPECT_NEAR(circle_velocity(x, ccw).dot(x - ccw.centre), 0.0, 1e-12);
  // Counter-clockwise: the cross product r x v is positive.
  const Vec2 r = x - ccw.centre, v = circle_velocity(x, ccw);
  EXPECT_GT(r.x() * v.y() - r.y() * v.x(), 0.0);
  EXPECT_TRUE(circle_velocity(x, cw).isApprox(-v));
}

// The flow against a fine RK4 integration of eq. 10, and Phi against finite
// differences of the flow.
TEST(CircularMotion, FlowMatchesIntegrationAndPhiMatchesFiniteDifferences) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> pos(-30, 30), speed(1, 15), dt(0.001, 2.0);
  for (int i = 0; i < 200; ++i) {
    const auto u = circle_input(speed(rng), Vec2(pos(rng), pos(rng)), i % 2 ? 1 : -1);
    Vec2 x(pos(rng), pos(rng));
    if ((x - u.centre).norm() < 2.0) continue;
    const double T = dt(rng);
    Vec2 y = x;
    const int n = 2000;
    const double h = T / n;
    for (int k = 0; k < n; ++k) {
      const Vec2 k1 = circle_velocity(y, u), k2 = circle_velocity<double>(y + 0.5 * h * k1, u),
                 k3 = circle_velocity<double>(y + 0.5 * h * k2, u),
                 k4 = circle_velocity<double>(y + h * k3, u);
      y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    const Flow<double> f = flow(x, u, T);
    EXPECT_NEAR((f.x - y).norm(), 0.0, 1e-9) << "case " << i;
    const double e = 1e-6;
    for (int j = 0; j < 2; ++j) {
      Vec2 dx = Vec2::Zero();
      dx[j] = e;
      const Vec2 col = (flow<double>(x + dx, u, T).x - flow<double>(x - dx, u, T).x) / (2 * e);
      EXPECT_NEAR((f.Phi.col(j) - col).norm(), 0.0, 1e-6) << "case " << i;
    }
  }
}

TEST(CircularMotion, StraightAndStillFlows) {
  MotionInput<double> u;
  u.kind = MotionKind::Straight;
  u.speed = 2.0;
  u.heading = Vec2(0.6, 0.8);
  const Flow<double> f = flow(Vec2(1, 1), u, 0.5);
  EXPECT_TRUE(f.x.isApprox(Vec2(1.6, 1.8)));
  EXPECT_TRUE(f.Phi.isIdentity());
  u.kind = MotionKind::Still;
  EXPECT_TRUE(flow(Vec2(1, 1), u, 0.5).x.isApprox(Vec2(1, 1)));
}

}  // namespace
}  // namespace tsp
