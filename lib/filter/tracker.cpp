#include "filter/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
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

// Samples in `span` at `dt`, as a double: a span in seconds over a tiny
// interval is a huge count, not an overflow.
double samples_in(const SampleSpan& span, double dt) {
  return span.seconds ? span.value / dt : span.value;
}

// A fit spanning `span` positions with differences `b` apart has span - 2b
// pairs. Spans longer than the log (`rows` rows) are taken over the whole
// log, baseline scaled alike, and said in `warnings`: memory is bounded by
// the log, not by a setting (1 ns steps made 2 s two billion samples).
CircleFitSettings fit_settings(const FilterSettings& s, const SampleSpan& span_s,
                               const SampleSpan& baseline_s, double dt, std::size_t rows,
                               const char* span_key, const char* baseline_key,
                               std::vector<std::string>& warnings) {
  CircleFitSettings f;
  const double wanted = samples_in(span_s, dt);
  const double longest = static_cast<double>(std::max<std::size_t>(rows, 4));
  if (wanted > longest) {
    const double scale = longest / wanted;
    const SampleSpan span{longest, false};
    const SampleSpan baseline{
        std::max(1.0, std::round(samples_in(baseline_s, dt) * (baseline_s.seconds ? scale : 1))),
        false};
    char what[256];
    std::snprintf(what, sizeof what,
                  "%s %s is %.3g samples at the log's median interval %.3g s, more than its %zu "
                  "rows: taken as the whole log (%s %d samples)%s",
                  span_key, span_s.str().c_str(), wanted, dt, rows, baseline_key,
                  baseline.samples(dt),
                  span_s.seconds && dt < 1e-6 ? "; are the times in seconds?" : "");
    warnings.emplace_back(what);
    return fit_settings(s, span, baseline, dt, rows, span_key, baseline_key, warnings);
  }
  // A baseline longer than half the log would stretch the span past it
  // (below): taken as the widest the log allows, so that memory stays the log's.
  const double widest = std::floor((longest - 2) / 2);
  if (samples_in(baseline_s, dt) > widest) {
    const SampleSpan baseline{widest, false};
    char what[256];
    std::snprintf(what, sizeof what,
                  "%s %s is %.3g samples at the log's median interval %.3g s, more than half its "
                  "%zu rows: taken as %d samples",
                  baseline_key, baseline_s.str().c_str(), samples_in(baseline_s, dt), dt, rows,
                  baseline.samples(dt));
    warnings.emplace_back(what);
    return fit_settings(s, span_s, baseline, dt, rows, span_key, baseline_key, warnings);
  }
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
  const std::size_t rows = log.rows.size();
  rs.fit =
      fit_settings(s, s.fit_window, s.baseline, dt, rows, "fit-window", "baseline", rs.warnings);
  rs.observer = fit_settings(s, s.observation_window, s.predictor_baseline, dt, rows,
                             "observation-window", "predictor-baseline", rs.warnings);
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
