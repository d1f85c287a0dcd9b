#include "filter_options.hpp"

#include "config_format.hpp"
#include "core/error.hpp"
#include "core/printable.hpp"
#include "io/config_reader.hpp"
#include "io/csv_reader.hpp"

namespace tsp::cli {

namespace {

const char* type_name(SettingKey::Kind kind) {
  switch (kind) {
    case SettingKey::Kind::Real:
    case SettingKey::Kind::List:
      return "FLOAT";
    case SettingKey::Kind::Integer:
      return "INT";
    default:
      return "TEXT";
  }
}

}  // namespace

FilterOptions::FilterOptions(CLI::App& app, const FilterConfig& initial)
    : app_(app), initial_(initial) {
  use_tsp_config_format(app, true);
  using Kind = SettingKey::Kind;
  for (const SettingKey& k : setting_keys()) {
    const std::string flag = std::string("--") + k.key;
    const std::vector<std::string> now = k.get(initial_);
    CLI::Option* opt = nullptr;
    if (k.kind == Kind::Flag) {
      opt = app.add_flag(flag, flags_.emplace_back(false), k.help);
    } else if (k.is_array()) {
      opt = app.add_option(flag, lists_.emplace_back(), k.help);
      // No CLI11 delimiter: it drops empty items ("0.5,,1" read as 0.5,1);
      // config() splits, keeping them, so that they are refused.
      if (!now.empty()) opt->default_str(config_array(now));
    } else {
      opt = app.add_option(flag, scalars_.emplace_back(), k.help);
      if (!now.empty()) opt->default_str(now.front());
      if (k.kind == Kind::Choice) opt->check(CLI::IsMember(k.choices));
    }
    opt->group(k.group)->type_name(type_name(k.kind));
    registered_.push_back({&k, opt});
  }
  // Shorthands of the command line only: config.toml has their expansion.
  app.add_option("--q", q_,
                 "shorthand: auto (default: Q matched to the log's innovations) or Q = q I "
                 "[m^2/s]")
      ->group("Noise (what tsp-tune estimates)")
      ->configurable(false);
  app.add_option("--sigma", sigma_,
                 "shorthand: auto (default: R from the log's positions) or R = sigma^2 I [m]")
      ->group("Noise (what tsp-tune estimates)")
      ->configurable(false);
  app.add_flag("--paper", paper_,
               "the paper literally: baseline 1 sample, heading from the last difference, fit on "
               "measurements, its predictor (explicit flags still win)")
      ->group("Motion fit (eq. 4-8)")
      ->configurable(false);
}

FilterConfig FilterOptions::config() const {
  using Kind = SettingKey::Kind;
  FilterConfig c = initial_;
  std::size_t scalar = 0, list = 0, flag = 0;
  for (const Registered& r : registered_) {
    const SettingKey& k = *r.key;
    // Each kind's storage in registration order.
    const bool is_flag = k.kind == Kind::Flag, is_list = k.is_array();
    const std::size_t i = is_flag ? flag++ : is_list ? list++ : scalar++;
    if (r.option->count() == 0) continue;
    if (is_flag)
      apply_setting(k, c, {flags_[i] ? "true" : "false"});
    else if (k.kind == Kind::List)
      apply_setting(k, c, split_items(lists_[i]));
    else if (is_list)
      apply_setting(k, c, lists_[i]);
    else
      apply_setting(k, c, {scalars_[i]});
  }
  const auto given = [&](const char* name) { return app_.get_option(name)->count() > 0; };
  FilterSettings& s = c.settings;
  // Q (or q-accel) given by value with no word on where it comes from: as
  // given, as for R below.
  const bool q_given = given("--q-ee") || given("--q-en") || given("--q-nn") ||
                       (s.model != FilterModel::Circle && given("--q-accel"));
  if (q_given && !given("--process-noise")) s.process_noise_from_log = false;
  if (given("--q")) {
    if (given("--q-ee") || given("--q-en") || given("--q-nn"))
      throw ConfigError("--q: give either --q or --q-ee/--q-en/--q-nn, not both");
    if (given("--process-noise"))
      throw ConfigError("--q: give either --q or --process-noise, not both");
    double q = 0;
    if (q_ == "auto") {
      s.process_noise_from_log = true;
    } else if (parse_number(q_, q) == NumberParse::Ok && q >= 0) {
      s.Q = Mat2::Identity() * q;
      s.process_noise_from_log = false;
    } else {
      throw ConfigError("--q: expected auto or a process noise PSD >= 0 m^2/s, got " +
                        quoted_excerpt(q_));
    }
  }
  // R given by value (flag or config file) and no word on where it comes
  // from: as given (a config from before measurement-noise reads as it did).
  const bool r_given = given("--r-ee") || given("--r-en") || given("--r-nn");
  if (r_given && !given("--measurement-noise")) s.noise_from_log = false;
  if (given("--sigma")) {
    if (r_given)
      throw ConfigError("--sigma: give either --sigma or --r-ee/--r-en/--r-nn, not both");
    if (given("--measurement-noise"))
      throw ConfigError("--sigma: give either --sigma or --measurement-noise, not both");
    double sigma = 0;
    if (sigma_ == "auto") {
      s.noise_from_log = true;
    } else if (parse_number(sigma_, sigma) == NumberParse::Ok && sigma > 0) {
      s.R = Mat2::Identity() * sigma * sigma;
      s.noise_from_log = false;
    } else {
      throw ConfigError("--sigma: expected auto or a standard deviation > 0 m, got " +
                        quoted_excerpt(sigma_));
    }
  }
  // A NIS threshold and no word of a probability (a config from before
  // gate-probability): the threshold alone, so 0 is no NIS gate, as it was.
  if (given("--gate") && !given("--gate-probability")) s.gate.probability = 0;
  if (paper_) {
    const FilterSettings p = paper_settings();
    if (!given("--baseline")) s.baseline = p.baseline;
    if (!given("--predictor-baseline")) s.predictor_baseline = p.predictor_baseline;
    if (!given("--heading")) s.heading = p.heading;
    if (!given("--fit-source")) s.fit_source = p.fit_source;
    if (!given("--predictor")) s.predictor = p.predictor;
  }
  s.validate();
  return c;
}

}  // namespace tsp::cli
