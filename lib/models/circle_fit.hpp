#pragma once
// The sliding-window rotation fit of eq. 4-8, in closed form with running
// sums (O(1) per sample), with what METHOD.md adds: a difference baseline
// (item 3), turn direction from the sign of delta (item 1), a straight-line
// fallback (item 2), speed from the same window (item 5) and time, not
// sample counts, for rates (item 6).
//
//   CircleFit<double> fit({.window = 20, .baseline = 10});
//   for (const auto& m : log.rows) {
//     fit.push(m.t, m.z);
//     MotionInput<double> u = fit.input();   // Va, centre, turn rate, ...
//   }
//
// A difference is d(k) = p(k) - p(k-b), b the baseline. On a circle,
// d(k) = R(delta) d(k-b): the least-squares [cos, sin] of eq. 6 over a
// window of such pairs has the closed form
//   cos ~ sum d(k-b) . d(k),  sin ~ sum d(k-b) x d(k),  delta = atan2(sin, cos)
// since A^T A = sum |d(k-b)|^2 I. Common mistake: b = 1 (the paper, eq. 5)
// at high rate and real noise; the rotation then drowns in the noise.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "models/motion_model.hpp"
#include "models/ring.hpp"

namespace tsp {

/// Where the heading at the latest sample comes from.
enum class HeadingFrom : unsigned char {
  Window,          ///< the sum of the window's differences, rotated to now (less noise)
  LastDifference,  ///< the last difference alone, rotated to now (the paper, eq. 8)
};

struct CircleFitSettings {
  int window = 20;              ///< pairs of differences in the fit (eq. 6), >= 1
  int baseline = 10;            ///< samples spanned by one difference, >= 1 (1 = the paper)
  int min_pairs = 0;            ///< pairs needed before the circle is used; 0 = a full window
  double min_turn_rate = 1e-3;  ///< [rad/s]; below it the motion is straight (item 2)
  HeadingFrom heading = HeadingFrom::Window;
  /// Empty when valid, else what is wrong, naming the setting.
  std::string problem() const;
};

template <typename T>
class CircleFit {
 public:
  explicit CircleFit(const CircleFitSettings& settings);

  /// Forget every sample (after a filter restart).
  void reset();
  /// Adds the position p at time t (t strictly increasing).
  void push(double t, const Vec2T<T>& p);
  /// The fitted input at the latest sample: Still with fewer than b+1
  /// samples, Straight until min_pairs pairs or while |turn rate| is below
  /// min_turn_rate, Circle otherwise.
  MotionInput<T> input() const {
    MotionInput<T> u;
    input(u);
    return u;
  }
  /// The same, written over `u` (no copy of the result through memory).
  void input(MotionInput<T>& u) const;
  /// The rotation between differences one baseline apart [rad]; 0 without pairs.
  T delta() const;

  std::size_t samples() const { return pushed_; }
  std::size_t pairs() const { return pairs_in_window_; }
  const CircleFitSettings& settings() const { return settings_; }

 private:
  struct Difference {  // d(k) = p(k) - p(k-b)
    Vec2T<T> d;
    T length;
    double dt;     // t(k) - t(k-b)
    double mid_t;  // (t(k) + t(k-b)) / 2, when its direction is the tangent's
  };
  struct Pair {                        // d(k-b), d(k): one block of rows of eq. 6
    T dot, cross, weight, weight_tau;  // weight = |d(k-b)|^2, tau = time between mid points
  };
  struct Sums {
    Vec2T<T> d = Vec2T<T>::Zero();
    T length = T(0);
    double dt = 0.0, mid_t = 0.0;
    T dot = T(0), cross = T(0), weight = T(0), weight_tau = T(0);
  };
  void resum();

