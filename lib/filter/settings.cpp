#include "filter/settings.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "core/error.hpp"
#include "core/printable.hpp"

namespace tsp {

const char* to_string(FilterModel m) {
  switch (m) {
    case FilterModel::Circle:
      return "circle";
    case FilterModel::Cv:
      return "cv";
    case FilterModel::Ctrv:
      return "ctrv";
    case FilterModel::Imm:
      return "imm";
  }
  return "?";
}

FilterModel parse_filter_model(const std::string& name) {
  for (FilterModel m : {FilterModel::Circle, FilterModel::Cv, FilterModel::Ctrv, FilterModel::Imm})
    if (name == to_string(m)) return m;
  throw ConfigError("model: expected circle, cv, ctrv or imm, got " + quoted_excerpt(name));
}

int SampleSpan::samples(double dt, int min) const {
  // Capped far below INT_MAX: resolve() keeps spans within the log anyway.
  const double n = std::min(seconds ? value / dt : value, 1e9);
  const long r = std::lround(n);
  return r < min ? min : static_cast<int>(r);
}

std::string SampleSpan::str() const {
  char buf[32];
  std::string s(buf, std::to_chars(buf, buf + sizeof buf, value).ptr);  // round-trips exactly
  return seconds ? s + 's' : s;
}

SampleSpan SampleSpan::parse(const std::string& text, const std::string& key) {
  SampleSpan span;
  std::string s = text;
  span.seconds = !s.empty() && s.back() == 's';
  if (span.seconds) s.pop_back();
  const char* end = s.data() + s.size();
  auto res = std::from_chars(s.data(), end, span.value);
  const bool whole = std::abs(span.value - std::round(span.value)) == 0.0;
  if (s.empty() || res.ec != std::errc() || res.ptr != end || !std::isfinite(span.value) ||
      !(span.value > 0) || (!span.seconds && !whole))
    throw ConfigError(key +
                      ": expected a whole number of samples (\"10\") or seconds (\"0.5s\"), got " +
                      quoted_excerpt(text));
  return span;
}

namespace {
bool positive_definite(const Mat2& M) {
  return M(0, 0) > 0 && M(1, 1) > 0 && M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0) > 0 &&
         M(0, 1) == M(1, 0) && M.allFinite();
}
bool positive_semidefinite(const Mat2& M) {
  return M(0, 0) >= 0 && M(1, 1) >= 0 && M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0) >= 0 &&
         M(0, 1) == M(1, 0) && M.allFinite();
}
}  // namespace

void FilterSettings::validate() const {
  if (!positive_semidefinite(Q))
    throw ConfigError("q_ee, q_en, q_nn: process noise must be symmetric positive semi-definite");
  if (!positive_definite(R))
    throw ConfigError("r_ee, r_en, r_nn: measurement noise must be symmetric positive definite");
  if (!P0.isZero() && !positive_definite(P0))
    throw ConfigError(
        "p0_ee, p0_en, p0_nn: initial covariance must be positive definite (or all 0)");
  if (!(q_accel >= 0) || !std::isfinite(q_accel))
    throw ConfigError("q-accel must be a finite number >= 0 m^2/s^3");
  if (!(q_turn >= 0) || !std::isfinite(q_turn))
    throw ConfigError("q-turn must be a finite number >= 0 rad^2/s^3");
  if (!(imm_stay > 0.5 && imm_stay < 1))
    throw ConfigError("imm-stay must be a probability between 0.5 and 1 (both excluded)");
  if (min_pairs < 0) throw ConfigError("min-pairs must be >= 0");
  if (!(min_turn_rate >= 0) || !std::isfinite(min_turn_rate))
    throw ConfigError("min-turn-rate must be a finite number >= 0 rad/s");
  if (!(max_gap > 0) || !std::isfinite(max_gap))
    throw ConfigError("max-gap must be a finite number of seconds > 0");
  gate.validate();
  if (!(max_gated > 0) || !std::isfinite(max_gated))
    throw ConfigError("max-gated must be a finite number of seconds > 0");
  if (horizons.empty()) throw ConfigError("horizons: give at least one prediction horizon");
  for (double h : horizons)
    if (!(h > 0) || !std::isfinite(h))
      throw ConfigError("horizons: each horizon must be a finite number of seconds > 0");
  if (predict_every < 1) throw ConfigError("predict-every must be >= 1");
  if (predictor != "paper" && predictor != "cv" && predictor != "ct" && predictor != "lap" &&
      predictor != "auto")
    throw ConfigError("predictor: expected paper, cv, ct, lap or auto, got " +
                      quoted_excerpt(predictor));
  if (!(lap_radius > 0) || !std::isfinite(lap_radius))
    throw ConfigError("lap-radius must be a finite number of metres > 0");
  if (lap_passages < 1) throw ConfigError("lap-passages must be >= 1");
  if (!(lap_memory > 0) || !std::isfinite(lap_memory))
    throw ConfigError("lap-memory must be a finite number of seconds > 0");
}

FilterSettings paper_settings() {
  FilterSettings s;
  s.baseline = {1, false};
  s.predictor_baseline = {1, false};
  s.heading = HeadingFrom::LastDifference;
  s.fit_source = FitSource::Measurements;
  s.predictor = "paper";
  return s;
}

}  // namespace tsp
