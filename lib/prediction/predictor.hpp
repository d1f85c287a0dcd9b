#pragma once
// The paper's predictor (eq. 19-21): an observation phase that fits the
// rotation of successive differences over a window of filtered states, and a
// prediction phase that propagates it forward. We propagate in closed form,
// in time: with speed Va, turn rate w and heading h at the latest state p,
//   p(H) = p + Va [ sin(wH)/w I + (1 - cos(wH))/w J ] h,
// which is eq. 19 (rotate the last difference by delta, add it) in the limit
// of small steps, without a fixed step size.

#include <cmath>
#include <vector>

#include "filter/track_status.hpp"
#include "models/circle_fit.hpp"
#include "models/motion_model.hpp"

namespace tsp {

/// Position after `horizon` seconds of constant speed and turn rate
/// (constant velocity when the rate is zero), from p with unit heading h.
template <typename T>
Vec2T<T> propagate_turn(const Vec2T<T>& p, const Vec2T<T>& h, const T& speed, const T& turn_rate,
                        const T& horizon) {
  using std::abs;
  using std::cos;
  using std::sin;
  const T a = turn_rate * horizon;
  T along, side;  // sin(a)/w and (1 - cos(a))/w
  if (abs(a) < T(1e-4)) {
    // Small-angle series, accurate to ~1e-17 relative at the switch.
    const T a2 = a * a;
    along = horizon * (T(1) - a2 / T(6));
    side = horizon * a * (T(0.5) - a2 / T(24));
  } else {
    along = sin(a) / turn_rate;
    side = (T(1) - cos(a)) / turn_rate;
  }
  return p + speed * (along * h + side * perp(h));
}

template <typename T>
class Predictor {
 public:
  explicit Predictor(const CircleFitSettings& observer) : fit_(observer) {}

  void reset() { fit_.reset(); }
  /// Observation phase: adds a filtered state.
  void observe(double t, const Vec2T<T>& x) {
    fit_.push(t, x);
    latest_ = x;
  }
  /// The fitted input at the latest state.
  MotionInput<T> input() const { return fit_.input(); }
  /// tsp-filter's use of the predictor along a track: a reset forgets the
  /// states before it; updated and reset states are observed, the others
  /// (predicted, gated, lost) are not. True when the fit can predict from
  /// here (an input other than Still), which is then in `u`.
  bool follow(TrackStatus status, double t, const Vec2T<T>& x, MotionInput<T>& u) {
    if (status == TrackStatus::Reset) reset();
    if (status != TrackStatus::Updated && status != TrackStatus::Reset) return false;
    observe(t, x);
    u = input();
    return u.kind != MotionKind::Still;  // Still: fewer than a baseline of states yet
  }
  /// Prediction phase: position `horizon` seconds after the latest state.
  Vec2T<T> predict(const MotionInput<T>& u, double horizon) const {
    if (u.kind == MotionKind::Still) return latest_;
    const T w = u.kind == MotionKind::Circle ? u.turn_rate : T(0);
    return propagate_turn(latest_, u.heading, u.speed, w, T(horizon));
  }

 private:
  CircleFit<T> fit_;
  Vec2T<T> latest_ = Vec2T<T>::Zero();
};

}  // namespace tsp
