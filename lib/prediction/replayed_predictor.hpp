#pragma once
// A member of the forecaster whose predictions were made elsewhere, row by
// row. The lap predictor is the costliest by far (a 1 M row log: half of
// all prediction work); the pipeline runs it beside the filter on a thread
// of its own, a batch of rows ahead, and the forecaster reads back what it
// made at each row as if it had asked it then. The predictor is the same
// object the forecaster would have run, so the predictions are the same to
// the bit (tests/pipeline: a run on one thread and on two).
//
//   ReplayedPredictor lap(PredictorKind::Lap, horizons);
//   lap.replay(ready, predictions, ok);   // what it made from this row, per horizon
//   forecaster ... lap.predict(h, m);     // the one for horizon h, if ok

#include <algorithm>
#include <cstddef>
#include <vector>

#include "prediction/track_predictor.hpp"

namespace tsp {

class ReplayedPredictor : public TrackPredictor {
 public:
  ReplayedPredictor(PredictorKind kind, std::vector<double> horizons)
      : kind_(kind), horizons_(std::move(horizons)) {}

  /// What the predictor made from the next row: whether it was ready, and
  /// per horizon (as given) a prediction where `ok[k]`. The arrays stay
  /// valid until the next call.
  void replay(bool ready, const ModelPrediction* predictions, const unsigned char* ok) {
    ready_ = ready;
    predictions_ = predictions;
    ok_ = ok;
  }

  PredictorKind kind() const override { return kind_; }
  void observe(const TrackSample&) override {}  // it saw the row where it ran
  bool ready() const override { return ready_; }
  bool predict(double horizon, ModelPrediction& out) const override {
    const auto k = static_cast<std::size_t>(std::find(horizons_.begin(), horizons_.end(), horizon) -
                                            horizons_.begin());
    if (!ready_ || k == horizons_.size() || !ok_[k]) return false;
    out = predictions_[k];
    return true;
  }

 private:
  PredictorKind kind_;
  std::vector<double> horizons_;
  bool ready_ = false;
  const ModelPrediction* predictions_ = nullptr;
  const unsigned char* ok_ = nullptr;
};

}  // namespace tsp
