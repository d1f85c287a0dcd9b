#pragma once
// One prediction as the pipeline hands it on and predictions.csv keeps it.

#include "core/types.hpp"

namespace tsp {

/// At time t, the position predicted for t + horizon.
struct Prediction {
  double t = 0, horizon = 0;  ///< [s]
  Vec2 x = Vec2::Zero();      ///< [m]
};

}  // namespace tsp
