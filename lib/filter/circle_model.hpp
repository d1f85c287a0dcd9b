#pragma once
// The paper's state model for the Tracker (tracker.hpp): the EKF on
// x = [pe, pn] (eq. 11-18, ekf.hpp) whose motion input u = [Va, pe0, pn0]
// (eq. 3) comes from the sliding-window rotation fit of the measurements
// (eq. 4-8, models/circle_fit.hpp), with what METHOD.md adds: the speed
// from the log's column (item 5), the fit on measurements or filtered
// states (item 4), and the straight line near the centre.
//
//   Tracker<double> tracker(rs, noise);   // Tracker<double, CircleModel<double>>

#include <cmath>
#include <limits>

#include "filter/smoother.hpp"
#include "filter/track_point.hpp"

namespace tsp {

/// The input the EKF propagates with at a step: the fitted `u`, with the
/// logged speed when the run takes Va from the column, and the circle
/// replaced by the straight line near its centre, where the circle's rate
/// Va/rho grows without bound (the fit and the state disagree there).
template <typename T>
MotionInput<T> step_input(MotionInput<T> u, bool speed_from_column, double logged_speed,
                          const Vec2T<T>& x) {
  if (speed_from_column && std::isfinite(logged_speed) && u.kind != MotionKind::Still)
    u.speed = T(logged_speed);
  if (u.kind == MotionKind::Circle && (x - u.centre).squaredNorm() < T(0.25) * u.radius * u.radius)
    u.kind = MotionKind::Straight;  // closer than half the fitted radius
  return u;
}

template <typename T>
class CircleModel {
 public:
  static constexpr FilterModel kModel = FilterModel::Circle;

  CircleModel(const ResolvedSettings& rs, const NoiseModel<T>& noise)
      : Q_(noise.Q),
        P0_(noise.P0),
        fit_on_measurements_(rs.settings.fit_source == FitSource::Measurements),
        speed_from_column_(rs.speed_from_column),
        fit_(rs.fit) {}

  /// Starts from the fix m of covariance R: the belief, an empty fit.
  void start(const Measurement& m, const Mat2T<T>& R, TrackPoint<T>& p) {
    fit_.reset();
    p.belief = start_belief(Vec2T<T>(m.z.cast<T>()), R, P0_);
    fit_.push(m.t, p.belief.x);
    fit_.input(p.model);
    if (std::isfinite(m.speed)) speed_ = m.speed;
  }

  /// Propagates over dt with the fitted input; with m's position, the EKF's
  /// update unless its NIS exceeds `gate` (0: no gate; ekf_step).
  StepOutcome<T> step(const Measurement& m, const Mat2T<T>& R, double dt, double gate,
                      TrackPoint<T>& p, TrackStats& stats) {
    // Propagate over the actual time since the previous row (item 6).
    const MotionInput<T> u = step_input(p.model, speed_from_column_, speed_, p.belief.x);
    switch (u.kind) {
      case MotionKind::Circle:
        ++stats.circle;
        break;
      case MotionKind::Straight:
        ++stats.straight;
        break;
      case MotionKind::Still:
        ++stats.still;
        break;
    }
    // Fitted from the measurement alone, and kept unless a gate can reject
    // it, the next input need not wait for the EKF: computed first, its chain
    // (atan2, sincos) runs beside the EKF's instead of after it. A restart
    // resets the fit anyway.
    fit_first_ = m.has_position && fit_on_measurements_ && !(gate > 0);
    if (fit_first_) {
      fit_.push(m.t, Vec2T<T>(m.z.cast<T>()));
      fit_.input(p.model);
    }
    if (std::isfinite(m.speed)) speed_ = m.speed;
    const Vec2T<T> z = m.z.cast<T>();
    if (record_) record(p.belief, u, T(dt));
    return ekf_step(p.belief, u, T(dt), Q_, m.has_position ? &z : nullptr, R, gate);
  }

  /// For the smoother (smoother.hpp): each step's prior and its flow's
  /// transition matrix Phi (motion_model.hpp), the state the position.
  static constexpr int kStateSize = 2;
  void record_steps(bool on) { record_ = on; }
  const RecordedStep<T, 2>& recorded() const { return recorded_; }
  GaussianBelief<T, 2> state(const TrackPoint<T>& p) const { return {p.belief.x, p.belief.P}; }

  /// After an accepted update: the fit takes the row (unless it did before).
  void accepted(const Measurement& m, TrackPoint<T>& p) {
    if (fit_first_) return;
    fit_.push(m.t, fit_on_measurements_ ? Vec2T<T>(m.z.cast<T>()) : p.belief.x);
    fit_.input(p.model);
  }

 private:
  // The same propagation as ekf_step's, on a copy: the run's own numbers
  // are not touched.
  void record(const Belief<T>& b, const MotionInput<T>& u, const T& dt) {
    recorded_.F = flow(b.x, u, dt).Phi;
    Belief<T> prior = b;
    propagate(prior, u, dt, Q_);
    recorded_.x_prior = prior.x;
    recorded_.P_prior = prior.P;
  }

  Mat2T<T> Q_, P0_;
  bool fit_on_measurements_, speed_from_column_;
  bool fit_first_ = false;
  bool record_ = false;
  RecordedStep<T, 2> recorded_;
  CircleFit<T> fit_;
  double speed_ = std::numeric_limits<double>::quiet_NaN();  // last logged speed
};

}  // namespace tsp
