#include "tuning/replay.hpp"

#include <algorithm>
#include <cmath>

#include "core/interpolation.hpp"

#include <limits>
#include <stdexcept>

namespace tsp::tuning {

MotionTrace record_motion(const PositionLog& log, const ResolvedSettings& rs) {
  if (rs.settings.fit_source != FitSource::Measurements)
    throw std::invalid_argument("record_motion: the fit must use measurements (fit-source)");
  MotionTrace trace;
  trace.speed_from_column = rs.speed_from_column;
  trace.status.reserve(log.rows.size());
  trace.model.reserve(log.rows.size());
  Tracker<double> tracker(rs, NoiseModel<double>::from(rs.settings));
  for (const Measurement& m : log.rows) {
    const TrackPoint<double>& p = tracker.step(m);
    // A numerical restart at the recording noise is one at that noise only.
    if (p.reset == ResetCause::Numerical)
      throw std::invalid_argument("record_motion: numerical restart at the starting noise");
    trace.status.push_back(p.status);
    trace.model.push_back(p.model);
    trace.updated += p.status == TrackStatus::Updated;
  }
  return trace;
}

PredictionTarget prediction_target(const PositionLog& log, const ResolvedSettings& rs,
                                   double horizon) {
  if (!log.has_truth()) throw std::invalid_argument("prediction_target: the log has no truth");
  PredictionTarget target;
  target.observer = rs.observer;
  target.horizon = horizon;
  const std::size_t n = log.rows.size();
  target.truth.assign(n, Vec2::Constant(std::numeric_limits<double>::quiet_NaN()));
  std::size_t at = 0;  // the row at or before t + horizon; only moves forward
  for (std::size_t i = 0; i < n; ++i)
    interpolate_forward(
        n, [&](std::size_t k) { return log.rows[k].t; },
        [&](std::size_t k) -> const Vec2& { return log.truth[k]; }, log.rows[i].t + horizon, at,
        target.truth[i]);
  return target;
}

std::size_t mark_outliers(const PositionLog& log, MotionTrace& trace,
                          const NoiseModel<double>& noise) {
  std::vector<double> nis;
  trace.outlier.clear();
  replay(log, trace, noise, false, nullptr, &nis);
  std::vector<double> finite;
  for (double x : nis)
    if (std::isfinite(x)) finite.push_back(x);
  if (finite.empty()) return 0;
  std::nth_element(finite.begin(), finite.begin() + finite.size() / 2, finite.end());
  const double median = finite[finite.size() / 2];
  const double limit = 13.8 * std::max(1.0, median / 1.386);
  trace.outlier.assign(nis.size(), 0);
  std::size_t marked = 0;
  for (std::size_t i = 0; i < nis.size(); ++i)
    if (std::isfinite(nis[i]) && nis[i] > limit) trace.outlier[i] = 1, ++marked;
  return marked;
}

}  // namespace tsp::tuning
