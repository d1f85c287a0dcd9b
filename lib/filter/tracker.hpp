#pragma once
// The filter run over a log: the EKF, the rotation fit feeding its input,
// gaps, gating and restarts (METHOD.md items 4, 7, 8).
//
//   Tracker<double> tracker(resolve(settings, log), NoiseModel<double>::from(settings));
//   for (const Measurement& m : log.rows) {
//     const TrackPoint<double>& p = tracker.step(m);   // one output row per log row
//   }

#include <cmath>
#include <cstdint>
#include <limits>

#include "core/measurement.hpp"
#include "filter/ekf.hpp"
#include "filter/settings.hpp"
#include "filter/track_status.hpp"
#include "models/circle_fit.hpp"

namespace tsp {

/// The noise the filter assumes; a separate type so tuning can make it Jets.
template <typename T>
struct NoiseModel {
  Mat2T<T> Q, R, P0;  ///< P0 zero: use the first fix's R
  static NoiseModel from(const FilterSettings& s) {
    return {s.Q.cast<T>(), s.R.cast<T>(), s.P0.cast<T>()};
  }
};

/// Settings resolved against a log: spans in samples, the speed source.
struct ResolvedSettings {
  FilterSettings settings;
  double median_dt = 0;        ///< [s] of the log's rows
  CircleFitSettings fit;       ///< for the filter's motion input
  CircleFitSettings observer;  ///< for the predictor
  bool speed_from_column = false;
};

/// Turns spans given in seconds into samples using the log's median row
/// interval, and checks that they make sense together; throws ConfigError.
ResolvedSettings resolve(const FilterSettings& s, const PositionLog& log);

/// One output row.
template <typename T>
struct TrackPoint {
  double t = 0;
  TrackStatus status = TrackStatus::Lost;
  ResetCause reset = ResetCause::None;
  Belief<T> belief;  ///< after this row (prior for Predicted/Gated)
  Vec2T<T> innovation = Vec2T<T>::Constant(T(std::numeric_limits<double>::quiet_NaN()));
  Mat2T<T> S = Mat2T<T>::Zero();  ///< innovation covariance
  T nis = T(std::numeric_limits<double>::quiet_NaN());
  MotionInput<T> model;  ///< the input fitted after this row
};

/// Counts over a run.
struct TrackStats {
  std::size_t rows = 0, updated = 0, predicted = 0, gated = 0, lost = 0;
  std::size_t resets_first = 0, resets_gap = 0, resets_gated = 0, resets_numerical = 0;
  std::size_t circle = 0, straight = 0, still = 0;  ///< model used per propagation
};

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
class Tracker {
 public:
  Tracker(const ResolvedSettings& rs, const NoiseModel<T>& noise);

  /// Processes the next row (time strictly increasing).
  const TrackPoint<T>& step(const Measurement& m);
  const TrackStats& stats() const { return stats_; }
  const TrackPoint<T>& last() const { return point_; }

 private:
  void restart(const Measurement& m, const Mat2T<T>& R, ResetCause cause);

