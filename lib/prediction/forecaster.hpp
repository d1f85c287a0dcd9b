#pragma once
// The predictions of a run: the predictor chosen (`--predictor`), each of
// its predictions calibrated by its own record of errors (ledger.hpp), and
// for `auto` per horizon the predictions of paper, ct and lap weighted
// by their recent errors against the later measurements (1 / E[e^2]^2: the
// least by far takes nearly all the weight), the source of each row the one
// that weighed most.
//
//   Forecaster f({PredictorKind::Auto, settings}, {0.5, 1, 2, 3});
//   for (row : track) {
//     f.observe(sample, measurement_or_null);
//     if (is a prediction instant && f.ready()) f.forecast(t, rows);  // one per horizon
//   }
//   f.chosen(k, PredictorKind::Lap);   // how often auto took lap at horizons[k]

#include <array>
#include <memory>
#include <vector>

#include "prediction/ledger.hpp"
#include "prediction/replayed_predictor.hpp"
#include "prediction/track_predictor.hpp"

namespace tsp {

struct ForecastSettings {
  PredictorKind predictor = PredictorKind::Auto;
  PredictorSettings predictors;
  double calibration_memory = 200;  ///< scored predictions the ledger remembers, about
};

class Forecaster {
 public:
  Forecaster(const ForecastSettings& s, std::vector<double> horizons);

  /// The track's next row, and the measurement it used (nullptr: none) with
  /// its covariance R, the log's own (`own_noise`) or the filter's setting.
  void observe(const TrackSample& s, const Vec2* z, const Mat2& R, bool own_noise);
  /// Some predictor can predict from the latest row.
  bool ready() const;
  /// Appends a prediction from the latest row (time t) at every horizon
  /// some predictor reaches; returns how many.
  std::size_t forecast(double t, std::vector<Prediction>& out);

  /// The lap predictor this forecaster would run (nullptr: it has none),
  /// handed to the caller to run in its place, on a thread of its own; the
  /// forecaster then reads what it made through replay_lap(). Before the
  /// first row only.
  std::unique_ptr<TrackPredictor> detach_lap();
  /// What the detached lap predictor made from the row observe() is given
  /// next: ready() after it, and per horizon a prediction where ok[k].
  void replay_lap(bool ready, const ModelPrediction* predictions, const unsigned char* ok);

  /// Predictions made at horizons[k] by `source`.
  std::size_t made(std::size_t k, PredictorKind source) const {
    return made_[k][static_cast<std::size_t>(source)];
  }
  const std::vector<double>& horizons() const { return horizons_; }

 private:
  ForecastSettings s_;
  std::vector<double> horizons_;
  std::vector<std::unique_ptr<TrackPredictor>> members_;
  PredictionLedger ledger_;
  std::vector<std::array<std::size_t, 5>> made_;
  std::vector<ModelPrediction> candidates_;  // reused per horizon
  std::vector<double> weights_;              // auto's, per candidate
  std::vector<std::size_t> member_of_;       // per candidate
  std::vector<std::vector<double>> share_;   // per horizon and member: last weight share
  bool auto_ = false;
  ReplayedPredictor* replayed_ = nullptr;  // the lap member, once detached
  void combine(std::size_t k, double t, Prediction& out);
};

}  // namespace tsp
