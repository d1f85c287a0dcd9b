#include "pipeline/filter_run.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/batch_worker.hpp"
#include "core/interpolation.hpp"
#include "filter/model_bank.hpp"
#include "prediction/forecaster.hpp"

namespace tsp {

namespace {

void count_gaps(const PositionLog& log, double median_dt, FilterRun& run) {
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    if (!log.rows[i].has_position) ++run.gap_rows;
    if (i == 0) continue;
    const double dt = log.rows[i].t - log.rows[i - 1].t;
    if (dt > 1.5 * median_dt) ++run.time_gaps;
    if (dt > run.longest_gap) run.longest_gap = dt;
  }
}

// Truth at time t, linearly interpolated between the rows around it; `at`
// is a cursor that only moves forward (predictions come in time order).
bool truth_at(const PositionLog& log, double t, std::size_t& at, Vec2& out) {
  const bool inside = interpolate_forward(
      log.rows.size(), [&](std::size_t i) { return log.rows[i].t; },
      [&](std::size_t i) -> const Vec2& { return log.truth[i]; }, t, at, out);
  return inside && out.allFinite();
}

// The predictors' settings from the run's: spans in seconds, the fit resolved.
ForecastSettings forecast_settings(const ResolvedSettings& rs) {
  const FilterSettings& s = rs.settings;
  const double dt = rs.median_dt > 0 ? rs.median_dt : 1.0;
  const auto seconds = [&](const SampleSpan& span) {
    return span.seconds ? span.value : span.value * dt;
  };
  ForecastSettings f;
  f.predictor = *parse_predictor(s.predictor);  // validated by FilterSettings
  f.predictors.observer = rs.observer;
  f.predictors.window = seconds(s.observation_window);
  f.predictors.baseline = seconds(s.predictor_baseline);
  f.predictors.Q = s.Q;
  f.predictors.lap.radius = s.lap_radius;
  f.predictors.lap.passages = s.lap_passages;
  f.predictors.lap.memory = s.lap_memory;
  return f;
}

// A log this long runs on two threads (RunThreads::Auto): below it, a
// second thread costs more to start than it saves.
constexpr std::size_t kTwoThreadRows = 20000;
constexpr std::size_t kBatchRows = 4096;

// Rows of the track with what the lap predictor made from each: whether it
// was ready, and per horizon a prediction where ok.
struct LapBatch {
  std::size_t first = 0;  ///< the log row of points[0]
  std::vector<TrackPoint<double>> points;
  std::vector<unsigned char> ready;
  std::vector<ModelPrediction> predictions;  ///< horizons.size() per row
  std::vector<unsigned char> ok;             ///< the same
  void clear() {
    points.clear();
    ready.clear();
    predictions.clear();
    ok.clear();
  }
};

}  // namespace

