#include "pipeline/filter_run.hpp"

#include <cmath>

#include "io/csv_writer.hpp"
#include "prediction/predictor.hpp"

namespace tsp {

const char* const kTrackColumns =
    "t,pe,pn,p_ee,p_en,p_nn,status,reset,innov_e,innov_n,nis,model,speed,heading_e,heading_n,"
    "turn_rate,centre_e,centre_n,radius";
const char* const kPredictionColumns = "t,horizon,pe,pn";

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void write_track_row(CsvWriter& w, const TrackPoint<double>& p) {
  const bool lost = p.status == TrackStatus::Lost;
  w.fixed(p.t, 6);
  w.fixed(p.belief.x.x(), 6);
  w.fixed(p.belief.x.y(), 6);
  w.exact(lost ? kNaN : p.belief.P(0, 0));
  w.exact(lost ? kNaN : p.belief.P(0, 1));
  w.exact(lost ? kNaN : p.belief.P(1, 1));
  w.text(to_string(p.status));
  w.text(to_string(p.reset));
  w.fixed(p.innovation.x(), 6);
  w.fixed(p.innovation.y(), 6);
  w.fixed(p.nis, 6);
  const MotionInput<double>& u = p.model;
  const bool moving = !lost && u.kind != MotionKind::Still;
  const bool circle = !lost && u.kind == MotionKind::Circle;
  w.text(lost ? "" : to_string(u.kind));
  w.fixed(moving ? u.speed : kNaN, 6);
  w.fixed(moving ? u.heading.x() : kNaN, 6);
  w.fixed(moving ? u.heading.y() : kNaN, 6);
  w.fixed(moving ? u.turn_rate : kNaN, 6);
  w.fixed(circle ? u.centre.x() : kNaN, 6);
  w.fixed(circle ? u.centre.y() : kNaN, 6);
  w.fixed(circle ? u.radius : kNaN, 6);
  w.end_row();
}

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
  const std::size_t n = log.rows.size();
  while (at + 1 < n && log.rows[at + 1].t < t)
    ++at;
  if (at + 1 >= n || log.rows[at].t > t) return false;
  const double t0 = log.rows[at].t, t1 = log.rows[at + 1].t;
  const double f = (t - t0) / (t1 - t0);
  out = (1 - f) * log.truth[at] + f * log.truth[at + 1];
  return out.allFinite();
}

}  // namespace

FilterRun run_filter(const PositionLog& log, const FilterSettings& settings) {
  std::string track, predictions;
  FilterRun run = run_filter(
      log, settings,
      {[&](std::string_view t) { track += t; }, [&](std::string_view p) { predictions += p; }, {}});
  run.track_csv = std::move(track);
  run.predictions_csv = std::move(predictions);
  return run;
}

FilterRun run_filter(const PositionLog& log, const FilterSettings& settings,
                     const RunSinks& sinks) {
  const auto& progress = sinks.progress;
  FilterRun run;
  run.resolved = resolve(settings, log);
  const FilterSettings& s = run.resolved.settings;
  count_gaps(log, run.resolved.median_dt, run);

  Tracker<double> tracker(run.resolved, NoiseModel<double>::from(s));
  Predictor<double> predictor(run.resolved.observer);
  const std::size_t n = log.rows.size();
  // Text leaves in chunks: holding a big run's ~350 MB whole cost more in
  // page faults than formatting it.
  constexpr std::size_t kChunk = 1 << 20;
  CsvWriter track(kChunk + 4096), predictions(kChunk + 4096);
  track.header(kTrackColumns);
  predictions.header(kPredictionColumns);

  run.has_truth = log.has_truth();
  double se_filtered = 0, se_raw = 0;
  const std::size_t nh = s.horizons.size();
  std::vector<double> se_predicted(nh, 0.0);
  std::vector<std::size_t> truth_cursor(nh, 0);
  run.truth.prediction_count.assign(nh, 0);
  std::size_t updates_seen = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Measurement& m = log.rows[i];
    const TrackPoint<double>& p = tracker.step(m);
    write_track_row(track, p);

    if (p.status == TrackStatus::Reset) predictor.reset();
    if (p.status == TrackStatus::Updated || p.status == TrackStatus::Reset) {
      predictor.observe(p.t, p.belief.x);
      const MotionInput<double> u = predictor.input();
      // Still: nothing fitted yet (fewer than a baseline of states).
      if (u.kind != MotionKind::Still &&
          updates_seen++ % static_cast<std::size_t>(s.predict_every) == 0) {
        for (std::size_t k = 0; k < nh; ++k) {
          const double h = s.horizons[k];
          const Vec2 x = predictor.predict(u, h);
          Vec2 truth;
          if (run.has_truth && truth_at(log, p.t + h, truth_cursor[k], truth)) {
            se_predicted[k] += (x - truth).squaredNorm();
            ++run.truth.prediction_count[k];
          }
          predictions.fixed(p.t, 6);
          predictions.exact(h);
          predictions.fixed(x.x(), 6);
          predictions.fixed(x.y(), 6);
          predictions.end_row();
          ++run.predictions;
        }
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
    if (track.size() > kChunk) {
      sinks.track(track.str());
      track.clear();
    }
    if (predictions.size() > kChunk) {
      sinks.predictions(predictions.str());
      predictions.clear();
    }
    if (progress && (i & 0xFFFF) == 0) progress(i, n);
  }
  if (progress) progress(n, n);
  if (run.truth.filtered_count)
    run.truth.filtered_rmse = std::sqrt(se_filtered / run.truth.filtered_count);
  if (run.truth.raw_count) run.truth.raw_rmse = std::sqrt(se_raw / run.truth.raw_count);
  for (std::size_t k = 0; k < nh; ++k) {
    const std::size_t c = run.truth.prediction_count[k];
    run.truth.prediction_rmse.push_back(c ? std::sqrt(se_predicted[k] / c) : 0.0);
  }
  run.stats = tracker.stats();
  sinks.track(track.str());
  sinks.predictions(predictions.str());
  return run;
}

}  // namespace tsp
