#include "filter/tracker.hpp"

#include <algorithm>
#include <string>

#include "core/error.hpp"

namespace tsp {

namespace {

double median_interval(const PositionLog& log) {
  if (log.rows.size() < 2) return 0.0;
  std::vector<double> dt(log.rows.size() - 1);
  for (std::size_t i = 1; i < log.rows.size(); ++i)
    dt[i - 1] = log.rows[i].t - log.rows[i - 1].t;
  auto mid = dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2);
  std::nth_element(dt.begin(), mid, dt.end());
  return *mid;
}

// A fit spanning `span` positions with differences `b` apart has span - 2b pairs.
CircleFitSettings fit_settings(const FilterSettings& s, const SampleSpan& span_s,
                               const SampleSpan& baseline_s, double dt, const char* span_key,
                               const char* baseline_key) {
  CircleFitSettings f;
  f.baseline = baseline_s.samples(dt);
  int span = span_s.samples(dt);
  // A span in seconds on a low-rate log (1 Hz GPS) is stretched to two pairs
  // rather than refused; a span in samples is taken as meant.
  if (span_s.seconds) span = std::max(span, 2 * f.baseline + 2);
  if (span < 2 * f.baseline + 1)
    throw ConfigError(std::string(span_key) + " (" + span_s.str() + " = " + std::to_string(span) +
                      " samples) must span at least 2 x " + baseline_key +
                      " + 1 = " + std::to_string(2 * f.baseline + 1) + " samples (" + baseline_key +
                      " " + baseline_s.str() + " = " + std::to_string(f.baseline) + " samples)");
  f.window = span - 2 * f.baseline;
  f.min_pairs = s.min_pairs;
  f.min_turn_rate = s.min_turn_rate;
  f.heading = s.heading;
  return f;
}

}  // namespace

ResolvedSettings resolve(const FilterSettings& s, const PositionLog& log) {
  s.validate();
  ResolvedSettings rs;
  rs.settings = s;
  rs.median_dt = median_interval(log);
  const double dt = rs.median_dt > 0 ? rs.median_dt : 1.0;
  rs.fit = fit_settings(s, s.fit_window, s.baseline, dt, "fit-window", "baseline");
  rs.observer = fit_settings(s, s.observation_window, s.predictor_baseline, dt,
                             "observation-window", "predictor-baseline");
  if (s.speed_source == SpeedSource::Column && !log.has_speed)
    throw ConfigError(log.path + ": speed-source is 'column' but the log has no speed column");
  rs.speed_from_column = s.speed_source == SpeedSource::Column ||
                         (s.speed_source == SpeedSource::Auto && log.has_speed);
  if (s.noise_from_log) {
    if (log.has_noise) {
      rs.noise_source = NoiseSource::Rows;
    } else {
      rs.noise = estimate_noise(log);
      rs.noise_source = rs.noise.ok ? NoiseSource::Estimated : NoiseSource::Default;
      if (rs.noise.ok) rs.settings.R = rs.noise.R;
    }
  }
  // Q after R: the match is of the filter with the R it will run with.
  if (s.process_noise_from_log) {
    rs.process_noise = match_process_noise(log, rs);
    rs.process_noise_source =
        rs.process_noise.ok ? ProcessNoiseSource::Matched : ProcessNoiseSource::Default;
    if (rs.process_noise.ok) apply_process_noise(rs.settings, rs.process_noise.q);
  }
  return rs;
}

const char* to_string(NoiseSource s) {
  switch (s) {
    case NoiseSource::Given:
      return "given";
    case NoiseSource::Estimated:
      return "estimated";
    case NoiseSource::Rows:
      return "rows";
    case NoiseSource::Default:
      return "default";
  }
  return "given";
}

const char* to_string(ProcessNoiseSource s) {
  switch (s) {
    case ProcessNoiseSource::Given:
      return "given";
    case ProcessNoiseSource::Matched:
      return "matched";
    case ProcessNoiseSource::Default:
      return "default";
  }
  return "given";
}

template class Tracker<double>;

}  // namespace tsp
