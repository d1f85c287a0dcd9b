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
//   the prediction, and turned back with the current one, so that an
//   error mostly along the track stays along it on every leg of an eight.
//
//   PredictionLedger ledger({0.5, 1, 2, 3});
//   ledger.record(PredictorKind::Lap, k, t, m);          // when predicting
//   ledger.measure(t_m, z, R);                            // at each measurement
//   const Mat2 P = ledger.calibrated(PredictorKind::Lap, k, m);
//
// Weights decay by 1 - 1/memory per scored prediction: the record reflects
// the last `memory` or so.

#include <array>
#include <cstddef>
#include <deque>
#include <vector>

#include "prediction/track_predictor.hpp"

namespace tsp {

class PredictionLedger {
 public:
  explicit PredictionLedger(std::vector<double> horizons, double memory = 200.0);

  /// The prediction `m` made at `t` for t + horizons[k].
  void record(PredictorKind source, std::size_t k, double t, const ModelPrediction& m);
  /// A measurement z of covariance R at t: scores the predictions whose time
  /// lies between the previous measurement and this one (the measurement
  /// interpolated there), when the two are at most `max_interval` apart.
  void measure(double t, const Vec2& z, const Mat2& R);

  /// Effective number of scored predictions of `source` at horizons[k].
  double weight(PredictorKind source, std::size_t k) const { return stats(source, k).w; }
  /// Their recent mean squared error against the measurements [m^2] (it
  /// includes the measurements' own noise, the same for every predictor).
  double mse(PredictorKind source, std::size_t k) const;
  /// The covariance of `m` (made by `source` at horizons[k]) calibrated.
  Mat2 calibrated(PredictorKind source, std::size_t k, const ModelPrediction& m) const;

  double max_interval = 1.0;  ///< [s] between two measurements to interpolate across
  double prior_weight = 10;   ///< the model covariance counts as this many scored errors

 private:
  static constexpr std::size_t kSources = 4;  // Paper, ConstantVelocity, ConstantTurn, Lap
  struct Pending {
    double t_target;
    Vec2 x, heading;
  };
  struct Stats {
    double w = 0, se = 0;   // weight, weighted sum of |e|^2
    Mat2 S = Mat2::Zero();  // weighted sum of e e^T in the frame of travel
    Mat2 R = Mat2::Zero();  // weighted sum of R in that frame
  };
  const Stats& stats(PredictorKind source, std::size_t k) const {
    return stats_[static_cast<std::size_t>(source)][k];
  }
  void score(Stats& st, const Pending& p, const Vec2& z, const Mat2& R);

  std::vector<double> horizons_;
  double decay_;
  std::array<std::vector<std::deque<Pending>>, kSources> pending_;
  std::array<std::vector<Stats>, kSources> stats_;
  bool have_last_ = false;
  double t_last_ = 0;
  Vec2 z_last_ = Vec2::Zero();
};

}  // namespace tsp
