#pragma once
// The filter run over a log: a state model's filter, and the policy every
// model shares: gaps (a row without a fix is predicted; after max-gap the
// track is lost and the next fix restarts it), gating (fixes the fence,
// speed or NIS gate rejects, gate.hpp; after max-gated of speed or NIS
// rejections in a row, a restart) and numerical trouble (a restart), with
// the status, reset cause, gate and counts of each row (METHOD.md items 7,
// 8).
//
//   Tracker<double> tracker(resolve(settings, log), NoiseModel<double>::from(settings));
//   for (const Measurement& m : log.rows) {
//     const TrackPoint<double>& p = tracker.step(m);   // one output row per log row
//   }
//
// The model is a template parameter: the paper's CircleModel (the default,
// circle_model.hpp), or one of the model bank (model_bank.hpp, which also
// picks one from the settings). A model M<T> has
//   static constexpr FilterModel kModel;
//   M(const ResolvedSettings&, const NoiseModel<T>&);
//   void start(const Measurement& m, const Mat2T<T>& R, TrackPoint<T>& p);
//       the state from the fix m of covariance R; writes p.belief, p.model
//   StepOutcome<T> step(const Measurement& m, const Mat2T<T>& R, double dt, double gate,
//                       TrackPoint<T>& p, TrackStats& stats);
//       propagates over dt; with m's position screens it against the NIS
//       threshold `gate` (0: none; ekf.hpp's screen) and applies it when
//       Updated; writes p (the propagated prior when Predicted, Gated or Failed)
//   void accepted(const Measurement& m, TrackPoint<T>& p);   // after Updated
//
// The fence and speed gates judge the fix before the model sees it: a fix
// they reject reaches the model as a row without one (no NIS), and a fix
// outside the fence never starts a track.

#include <cmath>
#include <limits>

#include "filter/circle_model.hpp"
#include "filter/gate.hpp"
#include "filter/track_point.hpp"

namespace tsp {

template <typename T, typename Model = CircleModel<T>>
class Tracker {
 public:
  Tracker(const ResolvedSettings& rs, const NoiseModel<T>& noise);

  /// Processes the next row (time strictly increasing).
  const TrackPoint<T>& step(const Measurement& m);
  const TrackStats& stats() const { return stats_; }
  const TrackPoint<T>& last() const { return point_; }
  const Model& model() const { return model_; }
  Model& model() { return model_; }  ///< to switch on its recording (smoother.hpp)

 private:
  void restart(const Measurement& m, const Mat2T<T>& R, ResetCause cause);
  // A fix the speed or NIS gate rejected: Gated, or after max-gated of them
  // in a row a restart from it.
  void rejected(const Measurement& m, const Mat2T<T>& R, GateKind by);

