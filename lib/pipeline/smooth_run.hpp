#pragma once
// The smoothed track of a log (tsp-filter --smooth, smoothed.csv): the
// run's forward filter again, recording at each row what the RTS pass
// needs (filter/smoother.hpp), then that pass. The forward filter is the
// one run_filter runs, with the same settings, so its rows are track.csv's
// to the bit; a pass of its own (the tracker alone, a tenth of a run's
// time) leaves run_filter and its threads as they are.
//
//   const std::vector<SmoothedPoint> s = smooth_track(log, settings);  // one per log row
//
// The paper's circle model is smoothed on its position, cv and ctrv on
// their whole state (the position's marginal kept); imm is refused: the
// RTS pass of one Gaussian is not the IMM's smoother, whose modes need
// smoothing of their own.

#include <vector>

#include "core/measurement.hpp"
#include "core/types.hpp"
#include "filter/settings.hpp"
#include "filter/track_point.hpp"

namespace tsp {

/// One row of the smoothed track. A lost row has no estimate (NaN).
struct SmoothedPoint {
  double t = 0;
  Vec2 x = Vec2::Zero();  ///< smoothed position x_k|N [m]
  Mat2 P = Mat2::Zero();  ///< its covariance P_k|N [m^2]
  bool has_estimate() const { return x.allFinite(); }
};

/// Throws ConfigError when the settings' model has no smoother (imm), or
/// for settings that do not fit the log (as run_filter).
std::vector<SmoothedPoint> smooth_track(const PositionLog& log, const FilterSettings& settings);
/// The same with settings already resolved against `log` (a run's own,
/// FilterRun::resolved: R and Q estimated once, not again).
std::vector<SmoothedPoint> smooth_track(const PositionLog& log, const ResolvedSettings& rs);

/// The 2-D RMSE [m] of the rows with an estimate against the log's truth
/// columns, where both are; NaN without any.
double smoothed_rmse(const PositionLog& log, const std::vector<SmoothedPoint>& smoothed);

/// Throws ConfigError, saying what to do, when `model` cannot be smoothed.
void check_smoothable(FilterModel model);

}  // namespace tsp
