#pragma once
// The target's motion between measurements: the paper's circular-motion
// model (eq. 9-12), its constant-velocity limit on straight segments
// (METHOD.md item 2), and "still" before any motion has been fitted.
// Generic over the scalar so ceres::Jet runs through it for tuning.

#include <Eigen/Core>
#include <cmath>

#include "core/types.hpp"

namespace tsp {

/// Which velocity field drives the state between measurements.
enum class MotionKind : unsigned char {
  Still,     ///< nothing fitted yet: random walk, x' = 0
  Straight,  ///< |turn rate| below threshold: x' = Va * heading
  Circle,    ///< eq. 10 with turn direction: x' = s Va / rho * J (x - c)
};

const char* to_string(MotionKind kind);

/// The input u = [Va, pe0, pn0] of eq. 3, plus what the fit adds: turn
/// direction s = sign(delta) (METHOD.md item 1) and the heading used on
/// straight segments.
template <typename T>
struct MotionInput {
  MotionKind kind = MotionKind::Still;
  T speed = T(0);                        ///< Va [m/s]
  Vec2T<T> centre = Vec2T<T>::Zero();    ///< [pe0, pn0] [m], Circle only
  Vec2T<T> heading = Vec2T<T>::UnitX();  ///< unit tangent, Straight (and reported)
  T turn_rate = T(0);                    ///< signed, + counter-clockwise [rad/s]
  T radius = T(0);                       ///< fitted radius of curvature [m], Circle only
  int direction = 1;                     ///< s: +1 counter-clockwise, -1 clockwise
};

/// The same input in another scalar type (a double fit feeding a Jet filter).
template <typename T>
MotionInput<T> cast_input(const MotionInput<double>& d) {
  MotionInput<T> u;
  u.kind = d.kind;
  u.speed = T(d.speed);
  u.centre = d.centre.cast<T>();
  u.heading = d.heading.cast<T>();
  u.turn_rate = T(d.turn_rate);
  u.radius = T(d.radius);
  u.direction = d.direction;
  return u;
}

/// J = [0 -1; 1 0], the rotation by +90 degrees.
template <typename T>
Vec2T<T> perp(const Vec2T<T>& v) {
  return Vec2T<T>(-v.y(), v.x());
}

/// sin and cos together: one libm call for double (the filter's hot loop
/// spent a third of its time in separate sin and cos), two for other scalars.
template <typename T>
void sin_cos(const T& x, T& s, T& c) {
  using std::cos;
  using std::sin;
  s = sin(x);
  c = cos(x);
}
inline void sin_cos(double x, double& s, double& c) {
  // The filter's steps turn by a few hundredths of a radian: there the Taylor
  // series to x^11 is exact to rounding (next term < 2e-21) and 4x cheaper.
  if (std::abs(x) < 0.1) {
    const double x2 = x * x;
    // Horner with multiplications: a division here costs more than sincos.
    s = x * (1 - x2 * (1.0 / 6 -
                       x2 * (1.0 / 120 -
                             x2 * (1.0 / 5040 - x2 * (1.0 / 362880 - x2 * (1.0 / 39916800))))));
    c = 1 -
        x2 * (0.5 - x2 * (1.0 / 24 - x2 * (1.0 / 720 - x2 * (1.0 / 40320 - x2 * (1.0 / 3628800)))));
    return;
  }
  ::sincos(x, &s, &c);
}

/// R(theta), the planar rotation.
template <typename T>
Mat2T<T> rotation(const T& theta) {
  T s, c;
  sin_cos(theta, s, c);
  Mat2T<T> R;
  R << c, -s, s, c;
  return R;
}

/// eq. 10 with the turn direction: F(x, u) = s Va/rho [-(pn - pn0), pe - pe0].
template <typename T>
Vec2T<T> circle_velocity(const Vec2T<T>& x, const MotionInput<T>& u) {
  using std::sqrt;
  const Vec2T<T> r = x - u.centre;
  const T rho = sqrt(r.squaredNorm());
  return (T(u.direction) * u.speed / rho) * perp(r);
}

/// eq. 12: A = dF/dx = s Va/rho^3 [dn de, -de^2; dn^2, -de dn], de = pe - pe0,
/// dn = pn - pn0. Trace and determinant are zero: A is nilpotent.
template <typename T>
Mat2T<T> circle_jacobian(const Vec2T<T>& x, const MotionInput<T>& u) {
  using std::sqrt;
  const Vec2T<T> r = x - u.centre;
  const T rho2 = r.squaredNorm();
  const T k = T(u.direction) * u.speed / (rho2 * sqrt(rho2));
  const T de = r.x(), dn = r.y();
  Mat2T<T> A;
  A << dn * de, -de * de, dn * dn, -de * dn;
  return k * A;
}

/// The exact flow of x' = F(x, u) over dt and its state-transition matrix
/// Phi = d x(dt) / d x(0), which solves Phi' = A Phi (so Phi P Phi^T solves
/// eq. 13 without Q). On the circle the flow is a rotation about the centre
/// by s Va dt / rho; rho depends on x, which gives Phi its shear term:
/// Phi = R(theta) (I - s Va dt / rho^3 J r r^T), r = x - c.
template <typename T>
struct Flow {
  Vec2T<T> x;
  Mat2T<T> Phi;
};

template <typename T>
inline Flow<T> flow(const Vec2T<T>& x, const MotionInput<T>& u, const T& dt) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  Flow<T> f;
  switch (u.kind) {
    case MotionKind::Still:
      f.x = x;
      f.Phi.setIdentity();
      break;
    case MotionKind::Straight:
      f.x = x + u.speed * dt * u.heading;
      f.Phi.setIdentity();
      break;
    case MotionKind::Circle: {
      // In scalars, as propagate() is: the same sums, without the trips
      // through memory that Eigen's packets took here.
      const T rx = x.x() - u.centre.x(), ry = x.y() - u.centre.y();
      const T rho2 = rx * rx + ry * ry;
      const T rho = sqrt(rho2);
      const T sv_dt = T(u.direction) * u.speed * dt;
      const T theta = sv_dt / rho;
      T s, c;
      sin_cos(theta, s, c);
      const T ex = c * rx - s * ry, ey = s * rx + c * ry;  // R(theta) r
      f.x(0) = u.centre.x() + ex;
      f.x(1) = u.centre.y() + ey;
      // Phi = R(theta) - (sv_dt / rho^3) J R(theta) r r^T, using R J = J R.
      const T k = sv_dt / (rho2 * rho);
      const T jx = k * -ey, jy = k * ex;  // k J R(theta) r
      f.Phi(0, 0) = c - jx * rx;
      f.Phi(0, 1) = -s - jx * ry;
      f.Phi(1, 0) = s - jy * rx;
      f.Phi(1, 1) = c - jy * ry;
      break;
    }
  }
  return f;
}

}  // namespace tsp