  ResolvedSettings rs_;
  NoiseModel<T> noise_;
  CircleFit<T> fit_;
  TrackPoint<T> point_;
  bool tracking_ = false;    // there is an estimate
  bool started_ = false;     // there has been one
  double t_row_ = 0;         // time of the previous row
  double t_fix_ = 0;         // time of the last accepted measurement
  double gated_since_ = -1;  // time of the first of consecutive gated rows, <0: none
  double speed_ =
      std::numeric_limits<double>::quiet_NaN();  // last logged speed, up to the previous row
  TrackStats stats_;
};

extern template class Tracker<double>;

// ---------------------------------------------------------------------------

template <typename T>
Tracker<T>::Tracker(const ResolvedSettings& rs, const NoiseModel<T>& noise)
    : rs_(rs), noise_(noise), fit_(rs.fit) {}

template <typename T>
void Tracker<T>::restart(const Measurement& m, const Mat2T<T>& R, ResetCause cause) {
  tracking_ = started_ = true;
  fit_.reset();
  point_.belief = start_belief(Vec2T<T>(m.z.cast<T>()), R, noise_.P0);
  point_.status = TrackStatus::Reset;
  point_.reset = cause;
  t_fix_ = m.t;
  gated_since_ = -1;
  fit_.push(m.t, point_.belief.x);
  fit_.input(point_.model);
  switch (cause) {
    case ResetCause::FirstFix:
      ++stats_.resets_first;
      break;
    case ResetCause::Gap:
      ++stats_.resets_gap;
      break;
    case ResetCause::Gated:
      ++stats_.resets_gated;
      break;
    case ResetCause::Numerical:
      ++stats_.resets_numerical;
      break;
    case ResetCause::None:
      break;
  }
}

template <typename T>
const TrackPoint<T>& Tracker<T>::step(const Measurement& m) {
  ++stats_.rows;
  const Mat2T<T> R = m.has_noise ? Mat2T<T>(m.R.cast<T>()) : noise_.R;
  point_.innovation.setConstant(T(std::numeric_limits<double>::quiet_NaN()));
  point_.nis = T(std::numeric_limits<double>::quiet_NaN());
  point_.reset = ResetCause::None;
  const double t_prev = t_row_;
  point_.t = t_row_ = m.t;

  if (!tracking_ || m.t - t_fix_ > rs_.settings.max_gap) {
    if (!m.has_position) {  // nothing to estimate from
      tracking_ = false;
      point_.status = TrackStatus::Lost;
      point_.belief.x.setConstant(T(std::numeric_limits<double>::quiet_NaN()));
      ++stats_.lost;
      return point_;
    }
    restart(m, R, started_ ? ResetCause::Gap : ResetCause::FirstFix);
    if (std::isfinite(m.speed)) speed_ = m.speed;
    return point_;
  }

  // Propagate over the actual time since the previous row (item 6).
  const MotionInput<T> u = step_input(point_.model, rs_.speed_from_column, speed_, point_.belief.x);
  switch (u.kind) {
    case MotionKind::Circle:
      ++stats_.circle;
      break;
    case MotionKind::Straight:
      ++stats_.straight;
      break;
    case MotionKind::Still:
      ++stats_.still;
      break;
  }
  // Fitted from the measurement alone, and kept unless a gate can reject
  // it, the next input need not wait for the EKF: computed first, its chain
  // (atan2, sincos) runs beside the EKF's instead of after it. A restart
  // below resets the fit anyway.
  const bool fit_first = m.has_position && rs_.settings.fit_source == FitSource::Measurements &&
                         !(rs_.settings.gate > 0);
  if (fit_first) {
    fit_.push(m.t, Vec2T<T>(m.z.cast<T>()));
    fit_.input(point_.model);
  }
  if (std::isfinite(m.speed)) speed_ = m.speed;
  const Vec2T<T> z = m.z.cast<T>();
  const StepOutcome<T> o = ekf_step(point_.belief, u, T(m.t - t_prev), noise_.Q,
                                    m.has_position ? &z : nullptr, R, rs_.settings.gate);
  if (o.result == StepResult::Predicted) {
    point_.status = TrackStatus::Predicted;
    ++stats_.predicted;
    return point_;
  }
  if (o.result == StepResult::Failed) {
    restart(m, R, ResetCause::Numerical);
    return point_;
  }
  point_.innovation = o.innovation.v;
  point_.S = o.innovation.S;
  point_.nis = o.innovation.nis;
  if (o.result == StepResult::Gated) {
    if (gated_since_ < 0) gated_since_ = m.t;
    if (m.t - gated_since_ >= rs_.settings.max_gated) {
      restart(m, R, ResetCause::Gated);
      return point_;
    }
    point_.status = TrackStatus::Gated;
    ++stats_.gated;
    return point_;
  }
  gated_since_ = -1;
  point_.status = TrackStatus::Updated;
  ++stats_.updated;
  t_fix_ = m.t;
  if (!fit_first) {
    fit_.push(m.t, rs_.settings.fit_source == FitSource::Measurements ? Vec2T<T>(m.z.cast<T>())
                                                                      : point_.belief.x);
    fit_.input(point_.model);
  }
  return point_;
}

}  // namespace tsp