  CircleFitSettings settings_;
  std::size_t b_, w_;
  struct Stamped {
    Vec2T<T> p;
    double t;
  };
  Ring<Stamped> pos_;       // last b+1 positions
  Ring<Difference> diffs_;  // last max(w, b)+1 differences
  Ring<Pair> pairs_;        // last w pairs
  std::size_t pushed_ = 0, diffs_made_ = 0;
  std::size_t diffs_in_window_ = 0, pairs_in_window_ = 0;
  std::size_t since_resum_ = 0;
  Sums sums_;
};

extern template class CircleFit<double>;

// ---------------------------------------------------------------------------

template <typename T>
CircleFit<T>::CircleFit(const CircleFitSettings& settings)
    : settings_(settings),
      b_(static_cast<std::size_t>(settings.baseline < 1 ? 1 : settings.baseline)),
      w_(static_cast<std::size_t>(settings.window < 1 ? 1 : settings.window)),
      pos_(b_ + 1),
      diffs_(std::max(w_, b_) + 1),
      pairs_(w_) {}

template <typename T>
void CircleFit<T>::reset() {
  pushed_ = diffs_made_ = 0;
  diffs_in_window_ = pairs_in_window_ = since_resum_ = 0;
  sums_ = Sums{};
}

template <typename T>
void CircleFit<T>::push(double t, const Vec2T<T>& p) {
  using std::sqrt;
  pos_.push({p, t});
  ++pushed_;
  if (pushed_ <= b_) return;

  // The new difference, spanning the baseline.
  const Stamped& old = pos_.ago(b_);
  Difference nd;
  nd.d = p - old.p;
  nd.length = sqrt(nd.d.squaredNorm());
  nd.dt = t - old.t;
  nd.mid_t = 0.5 * (t + old.t);
  if (diffs_in_window_ == w_) {  // the difference leaving the window
    const Difference& gone = diffs_.ago(w_ - 1);
    sums_.d -= gone.d;
    sums_.length -= gone.length;
    sums_.dt -= gone.dt;
    sums_.mid_t -= gone.mid_t;
  } else {
    ++diffs_in_window_;
  }
  sums_.d += nd.d;
  sums_.length += nd.length;
  sums_.dt += nd.dt;
  sums_.mid_t += nd.mid_t;
  diffs_.push(nd);
  ++diffs_made_;

  // The new pair: this difference against the one a baseline before it.
  if (diffs_made_ > b_) {
    const Difference& prev = diffs_.ago(b_);
    Pair np;
    np.dot = prev.d.dot(nd.d);
    np.cross = prev.d.x() * nd.d.y() - prev.d.y() * nd.d.x();
    np.weight = prev.d.squaredNorm();
    np.weight_tau = np.weight * T(nd.mid_t - prev.mid_t);
    if (pairs_in_window_ == w_) {
      const Pair& gone = pairs_.ago(w_ - 1);
      sums_.dot -= gone.dot;
      sums_.cross -= gone.cross;
      sums_.weight -= gone.weight;
      sums_.weight_tau -= gone.weight_tau;
    } else {
      ++pairs_in_window_;
    }
    sums_.dot += np.dot;
    sums_.cross += np.cross;
    sums_.weight += np.weight;
    sums_.weight_tau += np.weight_tau;
    pairs_.push(np);
  }

  // Adding and removing drifts by rounding; summing afresh now and then
  // keeps it bounded at O(1) amortised cost.
  if (++since_resum_ >= std::max<std::size_t>(w_, 256)) resum();
}

template <typename T>
void CircleFit<T>::resum() {
  since_resum_ = 0;
  Sums s;
  for (std::size_t i = 0; i < diffs_in_window_; ++i) {
    const Difference& d = diffs_.ago(i);
    s.d += d.d;
    s.length += d.length;
    s.dt += d.dt;
    s.mid_t += d.mid_t;
  }
  for (std::size_t i = 0; i < pairs_in_window_; ++i) {
    const Pair& q = pairs_.ago(i);
    s.dot += q.dot;
    s.cross += q.cross;
    s.weight += q.weight;
    s.weight_tau += q.weight_tau;
  }
  sums_ = s;
}

template <typename T>
T CircleFit<T>::delta() const {
  using std::atan2;
  if (pairs_in_window_ == 0) return T(0);
  return atan2(sums_.cross, sums_.dot);
}

template <typename T>
void CircleFit<T>::input(MotionInput<T>& u) const {
  using std::abs;
  using std::atan2;
  using std::sqrt;
  u = MotionInput<T>{};
  if (diffs_in_window_ == 0) return;  // Still
  const Vec2T<T>& p = pos_.ago(0).p;
  const double t = pos_.ago(0).t;

  // The heading is the direction of a difference (or of the window's sum of
  // them) at its mid time; it is turned to now with the fitted turn rate.
  Vec2T<T> dir;
  double dir_t;
  if (settings_.heading == HeadingFrom::LastDifference) {
    const Difference& last = diffs_.ago(0);
    dir = last.d;
    dir_t = last.mid_t;
  } else {
    dir = sums_.d;
    dir_t = sums_.mid_t / static_cast<double>(diffs_in_window_);
  }
  const T dir_norm = sqrt(dir.squaredNorm());
  const T chord_speed = sums_.length / T(sums_.dt);
  if (!(dir_norm > T(0))) return;  // not moving: Still
  dir /= dir_norm;
  u.speed = chord_speed;
  u.heading = dir;
  u.kind = MotionKind::Straight;

  const std::size_t min_pairs =
      settings_.min_pairs > 0 ? static_cast<std::size_t>(settings_.min_pairs) : w_;
  if (pairs_in_window_ < std::min(min_pairs, w_) || !(sums_.weight > T(0))) return;

  // eq. 6 in closed form; rate from the weighted mean time between the
  // differences of a pair (item 6: time, not sample counts).
  const T delta = atan2(sums_.cross, sums_.dot);
  const T tau = sums_.weight_tau / sums_.weight;
  const T omega = delta / tau;
  u.turn_rate = omega;
  u.direction = delta < T(0) ? -1 : 1;
  u.heading = rotation(omega * T(t - dir_t)) * dir;
  // Straight at or below the threshold (also when it is 0 and omega is 0).
  if (!(abs(omega) > T(settings_.min_turn_rate))) return;

  // A difference is a chord of angle phi = omega * dt; the arc is longer by
  // (phi/2) / sin(phi/2). The centre lies a radius Va/|omega| to the side
  // the target turns to (eq. 8, with the tangent at p rather than the chord
  // ahead of it, which makes it exact on a circle).
  const T half_phi = T(0.5) * omega * T(sums_.dt / static_cast<double>(diffs_in_window_));
  T sin_half_phi, cos_half_phi;
  sin_cos(half_phi, sin_half_phi, cos_half_phi);
  u.speed = chord_speed * half_phi / sin_half_phi;
  const T signed_radius = u.speed / omega;  // |Va/w| = Va/|w|: one division for both
  u.radius = abs(signed_radius);
  u.centre = p + signed_radius * perp(u.heading);
  u.kind = MotionKind::Circle;
}

}  // namespace tsp
