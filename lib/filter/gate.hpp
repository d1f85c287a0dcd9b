#pragma once
// The gates a fix passes before it corrects the track, as PX4's EKF2 keeps
// a test ratio per innovation and as CTU's MBZIRC tracker flew with a speed
// and a geofence check:
//   fence  the fix lies inside a rectangle of the plane (`geofence`);
//   speed  the fix is no farther from the last accepted state than the top
//          speed allows in the time since, plus what the noise allows
//          (`max-speed`);
//   nis    the innovation's NIS v^T S^-1 v is at most the chi-square(2)
//          quantile at the stated probability, -2 ln(1 - p)
//          (`gate-probability`), widened by the scale the recent NIS show.
//
//   Gate gate(settings.gating);
//   if (gate.outside_fence(z) || gate.too_fast(z, R, t)) ...;    // before the filter
//   screen(belief, z, R, gate.threshold());                       // ekf.hpp
//   gate.observe(nis);                                            // updated or gated
//   gate.accepted(t, x, P);                                       // after an update
//
// The widening. With S right, NIS ~ chi-square(2), whose median is 2 ln 2.
// A wrong R or Q scales the NIS: S too small by c makes NIS ~ c
// chi-square(2). The threshold is multiplied by lambda = max(1, median of
// the last `window` NIS / 2 ln 2), the rejected ones included, so that a
// filter told too small an R rejects about the stated share of fixes rather
// than most of them; an outlier now and then does not move a median. And by
// 1 + k after k rejections in a row: good fixes fail a right gate one at a
// time (two in a row at (1-p)^2), so a run of them says the filter is off
// (its motion model failing, S too small for a while), and the fixes are
// what brings it back; an outlier of NIS 100 times the threshold still
// waits for max-gated. Common mistake: leaving the rejected NIS out of the
// median; a gate too tight then only sees the NIS it let through and never
// widens.

#include <cstddef>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace tsp {

/// The value of a scalar without its derivatives (a ceres::Jet's `a`): the
/// gates decide on values, and tsp-tune, which runs on Jets, runs no gate.
inline double value_of(double x) {
  return x;
}
template <typename J>
double value_of(const J& x) {
  return x.a;
}
template <typename T>
Mat2 value_of(const Mat2T<T>& M) {
  Mat2 V;
  V << value_of(M(0, 0)), value_of(M(0, 1)), value_of(M(1, 0)), value_of(M(1, 1));
  return V;
}
template <typename T>
Vec2 value_of(const Vec2T<T>& v) {
  return {value_of(v.x()), value_of(v.y())};
}

/// A rectangle of the local ENU plane [m]: fixes outside it are rejected.
struct Geofence {
  Vec2 min = Vec2::Zero(), max = Vec2::Zero();  ///< [e_min, n_min], [e_max, n_max]
  bool on = false;
  /// On its edge is inside.
  bool contains(const Vec2& z) const {
    return z.x() >= min.x() && z.x() <= max.x() && z.y() >= min.y() && z.y() <= max.y();
  }
};

struct GateSettings {
  /// A fix whose innovation fits S passes the NIS gate with this
  /// probability; 0: no NIS gate. 0.9999 (README, "Gating"): with Q
  /// matched to the log, 0.999 rejected 4 good fixes of EuRoC's slow flight
  /// in its turns (0.677 of raw against 0.660 ungated; 0.9999: 0.664) and
  /// was the same elsewhere; 0.99 made circle_10hz 0.92 and the racing laps
  /// 0.85 with a fixed Q. 20 m outliers have NIS in the thousands.
  double probability = 0.9999;
  /// A fixed NIS threshold (the `gate` of configs before gate-probability):
  /// > 0 wins over `probability` and is not widened; 0: none.
  double nis = 0;
  /// NIS values (of updated and NIS-gated rows) whose median widens the
  /// NIS gate; 0: the quantile as it is (neither widening).
  int window = 50;
  double max_speed = 0;  ///< [m/s] the speed gate; 0: none
  Geofence fence;        ///< the fence gate; fence.on false: none

  /// No gate at all (what tsp-tune runs with).
  static GateSettings off();
  /// Any gate on: the run's decisions depend on the noise or the fence.
  bool any() const { return threshold() > 0 || max_speed > 0 || fence.on; }
  /// The NIS threshold before widening: `nis` when > 0, else the
  /// chi-square(2) quantile at `probability`, else 0 (no NIS gate).
  double threshold() const;
  /// Whether the threshold is widened (by the NIS's scale and a run of rejections).
  bool widens() const { return !(nis > 0) && probability > 0 && window > 0; }
  /// Throws ConfigError naming the first setting out of range.
  void validate() const;
};

/// The chi-square(2) quantile at probability p in [0, 1): -2 ln(1 - p).
double chi_square_2_quantile(double p);
/// The chi-square(2) median, 2 ln 2: what the gate's widening and the
/// process-noise match (process_noise.hpp) take the NIS's median to be.
inline constexpr double kChiSquare2Median = 1.3862943611198906;

/// The median of the last `capacity` values pushed (all of them before
/// that many came), exactly, of the values in single precision (a scale
/// needs no more, and floats count four to an instruction): a sorted copy
/// of the window, kept sorted by one insertion and one removal per value;
/// no allocation after the first.
class RunningMedian {
 public:
  explicit RunningMedian(std::size_t capacity);
  void push(double v);
  std::size_t size() const { return sorted_.size(); }
  /// The middle value, the mean of the two middle ones for an even count;
  /// NaN when empty.
  double median() const;

 private:
  std::vector<float> ring_, sorted_;
  std::size_t next_ = 0;  // ring_ slot the next value goes to
};

/// The gates' state over a run: the NIS scale's window and the last
/// accepted state the speed gate measures from. Kept across restarts: the
/// scale is a property of the noise, not of one track.
class Gate {
 public:
  explicit Gate(const GateSettings& s);

  /// The NIS threshold for the next fix (0: no NIS gate): the settings'
  /// threshold times scale() times 1 + the rejections in a row.
  double threshold() const { return threshold_; }
  /// lambda = max(1, median NIS / 2 ln 2) over the window, 1 when it does not widen.
  double scale() const { return scale_; }
  /// NIS rejections since the last fix taken.
  int rejections_in_a_row() const { return run_; }

  bool outside_fence(const Vec2& z) const { return fence_.on && !fence_.contains(z); }
  /// The speed gate: |z - x_a| > max_speed (t - t_a) + sqrt(gamma lambda_max(R + P_a)),
  /// with x_a, P_a the last accepted state at t_a and gamma the NIS
  /// threshold in use (the 99.9% quantile without a NIS gate). A fix no
  /// faster than max_speed is rejected with probability at most 1 - p:
  /// |e|^2 <= lambda_max e^T (R + P)^-1 e for its noise e.
  bool too_fast(const Vec2& z, const Mat2& R, double t) const;

  /// Enters a computed NIS into the scale's window, and whether the NIS
  /// gate rejected its fix.
  void observe(double nis, bool rejected);
  /// The state a track holds after an update or a restart at t.
  void accepted(double t, const Vec2& x, const Mat2& P);

 private:
  double base_, max_speed_;
  Geofence fence_;
  bool widens_;
  RunningMedian recent_;
  double threshold_, scale_ = 1;
  int run_ = 0;
  bool has_fix_ = false;
  double t_fix_ = 0;
  Vec2 x_fix_ = Vec2::Zero();
  Mat2 P_fix_ = Mat2::Zero();
};

}  // namespace tsp
