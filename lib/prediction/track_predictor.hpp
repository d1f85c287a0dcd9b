#pragma once
// What every predictor of lib/prediction is: it sees the filtered track row
// by row, in time order, and predicts from the latest row, causally (a
// prediction at time t uses only rows up to t).
//
//   std::unique_ptr<TrackPredictor> p = make_predictor(PredictorKind::Lap, settings);
//   for (const TrackSample& s : track) {
//     p->observe(s);
//     ModelPrediction m;
//     if (p->ready() && p->predict(2.0, m)) ...                  // 2 s ahead
//   }
//
// The covariance a predictor gives is its model's; lib/prediction/ledger.hpp
// calibrates it against the errors the predictor has made so far.

#include <memory>

#include "core/types.hpp"
#include "filter/track_status.hpp"
#include "models/circle_fit.hpp"
#include "prediction/prediction.hpp"

namespace tsp {

/// One row of the filtered track as predictors see it.
struct TrackSample {
  double t = 0;
  TrackStatus status = TrackStatus::Lost;
  Vec2 x = Vec2::Zero();  ///< filtered position [m] (not for Lost)
  Mat2 P = Mat2::Zero();  ///< its covariance [m^2]
};

/// A predictor's own prediction, before calibration.
struct ModelPrediction {
  Vec2 x = Vec2::Zero();
  Mat2 P = Mat2::Zero();  ///< propagated through the predictor's model [m^2]
  PredictorKind source = PredictorKind::Paper;
  /// Unit direction of travel when the prediction is made: the frame
  /// (along, across) its errors are kept in for calibration.
  Vec2 heading = Vec2::UnitX();
};

class TrackPredictor {
 public:
  virtual ~TrackPredictor() = default;
  virtual PredictorKind kind() const = 0;
  /// The track's next row. A reset starts a new segment of the track.
  virtual void observe(const TrackSample& s) = 0;
  /// True when it can predict from the latest row (an updated or reset row
  /// with enough track before it).
  virtual bool ready() const = 0;
  /// The position `horizon` seconds after the latest row, when ready(); false
  /// when this predictor has nothing for that horizon (the lap predictor
  /// without a fallback, where no earlier lap reaches that far).
  virtual bool predict(double horizon, ModelPrediction& out) const = 0;
};

/// How the lap predictor finds and uses earlier laps (lap_predictor.hpp).
struct LapSettings {
  double radius = 2.0;        ///< [m] an earlier passage matches within this of the current point
  double heading_deg = 40.0;  ///< ... and with a heading within this [deg]
  double min_age = 3.0;       ///< [s] an earlier passage is at least this old ...
  double min_arc = 8.0;       ///< [m] ... and at least this far back along the track
  int passages = 4;           ///< earlier passages combined, the nearest and newest
  double memory = 3600.0;     ///< [s] of track kept to match against (bounded memory)
  double search_every = 0.5;  ///< [s] between searches of the index for passages
  double min_speed = 0.5;     ///< [m/s] slower than this no lap is matched (a target that stops)
  double offset_time = 1.0;   ///< [s] the current offset from a passage fades over this
};

/// What the predictors are told; FilterSettings resolves it against a log.
struct PredictorSettings {
  CircleFitSettings observer;  ///< the paper predictor's rotation fit (eq. 19), in samples
  double window = 2.0;         ///< [s] of filtered track the cv and ct fits span
  double baseline = 0.5;       ///< [s] over which a heading and a speed are measured
  Mat2 Q = Mat2::Identity();   ///< the filter's process noise PSD [m^2/s]: the models' own spread
  LapSettings lap;
};

/// A predictor of `kind` (not Auto: that is a choice among them, forecaster.hpp).
std::unique_ptr<TrackPredictor> make_predictor(PredictorKind kind, const PredictorSettings& s);

}  // namespace tsp
