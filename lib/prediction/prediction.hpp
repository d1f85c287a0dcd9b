#pragma once
// One prediction as the pipeline hands it on and predictions.csv keeps it,
// and the names of the predictors that make them.

#include <limits>
#include <optional>
#include <string_view>

#include "core/types.hpp"

namespace tsp {

/// The predictors of lib/prediction (README, "Prediction"), by their names
/// on the command line and in predictions.csv's source column.
enum class PredictorKind : unsigned char {
  Paper,             ///< "paper": the rotation of differences propagated (eq. 19-21)
  ConstantVelocity,  ///< "cv": a straight line at the fitted velocity
  ConstantTurn,      ///< "ct": constant speed and turn rate from the fitted kinematics
  Lap,               ///< "lap": along earlier laps of a repeated path
  Auto,              ///< "auto": per horizon, the one with the least recent error
};

const char* to_string(PredictorKind k);
std::optional<PredictorKind> parse_predictor(std::string_view name);

/// At time t, the position predicted for t + horizon, its covariance, and
/// the predictor that made it.
struct Prediction {
  double t = 0, horizon = 0;  ///< [s]
  Vec2 x = Vec2::Zero();      ///< [m]
  /// [m^2]; NaN when unknown (a predictions.csv from before covariances).
  Mat2 P = Mat2::Constant(std::numeric_limits<double>::quiet_NaN());
  PredictorKind source = PredictorKind::Paper;
};

}  // namespace tsp