  double max_gap_, max_gated_;
  Mat2T<T> R_;  // for rows without their own noise
  Model model_;
  Gate gate_;
  Measurement blind_;  // a row whose fix a gate took away before the model
  TrackPoint<T> point_;
  bool tracking_ = false;    // there is an estimate
  bool started_ = false;     // there has been one
  double t_row_ = 0;         // time of the previous row
  double t_fix_ = 0;         // time of the last accepted measurement
  double gated_since_ = -1;  // time of the first of consecutive gated rows, <0: none
  TrackStats stats_;
};

extern template class Tracker<double>;

// ---------------------------------------------------------------------------

template <typename T, typename Model>
Tracker<T, Model>::Tracker(const ResolvedSettings& rs, const NoiseModel<T>& noise)
    : max_gap_(rs.settings.max_gap),
      max_gated_(rs.settings.max_gated),
      R_(noise.R),
      model_(rs, noise),
      gate_(rs.settings.gate) {
  point_.filter = Model::kModel;
}

template <typename T, typename Model>
void Tracker<T, Model>::restart(const Measurement& m, const Mat2T<T>& R, ResetCause cause) {
  tracking_ = started_ = true;
  model_.start(m, R, point_);
  point_.status = TrackStatus::Reset;
  point_.reset = cause;
  point_.gate = GateKind::None;  // the fix is taken
  gate_.accepted(m.t, value_of(point_.belief.x), value_of(point_.belief.P));
  t_fix_ = m.t;
  gated_since_ = -1;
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

template <typename T, typename Model>
void Tracker<T, Model>::rejected(const Measurement& m, const Mat2T<T>& R, GateKind by) {
  if (gated_since_ < 0) gated_since_ = m.t;
  if (m.t - gated_since_ >= max_gated_) {
    restart(m, R, ResetCause::Gated);
    return;
  }
  point_.status = TrackStatus::Gated;
  point_.gate = by;
  ++stats_.gated;
  ++(by == GateKind::Speed ? stats_.rejected_speed : stats_.rejected_nis);
}

template <typename T, typename Model>
const TrackPoint<T>& Tracker<T, Model>::step(const Measurement& m) {
  ++stats_.rows;
  const Mat2T<T> R = m.has_noise ? Mat2T<T>(m.R.cast<T>()) : R_;
  point_.innovation.setConstant(T(std::numeric_limits<double>::quiet_NaN()));
  point_.nis = T(std::numeric_limits<double>::quiet_NaN());
  point_.gate_ratio = T(std::numeric_limits<double>::quiet_NaN());
  point_.gate = GateKind::None;
  point_.reset = ResetCause::None;
  const double t_prev = t_row_;
  point_.t = t_row_ = m.t;

  // A fix outside the fence is no fix: it neither corrects nor starts a track.
  const Measurement* row = &m;
  if (m.has_position && gate_.outside_fence(m.z)) {
    blind_ = m;
    blind_.has_position = false;
    row = &blind_;
    point_.gate = GateKind::Fence;
    ++stats_.rejected_fence;
  }

  if (!tracking_ || m.t - t_fix_ > max_gap_) {
    if (!row->has_position) {  // nothing to estimate from
      tracking_ = false;
      point_.status = TrackStatus::Lost;
      point_.belief.x.setConstant(T(std::numeric_limits<double>::quiet_NaN()));
      ++stats_.lost;
      return point_;
    }
    restart(m, R, started_ ? ResetCause::Gap : ResetCause::FirstFix);
    return point_;
  }

  const bool too_fast = row->has_position && gate_.too_fast(m.z, value_of(R), m.t);
  if (too_fast) {
    blind_ = m;
    blind_.has_position = false;
    row = &blind_;
  }
  const double threshold = gate_.threshold();
  const StepOutcome<T> o = model_.step(*row, R, m.t - t_prev, threshold, point_, stats_);
  if (o.result == StepResult::Predicted) {
    if (too_fast) {
      rejected(m, R, GateKind::Speed);
    } else if (point_.gate == GateKind::Fence) {
      point_.status = TrackStatus::Gated;  // not toward max-gated: it never restarts there
      ++stats_.gated;
    } else {
      point_.status = TrackStatus::Predicted;
      ++stats_.predicted;
    }
    return point_;
  }
  if (o.result == StepResult::Failed) {
    restart(m, R, ResetCause::Numerical);
    return point_;
  }
  point_.innovation = o.innovation.v;
  point_.S = o.innovation.S;
  point_.nis = o.innovation.nis;
  if (threshold > 0) point_.gate_ratio = o.innovation.nis / T(threshold);
  gate_.observe(value_of(o.innovation.nis), o.result == StepResult::Gated);
  if (o.result == StepResult::Gated) {
    rejected(m, R, GateKind::Nis);
    return point_;
  }
  gated_since_ = -1;
  point_.status = TrackStatus::Updated;
  ++stats_.updated;
  t_fix_ = m.t;
  model_.accepted(m, point_);
  gate_.accepted(m.t, value_of(point_.belief.x), value_of(point_.belief.P));
  return point_;
}

}  // namespace tsp
