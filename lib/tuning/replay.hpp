#pragma once
// A tracker run replayed for a new Q and R, fast enough to differentiate
// many times over (METHOD.md item 4).
//
// With the fit on measurements, what the Tracker decides at each row
// (reset, predict, update, gate) and the motion input it fits depend on the
// log, the fit settings and, through the gate only, the noise it was run at.
// So one Tracker<double> run at the starting noise records them (a
// MotionTrace), decisions and all, and replay() runs only the EKF (eq.
// 11-18) for any noise model, on double or ceres::Jet, without fitting the
// rotation again: the same numbers as Tracker<T> (tests/tuning), at 2/3 of
// its cost on Jet<double, 4> and under half on double (measured: 362 vs 544
// and 57 vs 131 ns per sample).
//
//   MotionTrace trace = record_motion(log, resolved);       // once per window/baseline
//   RunScores<Jet> s = replay(log, trace, noise);           // per solver evaluation
//   // s.nll = 1/2 sum over updated rows of (v' S^-1 v + log det S)
//
// The model bank (cv, ctrv, imm) has no fit: replay_model() runs its
// Tracker itself, on Jets.
//
// The gate's decisions are the start's, held fixed: the objective stays
// smooth in Q and R, and scores what tsp-filter runs (gate on by default).
// Without them the tune scored a filter that took the log's outliers: on
// data/eight_bernoulli that one ran 0.29 m against the gated 0.17 m, and the
// spans that suited it cost the gated run 7% held out.
//
// Common mistake: a trace recorded with fit-source "filtered" would not be
// valid for another Q and R (the fit would move with them);
// record_motion() refuses it.

#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "core/measurement.hpp"
#include "filter/ekf.hpp"
#include "filter/model_bank.hpp"
#include "filter/tracker.hpp"
#include "prediction/predictor.hpp"

namespace tsp::tuning {

/// What the Tracker did at each row of a log, for given fit settings.
struct MotionTrace {
  std::vector<TrackStatus> status;         ///< per row: Updated, Predicted, Reset or Lost
  std::vector<MotionInput<double>> model;  ///< per row: the fitted input after it
  bool speed_from_column = false;
  std::size_t updated = 0;  ///< rows with an innovation
  /// Per row, or empty: an update the likelihood leaves out (an outlier at
  /// the start, mark_outliers); the filter still takes it, as the run does.
  std::vector<char> outlier;
};

/// Runs Tracker<double> over `log` and records its decisions, the gate's
/// among them (Gated rows replay as predictions). Throws
/// std::invalid_argument for fit-source filtered (the fit would depend on
/// the noise).
MotionTrace record_motion(const PositionLog& log, const ResolvedSettings& rs);

/// What the predictor is scored against: the truth `horizon` seconds after
/// each row, linearly interpolated between the rows around that time (as
/// tsp-filter's summary does), NaN past the end of the log.
struct PredictionTarget {
  CircleFitSettings observer;  ///< the predictor's fit, resolved
  double horizon = 1.0;        ///< [s]
  std::vector<Vec2> truth;     ///< per row
};

/// Throws std::invalid_argument without truth columns.
PredictionTarget prediction_target(const PositionLog& log, const ResolvedSettings& rs,
                                   double horizon);

/// Sums over one replayed run.
template <typename T>
struct RunScores {
  T nll = T(0);                 ///< 1/2 sum (v' S^-1 v + log det S) over updated rows
  T squared_error = T(0);       ///< sum |x - truth|^2 over rows with an estimate and truth
  T prediction_error = T(0);    ///< sum |prediction - truth|^2 at the target's horizon
  std::size_t updated = 0;      ///< terms of nll
  std::size_t compared = 0;     ///< terms of squared_error
  std::size_t predictions = 0;  ///< terms of prediction_error
  std::size_t outliers = 0;     ///< updates left out of nll (MotionTrace::outlier)
  bool ok = true;               ///< false: S was not positive definite at some row
};

/// What the objectives add up at each row with an estimate: the predictor
/// (eq. 19-21) on the filtered states, as tsp-filter runs it, against the
/// target's truth, and the filtered position against the log's truth.
template <typename T>
class RowScorer {
 public:
  RowScorer(const PositionLog& data, bool truth, const PredictionTarget* prediction)
      : data_(data),
        truth_(truth && data.has_truth()),
        prediction_(prediction),
        predictor_(prediction ? prediction->observer : CircleFitSettings{}) {}

  /// Row i (not Lost) of status `status` with the filtered position x.
  void add(std::size_t i, TrackStatus status, const Vec2T<T>& x, RunScores<T>& out) {
    MotionInput<T> u;
    if (prediction_ && predictor_.follow(status, data_.rows[i].t, x, u) &&
        prediction_->truth[i].allFinite()) {
      const Vec2T<T> p = predictor_.predict(u, prediction_->horizon);
      out.prediction_error += (p - prediction_->truth[i].cast<T>()).squaredNorm();
      ++out.predictions;
    }
    if (truth_ && data_.truth[i].allFinite()) {
      out.squared_error += (x - data_.truth[i].cast<T>()).squaredNorm();
      ++out.compared;
    }
  }