FilterRun run_filter(const PositionLog& log, const FilterSettings& settings, RunRows* rows,
                     const Progress& progress, RunThreads threads) {
  FilterRun run;
  run.resolved = resolve(settings, log);
  const FilterSettings& s = run.resolved.settings;
  count_gaps(log, run.resolved.median_dt, run);

  Forecaster forecaster(forecast_settings(run.resolved), s.horizons);
  const std::size_t n = log.rows.size();

  run.has_truth = log.has_truth();
  double se_filtered = 0, se_raw = 0;
  const std::size_t nh = s.horizons.size();
  std::vector<double> se_predicted(nh, 0.0);
  std::vector<std::size_t> truth_cursor(nh, 0);
  run.truth.prediction_count.assign(nh, 0);
  std::size_t updates_seen = 0;
  std::vector<Prediction> predicted;
  // What a row of the track gives the outputs and the scores, whatever the model.
  const auto take = [&](std::size_t i, const TrackPoint<double>& p) {
    const Measurement& m = log.rows[i];
    if (rows) rows->track(p);

    // The measurement the row used (updated, reset), for the predictors'
    // record of their errors; then predictions at updated and reset rows.
    const bool fix = p.status == TrackStatus::Updated || p.status == TrackStatus::Reset;
    const Mat2 R = m.has_noise ? m.R : s.R;
    forecaster.observe({p.t, p.status, p.belief.x, p.belief.P}, fix ? &m.z : nullptr, R,
                       m.has_noise);
    if (fix && forecaster.ready() &&
        updates_seen++ % static_cast<std::size_t>(s.predict_every) == 0) {
      predicted.clear();
      forecaster.forecast(p.t, predicted);
      for (const Prediction& q : predicted) {
        const std::size_t k = static_cast<std::size_t>(
            std::find(s.horizons.begin(), s.horizons.end(), q.horizon) - s.horizons.begin());
        Vec2 truth;
        if (run.has_truth && truth_at(log, p.t + q.horizon, truth_cursor[k], truth)) {
          se_predicted[k] += (q.x - truth).squaredNorm();
          ++run.truth.prediction_count[k];
        }
        if (rows) rows->prediction(q);
        ++run.predictions;
      }
    }

    if (run.has_truth && log.truth[i].allFinite()) {
      if (p.status != TrackStatus::Lost) {
        se_filtered += (p.belief.x - log.truth[i]).squaredNorm();
        ++run.truth.filtered_count;
      }
      if (m.has_position) {
        se_raw += (m.z - log.truth[i]).squaredNorm();
        ++run.truth.raw_count;
      }
    }
  };
  const bool two =
      threads == RunThreads::Two || (threads == RunThreads::Auto && n >= kTwoThreadRows);
  std::unique_ptr<TrackPredictor> lap = two ? forecaster.detach_lap() : nullptr;
  if (!lap) {
    with_tracker(run.resolved, NoiseModel<double>::from(s), [&](auto& tracker) {
      for (std::size_t i = 0; i < n; ++i) {
        take(i, tracker.step(log.rows[i]));
        if (progress && (i & 0xFFFF) == 0) progress(i, n);
      }
      run.stats = tracker.stats();
    });
  } else {
    // The filter and the lap predictor here, a batch of rows ahead of the
    // rest (the other predictors, the scores, the rows handed on) on a
    // thread of its own: the lap predictor is half of the prediction work.
    BatchWorker<LapBatch> rest([&](const LapBatch& b) {
      for (std::size_t j = 0; j < b.points.size(); ++j) {
        forecaster.replay_lap(b.ready[j] != 0, &b.predictions[j * nh], &b.ok[j * nh]);
        take(b.first + j, b.points[j]);
      }
    });
    with_tracker(run.resolved, NoiseModel<double>::from(s), [&](auto& tracker) {
      for (std::size_t i = 0; i < n; ++i) {
        LapBatch& b = rest.filling();
        if (b.points.empty()) b.first = i;
        const TrackPoint<double>& p = b.points.emplace_back(tracker.step(log.rows[i]));
        lap->observe({p.t, p.status, p.belief.x, p.belief.P});
        // What the forecaster would ask of it at this row (at every fix: it
        // asks at every fix the other members are ready at, or a share).
        const bool ready = lap->ready();
        const bool fix = p.status == TrackStatus::Updated || p.status == TrackStatus::Reset;
        b.ready.push_back(ready);
        for (std::size_t k = 0; k < nh; ++k) {
          ModelPrediction& m = b.predictions.emplace_back();
          b.ok.push_back(fix && ready && lap->predict(s.horizons[k], m));
        }
        // Bounded by the predictions too: many horizons, many a row.
        if (b.points.size() >= kBatchRows || b.predictions.size() >= 4 * kBatchRows)
          rest.hand_over();
        if (progress && (i & 0xFFFF) == 0) progress(i, n);
      }
      run.stats = tracker.stats();
    });
    rest.finish();
  }
  if (progress) progress(n, n);
  if (run.truth.filtered_count)
    run.truth.filtered_rmse = std::sqrt(se_filtered / run.truth.filtered_count);
  if (run.truth.raw_count) run.truth.raw_rmse = std::sqrt(se_raw / run.truth.raw_count);
  for (std::size_t k = 0; k < nh; ++k) {
    const std::size_t c = run.truth.prediction_count[k];
    run.truth.prediction_rmse.push_back(c ? std::sqrt(se_predicted[k] / c) : 0.0);
  }
  for (std::size_t k = 0; k < nh; ++k) {
    run.predictions_by_source.emplace_back();
    for (std::size_t j = 0; j < 5; ++j)
      run.predictions_by_source[k][j] = forecaster.made(k, static_cast<PredictorKind>(j));
  }
  return run;
}

}  // namespace tsp
