#include "filter_options.hpp"

#include <charconv>
#include <cstdlib>

#include "core/error.hpp"

namespace tsp::cli {

namespace {
const char* kNoise = "Noise (what tsp-tune estimates)";
const char* kFit = "Motion fit (eq. 4-8)";
const char* kPredict = "Prediction (eq. 19-21)";
const char* kRobust = "Gaps, gating and restarts";
const char* kColumns = "Log columns";

std::string fit_source_name(FitSource f) {
  return f == FitSource::Measurements ? "measurements" : "filtered";
}
std::string speed_source_name(SpeedSource s) {
  return s == SpeedSource::Auto ? "auto" : s == SpeedSource::Fit ? "fit" : "column";
}
std::string heading_name(HeadingFrom h) {
  return h == HeadingFrom::Window ? "window" : "last-difference";
}
// Shortest text that reads back to the same double: config.toml must
// repeat a run exactly, and CLI11 captures defaults at 6 digits.
std::string exact(double v) {
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

std::string horizons_text(const std::vector<double>& hs) {
  std::string t = "[";
  for (std::size_t i = 0; i < hs.size(); ++i)
    t += (i ? "," : "") + exact(hs[i]);
  return t + "]";
}

// A TOML value: numbers, booleans and arrays as they are, text quoted.
std::string toml_value(const std::string& v) {
  if (v == "true" || v == "false" || v.front() == '[') return v;
  char* end = nullptr;
  std::strtod(v.c_str(), &end);
  if (end == v.c_str() + v.size()) return v;
  std::string q = "\"";
  for (char c : v) {
    if (c == '"' || c == '\\') q.push_back('\\');
    q.push_back(c);
  }
  return q + "\"";
}

}  // namespace

FilterOptions::FilterOptions(CLI::App& app, const FilterSettings& initial, const ColumnMap& columns)
    : app_(app), s_(initial), columns_(columns) {
  fit_window_ = s_.fit_window.str();
  baseline_ = s_.baseline.str();
  observation_window_ = s_.observation_window.str();
  predictor_baseline_ = s_.predictor_baseline.str();
  fit_source_ = fit_source_name(s_.fit_source);
  speed_source_ = speed_source_name(s_.speed_source);
  heading_ = heading_name(s_.heading);
  q_ee_ = s_.Q(0, 0), q_en_ = s_.Q(0, 1), q_nn_ = s_.Q(1, 1);
  r_ee_ = s_.R(0, 0), r_en_ = s_.R(0, 1), r_nn_ = s_.R(1, 1);
  p0_ee_ = s_.P0(0, 0), p0_en_ = s_.P0(0, 1), p0_nn_ = s_.P0(1, 1);
  app.option_defaults()->always_capture_default();

  auto noise = [&](const char* name, double& v, const char* what) {
    app.add_option(name, v, what)->group(kNoise)->default_str(exact(v));
  };
  noise("--q-ee", q_ee_, "process noise PSD, east [m^2/s]");
  noise("--q-en", q_en_, "process noise PSD, east-north [m^2/s]");
  noise("--q-nn", q_nn_, "process noise PSD, north [m^2/s]");
  noise("--r-ee", r_ee_, "measurement variance, east [m^2], for rows without sigma/r_*");
  noise("--r-en", r_en_, "measurement covariance, east-north [m^2]");
  noise("--r-nn", r_nn_, "measurement variance, north [m^2]");
  noise("--p0-ee", p0_ee_, "initial covariance, east [m^2] (all p0 zero: the first fix's R)");
  noise("--p0-en", p0_en_, "initial covariance, east-north [m^2]");
  noise("--p0-nn", p0_nn_, "initial covariance, north [m^2]");
  app.add_option("--q", q_, "shorthand: Q = q I [m^2/s]")->group(kNoise)->configurable(false);
  app.add_option("--sigma", sigma_, "shorthand: R = sigma^2 I [m]")
      ->group(kNoise)
      ->configurable(false);

  app.add_option("--fit-window", fit_window_,
                 "positions the rotation fit spans: samples (40) or seconds (2s)")
      ->group(kFit);
  app.add_option("--baseline", baseline_,
                 "span of one position difference: samples or seconds; 1 = the paper (eq. 5)")
      ->group(kFit);
  app.add_option("--fit-source", fit_source_, "positions that fill the fit")
      ->check(CLI::IsMember({"measurements", "filtered"}))
      ->group(kFit);
  app.add_option("--heading", heading_, "heading from the window's differences or the last one")
      ->check(CLI::IsMember({"window", "last-difference"}))
      ->group(kFit);
  app.add_option("--speed-source", speed_source_,
                 "Va from the fit, the log's speed column, or auto")
      ->check(CLI::IsMember({"auto", "fit", "column"}))
      ->group(kFit);
  app.add_option("--min-pairs", s_.min_pairs, "pairs before the circle is used (0: a full window)")
      ->group(kFit);
  app.add_option("--min-turn-rate", s_.min_turn_rate,
                 "below this |turn rate| the motion is straight [rad/s]")
      ->group(kFit)
      ->default_str(exact(s_.min_turn_rate));
  app.add_flag("--paper", paper_,
               "the paper literally: baseline 1 sample, heading from the last difference, fit on "
               "measurements (explicit flags still win)")
      ->group(kFit)
      ->configurable(false);

  app.add_option("--observation-window", observation_window_,
                 "filtered states the predictor fits: samples or seconds")
      ->group(kPredict);
  app.add_option("--predictor-baseline", predictor_baseline_,
                 "difference span of the predictor's fit: samples or seconds")
      ->group(kPredict);
  app.add_option("--horizons", s_.horizons, "prediction horizons [s], comma separated")
      ->delimiter(',')
      ->group(kPredict)
      ->default_str(horizons_text(s_.horizons));
  app.add_option("--predict-every", s_.predict_every, "predict at every n-th updated state")
      ->group(kPredict);

  app.add_option("--max-gap", s_.max_gap,
                 "seconds without a fix before the track is lost; the next fix restarts it")
      ->group(kRobust)
      ->default_str(exact(s_.max_gap));
  app.add_option("--gate", s_.gate,
                 "reject a measurement whose NIS exceeds this (0: no gate; 13.8 = chi2(2) 99.9%)")
      ->group(kRobust)
      ->default_str(exact(s_.gate));
  app.add_option("--max-gated", s_.max_gated, "seconds of consecutive rejections before a restart")
      ->group(kRobust)
      ->default_str(exact(s_.max_gated));

  auto col = [&](const char* name, std::string& v, const char* what) {
    app.add_option(name, v, what)->group(kColumns);
  };
  col("--col-t", columns_.t, "header of the time column (default: t, time, timestamp)");
  col("--col-pe", columns_.pe, "header of the east column (default: pe, x, east)");
  col("--col-pn", columns_.pn, "header of the north column (default: pn, y, north)");
  col("--col-pu", columns_.pu, "header of the up column (default: pu)");
  col("--col-speed", columns_.speed, "header of the speed column (default: speed)");
  col("--col-sigma", columns_.sigma, "header of the per-row sigma column (default: sigma)");
  col("--col-r-ee", columns_.r_ee, "header of the per-row r_ee column");
  col("--col-r-en", columns_.r_en, "header of the per-row r_en column");
  col("--col-r-nn", columns_.r_nn, "header of the per-row r_nn column");
  col("--col-truth-pe", columns_.truth_pe, "header of the truth east column");
  col("--col-truth-pn", columns_.truth_pn, "header of the truth north column");
  app.add_option("--ignore-column", columns_.ignore, "a column to skip (repeatable)")
      ->group(kColumns);
  app.add_flag("--ignore-unknown", columns_.ignore_unknown,
               "skip every column outside the data contract instead of failing")
      ->group(kColumns);
}

FilterSettings FilterOptions::settings() const {
  FilterSettings s = s_;
  const auto given = [&](const char* name) { return app_.get_option(name)->count() > 0; };
  s.fit_window = SampleSpan::parse(fit_window_, "fit-window");
  s.baseline = SampleSpan::parse(baseline_, "baseline");
  s.observation_window = SampleSpan::parse(observation_window_, "observation-window");
  s.predictor_baseline = SampleSpan::parse(predictor_baseline_, "predictor-baseline");
  s.fit_source = fit_source_ == "filtered" ? FitSource::Filtered : FitSource::Measurements;
  s.speed_source = speed_source_ == "fit"      ? SpeedSource::Fit
                   : speed_source_ == "column" ? SpeedSource::Column
                                               : SpeedSource::Auto;
  s.heading = heading_ == "last-difference" ? HeadingFrom::LastDifference : HeadingFrom::Window;
  s.Q << q_ee_, q_en_, q_en_, q_nn_;
  s.R << r_ee_, r_en_, r_en_, r_nn_;
  s.P0 << p0_ee_, p0_en_, p0_en_, p0_nn_;

  if (given("--q")) {
    if (given("--q-ee") || given("--q-en") || given("--q-nn"))
      throw ConfigError("--q: give either --q or --q-ee/--q-en/--q-nn, not both");
    if (!(q_ >= 0)) throw ConfigError("--q must be >= 0 m^2/s");
    s.Q = Mat2::Identity() * q_;
  }
  if (given("--sigma")) {
    if (given("--r-ee") || given("--r-en") || given("--r-nn"))
      throw ConfigError("--sigma: give either --sigma or --r-ee/--r-en/--r-nn, not both");
    if (!(sigma_ > 0)) throw ConfigError("--sigma must be > 0 m");
    s.R = Mat2::Identity() * sigma_ * sigma_;
  }
  if (paper_) {
    const FilterSettings p = paper_settings();
    if (!given("--baseline")) s.baseline = p.baseline;
    if (!given("--predictor-baseline")) s.predictor_baseline = p.predictor_baseline;
    if (!given("--heading")) s.heading = p.heading;
    if (!given("--fit-source")) s.fit_source = p.fit_source;
  }
  s.validate();
  return s;
}

std::string FilterOptions::to_config(const FilterSettings& s, const ColumnMap& columns,
                                     const std::string& header_comment) {
  CLI::App app;
  FilterOptions options(app, s, columns);
  std::string text;
  std::size_t start = 0;
  while (start <= header_comment.size()) {
    const std::size_t end = header_comment.find('\n', start);
    text += "# " + header_comment.substr(start, end - start) + "\n";
    if (end == std::string::npos) break;
    start = end + 1;
  }
  // CLI11's own writer quotes arrays and writes empty names, which its
  // reader then rejects; this writes what its reader takes back.
  std::string group;
  for (const CLI::Option* opt : app.get_options()) {
    if (!opt->get_configurable() || opt->get_lnames().empty()) continue;
    const std::string value = opt->get_default_str();
    if (value.empty() || value == "[]") continue;
    if (opt->get_group() != group) {
      group = opt->get_group();
      text += "\n# " + group + "\n";
    }
    text += "# " + opt->get_description() + "\n" + opt->get_lnames().front() + "=" +
            toml_value(value) + "\n";
  }
  return text;
}

}  // namespace tsp::cli