 private:
  const PositionLog& data_;
  bool truth_;
  const PredictionTarget* prediction_;
  Predictor<T> predictor_;
};

/// The EKF over the log `data` with the decisions of `trace` and the noise `noise`.
/// `truth` adds the squared error against the log's truth columns;
/// `prediction` runs the predictor (eq. 19-21) on the filtered states, as
/// tsp-filter does, and adds its squared error at the target's horizon.
/// `nis`, for T = double: each row's NIS (NaN where it did not update).
template <typename T>
RunScores<T> replay(const PositionLog& data, const MotionTrace& trace, const NoiseModel<T>& noise,
                    bool truth = false, const PredictionTarget* prediction = nullptr,
                    std::vector<double>* nis = nullptr) {
  if (nis) nis->assign(data.rows.size(), std::numeric_limits<double>::quiet_NaN());
  RunScores<T> out;
  Belief<T> b;
  double t_prev = 0, speed = std::numeric_limits<double>::quiet_NaN();
  RowScorer<T> scorer(data, truth, prediction);
  for (std::size_t i = 0; i < data.rows.size(); ++i) {
    const Measurement& m = data.rows[i];
    const double dt = m.t - t_prev;
    t_prev = m.t;
    const TrackStatus status = trace.status[i];
    if (status == TrackStatus::Lost) continue;
    const Mat2T<T> R = m.has_noise ? Mat2T<T>(m.R.cast<T>()) : noise.R;
    if (status == TrackStatus::Reset) {
      b = start_belief(Vec2T<T>(m.z.cast<T>()), R, noise.P0);
    } else {
      // The Tracker's own step (ekf_step), with its decisions replayed: a
      // measurement exactly where the trace updated, none where it gated.
      const MotionInput<T> u =
          step_input(cast_input<T>(trace.model[i - 1]), trace.speed_from_column, speed, b.x);
      const Vec2T<T> z = m.z.cast<T>();
      const bool updated = status == TrackStatus::Updated;
      const StepOutcome<T> o = ekf_step(b, u, T(dt), noise.Q, updated ? &z : nullptr, R);
      if (o.result == StepResult::Failed) {
        out.ok = false;
        return out;
      }
      if (updated) {
        if constexpr (std::is_same_v<T, double>)
          if (nis) (*nis)[i] = o.innovation.nis;
        if (!trace.outlier.empty() && trace.outlier[i]) {
          ++out.outliers;
        } else {
          // The Gaussian log-likelihood of the innovation without its constant.
          out.nll += neg_log_likelihood(o.innovation);
          ++out.updated;
        }
      }
    }
    if (std::isfinite(m.speed)) speed = m.speed;
    scorer.add(i, status, b.x, out);
  }
  return out;
}

/// Marks in `trace` the updates whose NIS at `noise` (the start) is beyond
/// chi2(2)'s 99.9% point, 13.8, once the NIS are scaled so that their median
/// is chi2(2)'s, 1.386 (a start that is off by a factor does not make every
/// row an outlier). No Gaussian Q or R explains such a jump; left in the
/// likelihood, one 5 m outlier among 0.3 m noise drives Q up tenfold.
/// Returns how many it marked.
std::size_t mark_outliers(const PositionLog& log, MotionTrace& trace,
                          const NoiseModel<double>& noise);

/// A model of the bank (cv, ctrv, imm: `rs.settings.model`) over the log
/// `data` at the noise `noise`, by its own Tracker: no fit decides anything
/// there, and with no gate (`rs` has none) the run's resets, predictions and
/// losses depend on the log alone, so the Tracker on Jets is the replay.
/// nll is the model's own (the IMM's: of its mixture); a numerical restart
/// makes the run not ok, as a failed step does above.
template <typename T>
RunScores<T> replay_model(const PositionLog& data, const ResolvedSettings& rs,
                          const NoiseModel<T>& noise, bool truth = false,
                          const PredictionTarget* prediction = nullptr) {
  RunScores<T> out;
  RowScorer<T> scorer(data, truth, prediction);
  with_tracker(rs, noise, [&](auto& tracker) {
    using Model = std::decay_t<decltype(tracker.model())>;
    if constexpr (Model::kModel == FilterModel::Circle) {
      throw std::invalid_argument("replay_model: the circle model replays a MotionTrace");
    } else {
      for (std::size_t i = 0; i < data.rows.size(); ++i) {
        const TrackPoint<T>& p = tracker.step(data.rows[i]);
        if (p.reset == ResetCause::Numerical) {
          out.ok = false;
          return;
        }
        if (p.status == TrackStatus::Lost) continue;
        if (p.status == TrackStatus::Updated) {
          out.nll += tracker.model().nll();
          ++out.updated;
        }
        scorer.add(i, p.status, p.belief.x, out);
      }
    }
  });
  return out;
}

}  // namespace tsp::tuning
