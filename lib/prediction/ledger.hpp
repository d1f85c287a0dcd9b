#pragma once
// Each predictor's own record of its errors, per horizon, scored against the
// measurements that arrive later: never against truth, never against the
// future (a prediction for t + H is scored once a measurement at or after
// t + H is in). It serves two ends:
// - choosing (auto): the recent mean squared error of each predictor;
// - calibrating: the covariance a predictor gives is its model's, blended
//   with the covariance of its recent errors, e e^T less the measurement
//   noise R that the measurement adds to them (E[e e^T] = Sigma + R). The
//   errors are kept along and across the direction of travel at the time of
//   the prediction and whitened by the model's covariance there: what the
//   record learns is how far the model is off, which is applied to the
//   model's covariance of each new prediction. An error mostly along the
//   track stays along it on every leg of an eight, and a model that knows
//   where it is unsure (the lap predictor's phase, a turn) keeps that.
//
// What a prediction is scored against: the measurements smoothed about its
// time (a centred quadratic over a second of them, once they are in), whose
// noise is a tenth of one measurement's.
//
//   PredictionLedger ledger({0.5, 1, 2, 3});
//   ledger.record(PredictorKind::Lap, k, t, m);          // when predicting
//   ledger.measure(t_m, z, R);                            // at each measurement
//   const Mat2 P = ledger.calibrated(PredictorKind::Lap, k, m);
//
// - covering: the calibrated covariance is then scaled by a factor that
//   keeps 95% of the errors (against the measurements, with R added) inside
//   its 95% ellipse, tracked online: each error outside raises it, each
//   inside lowers it a little, so that the errors outside settle at 5%.
//   Errors are not Gaussian (large in the turns of an eight, small on its
//   legs), and a covariance matched in the mean would cover less.
//
// Weights decay by 1 - 1/memory per scored prediction: the record reflects
// the last `memory` or so.

#include <array>
#include <cstddef>
#include <deque>
#include <vector>

#include "filter/measurement_noise.hpp"
#include "models/ring.hpp"
#include "prediction/centered_fit.hpp"
#include "prediction/track_predictor.hpp"

namespace tsp {

class PredictionLedger {
 public:
  explicit PredictionLedger(std::vector<double> horizons, double memory = 200.0);

  /// The prediction `m` made at `t` for t + horizons[k], with the
  /// covariance it was given (calibrated()); `calibrate` false keeps only
  /// its squared error (what auto weighs a member by). Predictions closer
  /// than `min_spacing` to the last one recorded are not: neighbours' errors
  /// are nearly the same, and scoring every row of a 100 Hz log would cost
  /// more than predicting. Returns whether it was recorded.
  bool record(PredictorKind source, std::size_t k, double t, const ModelPrediction& m,
              const Mat2& P, bool calibrate = true);
  /// A measurement z at t: scores the predictions whose time the smoothed
  /// reference has reached (interpolated there, between two reference
  /// points at most `max_interval` apart). Its covariance is
  /// R when the log gave it (`own_noise`); else the noise the measurements
  /// show (RunningNoise), once there are enough of them, and R till then:
  /// the filter's R is a setting, and a wrong one would skew every
  /// calibrated covariance by the measurement's share it takes away.
  void measure(double t, const Vec2& z, const Mat2& R, bool own_noise = false);

  /// Whether a prediction of `source` at horizons[k] made at t would be recorded.
  bool due(PredictorKind source, std::size_t k, double t) const {
    return t >= stats(source, k).t_recorded + min_spacing;
  }
  /// Effective number of scored predictions of `source` at horizons[k].
  double weight(PredictorKind source, std::size_t k) const { return stats(source, k).w; }
  /// Their recent mean squared error against the measurements [m^2] (it
  /// includes the measurements' own noise, the same for every predictor).
  double mse(PredictorKind source, std::size_t k) const;
  /// The covariance of `m` (made by `source` at horizons[k]) calibrated.
  Mat2 calibrated(PredictorKind source, std::size_t k, const ModelPrediction& m) const;
  /// The squared error `m` may be expected to have against a measurement:
  /// the record's mean, blended with the model's own (trace P + trace R)
  /// as calibrated() blends covariances, so that a new predictor has one.
  double expected_mse(PredictorKind source, std::size_t k, const ModelPrediction& m) const;

  double max_interval = 1.0;    ///< [s] between two measurements to interpolate across
  double prior_weight = 10;     ///< the model covariance counts as this many scored errors
  double coverage_rate = 0.05;  ///< step of the coverage factor's log per scored error
  double min_spacing = 0.1;     ///< [s] between predictions recorded, per source and horizon

 private:
  static constexpr std::size_t kSources = 5;  // every PredictorKind, Auto's combination too
  struct Pending {
    double t_target;
    Vec2 x, heading;
    Mat2 P;      // the covariance it was given
    Mat2 model;  // its model's
    bool calibrate;
  };
  struct Stats {
    double w = 0, se = 0;   // weight, weighted sum of |e|^2
    Mat2 S = Mat2::Zero();  // weighted sum of e e^T, e whitened by the model in the frame of travel
    Mat2 R = Mat2::Zero();  // weighted sum of R whitened alike
    double log_cover = 0;   // log of the coverage factor
    double t_recorded = -1e300;  // of the last prediction recorded
  };
  const Stats& stats(PredictorKind source, std::size_t k) const {
    return stats_[static_cast<std::size_t>(source)][k];
  }
  void score(Stats& st, const Pending& p, const Vec2& z, const Mat2& R);

  std::vector<double> horizons_;
  double decay_;
  std::array<std::vector<std::deque<Pending>>, kSources> pending_;
  std::array<std::vector<Stats>, kSources> stats_;
  struct Raw {
    double t;
    Vec2 z;
    Mat2 R;
  };
  struct Ref {
    double t;
    Vec2 z;  // the measurements smoothed about t
    Mat2 R;  // its covariance
  };
  IndexedRing<Raw> raw_;         // the last measurements, by global index
  std::size_t next_smooth_ = 0;  // the next to smooth
  QuadraticSums ref_sums_;       // over raw_ [ref_lo_, ref_end_)
  std::size_t ref_lo_ = 0, ref_end_ = 0, ref_steps_ = 0;
  IndexedRing<Ref> reference_;  // by global index
  double trace_R_ = 0;          // of the latest measurement
  RunningNoise noise_;
};

}  // namespace tsp
