#include "pipeline/smooth_run.hpp"

#include <cmath>
#include <limits>
#include <type_traits>

#include "core/error.hpp"
#include "filter/model_bank.hpp"
#include "filter/smoother.hpp"

namespace tsp {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The forward run with its model recording, one SmootherRow per log row.
template <typename Tracker>
std::vector<SmoothedPoint> smooth_with(Tracker& tracker, const PositionLog& log) {
  constexpr int N = std::remove_cvref_t<decltype(tracker.model())>::kStateSize;
  tracker.model().record_steps(true);
  std::vector<SmootherRow<N>> rows(log.rows.size());
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    const TrackPoint<double>& p = tracker.step(log.rows[i]);
    SmootherRow<N>& row = rows[i];
    if (p.status == TrackStatus::Lost) continue;  // SmootherLink::None
    const auto state = tracker.model().state(p);
    row.x = state.x;
    row.P = state.P;
    if (p.status == TrackStatus::Reset) {
      row.link = SmootherLink::Start;
      continue;
    }
    const RecordedStep<double, N>& step = tracker.model().recorded();
    row.link = SmootherLink::Chain;
    row.x_prior = step.x_prior;
    row.P_prior = step.P_prior;
    row.F = step.F;
  }
  rts_smooth(rows);
  std::vector<SmoothedPoint> out(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    out[i].t = log.rows[i].t;
    if (rows[i].link == SmootherLink::None) {
      out[i].x.setConstant(kNaN);
      out[i].P.setConstant(kNaN);
      continue;
    }
    out[i].x = rows[i].x.template head<2>();
    out[i].P = rows[i].P.template topLeftCorner<2, 2>();
  }
  return out;
}

}  // namespace

double smoothed_rmse(const PositionLog& log, const std::vector<SmoothedPoint>& smoothed) {
  double se = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < smoothed.size() && log.has_truth(); ++i)
    if (smoothed[i].has_estimate() && log.truth[i].allFinite()) {
      se += (smoothed[i].x - log.truth[i]).squaredNorm();
      ++n;
    }
  return n ? std::sqrt(se / static_cast<double>(n)) : kNaN;
}

void check_smoothable(FilterModel model) {
  if (model == FilterModel::Imm)
    throw ConfigError(
        "--smooth does not work with --model imm (its modes need an IMM smoother, which tsp "
        "does not have): leave out --smooth, or use --model circle, cv or ctrv");
}

std::vector<SmoothedPoint> smooth_track(const PositionLog& log, const FilterSettings& settings) {
  check_smoothable(settings.model);
  return smooth_track(log, resolve(settings, log));
}

std::vector<SmoothedPoint> smooth_track(const PositionLog& log, const ResolvedSettings& rs) {
  check_smoothable(rs.settings.model);
  const NoiseModel<double> noise = NoiseModel<double>::from(rs.settings);
  switch (rs.settings.model) {
    case FilterModel::Cv: {
      Tracker<double, CvModel<double>> tracker(rs, noise);
      return smooth_with(tracker, log);
    }
    case FilterModel::Ctrv: {
      Tracker<double, CtrvModel<double>> tracker(rs, noise);
      return smooth_with(tracker, log);
    }
    case FilterModel::Circle:
    case FilterModel::Imm:
      break;
  }
  Tracker<double> tracker(rs, noise);
  return smooth_with(tracker, log);
}

}  // namespace tsp
