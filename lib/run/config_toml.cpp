#include "run/config_toml.hpp"

#include <charconv>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/printable.hpp"
#include "io/config_reader.hpp"
#include "io/csv_reader.hpp"
#include "io/number_list.hpp"

namespace tsp {

namespace {

using Kind = SettingKey::Kind;
using Values = std::vector<std::string>;

const char* kModel = "Model (circle: the paper's; cv, ctrv, imm: the model bank)";
const char* kNoise = "Noise (what tsp-tune estimates)";
const char* kFit = "Motion fit (eq. 4-8)";
const char* kPredict = "Prediction (eq. 19-21)";
const char* kRobust = "Gaps, gating and restarts";
const char* kColumns = "Log columns";
const char* kFormat = "Log format";

// Shortest text that reads back to the same double: config.toml must
// repeat a run exactly.
std::string exact(double v) {
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

const std::string& one(const Values& v, const char* key) {
  if (v.size() != 1)
    throw ConfigError(std::string(key) + ": expected one value, got " + std::to_string(v.size()));
  return v.front();
}

double real(const Values& v, const char* key) {
  const std::string& s = one(v, key);
  double x = 0;
  if (parse_number(s, x) != NumberParse::Ok)
    throw ConfigError(std::string(key) + ": expected a number, got " + quoted_excerpt(s));
  return x;
}

int integer(const Values& v, const char* key) {
  const std::string& s = one(v, key);
  int n = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), n);
  if (ec != std::errc() || p != s.data() + s.size())
    throw ConfigError(std::string(key) + ": expected a whole number, got " + quoted_excerpt(s));
  return n;
}

bool flag(const Values& v, const char* key) {
  const std::string& s = one(v, key);
  if (s == "true" || s == "1") return true;
  if (s == "false" || s == "0") return false;
  throw ConfigError(std::string(key) + ": expected true or false, got " + quoted_excerpt(s));
}

const std::string& choice(const Values& v, const char* key,
                          std::initializer_list<const char*> allowed) {
  const std::string& s = one(v, key);
  std::string names;
  for (const char* a : allowed) {
    if (s == a) return s;
    names += (names.empty() ? "" : ", ") + std::string(a);
  }
  throw ConfigError(std::string(key) + ": expected one of " + names + ", got " + quoted_excerpt(s));
}

std::string fit_source_name(FitSource f) {
  return f == FitSource::Measurements ? "measurements" : "filtered";
}
std::string speed_source_name(SpeedSource s) {
  return s == SpeedSource::Auto ? "auto" : s == SpeedSource::Fit ? "fit" : "column";
}
std::string heading_name(HeadingFrom h) {
  return h == HeadingFrom::Window ? "window" : "last-difference";
}

// One number; the message without the key, which a captureless lambda does
// not have at hand (apply_setting puts it in front).
double number_value(const Values& v) {
  double x = 0;
  if (v.size() != 1 || parse_number(v.front(), x) != NumberParse::Ok)
    throw ConfigError("expected a number, got " +
                      quoted_excerpt(v.empty() ? std::string() : v.front()));
  return x;
}

// A symmetric matrix entry: `en` sets both off-diagonal elements.
template <Mat2 FilterSettings::*M, int I, int J>
SettingKey matrix_entry(const char* key, const char* help) {
  return {key,
          kNoise,
          help,
          Kind::Real,
          {},
          [](const FilterConfig& c) -> Values { return {exact((c.settings.*M)(I, J))}; },
          [](FilterConfig& c, const Values& v) {
            (c.settings.*M)(I, J) = (c.settings.*M)(J, I) = number_value(v);
          }};
}

// A number of the settings, in config.toml when `written` says so.
template <double FilterSettings::*F>
SettingKey real_entry(const char* key, const char* group, const char* help,
                      bool (*written)(const FilterConfig&)) {
  return {key,
          group,
          help,
          Kind::Real,
          {},
          [](const FilterConfig& c) -> Values { return {exact(c.settings.*F)}; },
          [](FilterConfig& c, const Values& v) { c.settings.*F = number_value(v); },
          written};
}

template <SampleSpan FilterSettings::*S>
SettingKey span_entry(const char* key, const char* group, const char* help) {
  return {key,    group,
          help,   Kind::Span,
          {},     [](const FilterConfig& c) -> Values { return {(c.settings.*S).str()}; },
          nullptr};
}

template <std::string ColumnMap::*F>
SettingKey column_entry(const char* key, const char* help) {
  return {key,
          kColumns,
          help,
          Kind::Text,
          {},
          [](const FilterConfig& c) -> Values {
            const std::string& s = c.columns.*F;
            return s.empty() ? Values{} : Values{s};
          },
          [](FilterConfig& c, const Values& v) { c.columns.*F = v.empty() ? "" : v.back(); }};
}

bool bank(const FilterConfig& c) {
  return c.settings.model != FilterModel::Circle;
}
bool turns(const FilterConfig& c) {
  return c.settings.model == FilterModel::Ctrv || c.settings.model == FilterModel::Imm;
}

void model_keys(std::vector<SettingKey>& k) {
  k.push_back({"model",
               kModel,
               "the filter's state model: circle (the paper), cv, ctrv or imm (CV and CT)",
               Kind::Choice,
               {"circle", "cv", "ctrv", "imm"},
               [](const FilterConfig& c) -> Values { return {to_string(c.settings.model)}; },
               [](FilterConfig& c, const Values& v) {
                 c.settings.model = parse_filter_model(one(v, "model"));
               },
               bank});
  k.push_back(real_entry<&FilterSettings::imm_stay>(
      "imm-stay", kModel, "imm: probability of staying in a mode over one second (0.5..1)",
      [](const FilterConfig& c) { return c.settings.model == FilterModel::Imm; }));
}

void noise_keys(std::vector<SettingKey>& k) {
  k.push_back(matrix_entry<&FilterSettings::Q, 0, 0>("q-ee", "process noise PSD, east [m^2/s]"));
  k.push_back(
      matrix_entry<&FilterSettings::Q, 0, 1>("q-en", "process noise PSD, east-north [m^2/s]"));
  k.push_back(matrix_entry<&FilterSettings::Q, 1, 1>("q-nn", "process noise PSD, north [m^2/s]"));
  k.push_back({"process-noise",
               kNoise,
               "auto: Q (circle) or q-accel (cv, ctrv, imm) matched to the log's innovations "
               "(median NIS at the chi-square median; the q-* below are then the match); "
               "given: q-ee, q-en, q-nn or q-accel",
               Kind::Choice,
               {"auto", "given"},
               [](const FilterConfig& c) -> Values {
                 return {c.settings.process_noise_from_log ? "auto" : "given"};
               },
               [](FilterConfig& c, const Values& v) {
                 c.settings.process_noise_from_log = one(v, "process-noise") == "auto";
               }});
  k.push_back({"measurement-noise",
               kNoise,
               "auto: R from the log's own positions, where its rows carry none (the r-* "
               "below are then the estimate); given: r-ee, r-en, r-nn",
               Kind::Choice,
               {"auto", "given"},
               [](const FilterConfig& c) -> Values {
                 return {c.settings.noise_from_log ? "auto" : "given"};
               },
               [](FilterConfig& c, const Values& v) {
                 c.settings.noise_from_log = one(v, "measurement-noise") == "auto";
               }});
  k.push_back(matrix_entry<&FilterSettings::R, 0, 0>(
      "r-ee", "measurement variance, east [m^2], for rows without sigma/r_*"));
  k.push_back(
      matrix_entry<&FilterSettings::R, 0, 1>("r-en", "measurement covariance, east-north [m^2]"));
  k.push_back(matrix_entry<&FilterSettings::R, 1, 1>("r-nn", "measurement variance, north [m^2]"));
  k.push_back(matrix_entry<&FilterSettings::P0, 0, 0>(
      "p0-ee", "initial covariance, east [m^2] (all p0 zero: the first fix's R)"));
  k.push_back(
      matrix_entry<&FilterSettings::P0, 0, 1>("p0-en", "initial covariance, east-north [m^2]"));
  k.push_back(matrix_entry<&FilterSettings::P0, 1, 1>("p0-nn", "initial covariance, north [m^2]"));
  k.push_back(real_entry<&FilterSettings::q_accel>(
      "q-accel", kNoise, "cv, ctrv, imm: white acceleration noise PSD [m^2/s^3]", bank));
  k.push_back(real_entry<&FilterSettings::q_turn>(
      "q-turn", kNoise, "ctrv, imm: turn-rate noise PSD [rad^2/s^3]", turns));
}

void fit_keys(std::vector<SettingKey>& k) {
  k.push_back(span_entry<&FilterSettings::fit_window>(
      "fit-window", kFit, "positions the rotation fit spans: samples (40) or seconds (2s)"));
  k.back().set = [](FilterConfig& c, const Values& v) {
    c.settings.fit_window = SampleSpan::parse(one(v, "fit-window"), "fit-window");
  };
  k.push_back(span_entry<&FilterSettings::baseline>(
      "baseline", kFit,
      "span of one position difference: samples or seconds; 1 = the paper (eq. 5)"));
  k.back().set = [](FilterConfig& c, const Values& v) {
    c.settings.baseline = SampleSpan::parse(one(v, "baseline"), "baseline");
  };
  k.push_back(
      {"fit-source",
       kFit,
       "positions that fill the fit",
       Kind::Choice,
       {"measurements", "filtered"},
       [](const FilterConfig& c) -> Values { return {fit_source_name(c.settings.fit_source)}; },
       [](FilterConfig& c, const Values& v) {
         c.settings.fit_source = choice(v, "fit-source", {"measurements", "filtered"}) == "filtered"
                                     ? FitSource::Filtered
                                     : FitSource::Measurements;
       }});
  k.push_back({"heading",
               kFit,
               "heading from the window's differences or the last one",
               Kind::Choice,
               {"window", "last-difference"},
               [](const FilterConfig& c) -> Values { return {heading_name(c.settings.heading)}; },
               [](FilterConfig& c, const Values& v) {
                 c.settings.heading =
                     choice(v, "heading", {"window", "last-difference"}) == "last-difference"
                         ? HeadingFrom::LastDifference
                         : HeadingFrom::Window;
               }});
  k.push_back(
      {"speed-source",
       kFit,
       "Va from the fit, the log's speed column, or auto",
       Kind::Choice,
       {"auto", "fit", "column"},
       [](const FilterConfig& c) -> Values { return {speed_source_name(c.settings.speed_source)}; },
       [](FilterConfig& c, const Values& v) {
         const std::string& s = choice(v, "speed-source", {"auto", "fit", "column"});
         c.settings.speed_source = s == "fit"      ? SpeedSource::Fit
                                   : s == "column" ? SpeedSource::Column
                                                   : SpeedSource::Auto;
       }});
  k.push_back(
      {"min-pairs",
       kFit,
       "pairs before the circle is used (0: a full window)",
       Kind::Integer,
       {},
       [](const FilterConfig& c) -> Values { return {std::to_string(c.settings.min_pairs)}; },
       [](FilterConfig& c, const Values& v) { c.settings.min_pairs = integer(v, "min-pairs"); }});
  k.push_back({"min-turn-rate",
               kFit,
               "below this |turn rate| the motion is straight [rad/s]",
               Kind::Real,
               {},
               [](const FilterConfig& c) -> Values { return {exact(c.settings.min_turn_rate)}; },
               [](FilterConfig& c, const Values& v) {
                 c.settings.min_turn_rate = real(v, "min-turn-rate");
               }});
}

void prediction_keys(std::vector<SettingKey>& k) {
  k.push_back(span_entry<&FilterSettings::observation_window>(
      "observation-window", kPredict, "filtered states the predictor fits: samples or seconds"));
  k.back().set = [](FilterConfig& c, const Values& v) {
    c.settings.observation_window =
        SampleSpan::parse(one(v, "observation-window"), "observation-window");
  };
  k.push_back(span_entry<&FilterSettings::predictor_baseline>(
      "predictor-baseline", kPredict,
      "difference span of the predictor's fit: samples or seconds"));
  k.back().set = [](FilterConfig& c, const Values& v) {
    c.settings.predictor_baseline =
        SampleSpan::parse(one(v, "predictor-baseline"), "predictor-baseline");
  };
  k.push_back({"horizons",
               kPredict,
               "prediction horizons [s], comma separated",
               Kind::List,
               {},
               [](const FilterConfig& c) -> Values {
                 Values v;
                 for (double h : c.settings.horizons)
                   v.push_back(exact(h));
                 return v;
               },
               [](FilterConfig& c, const Values& v) {
                 c.settings.horizons.clear();
                 for (const std::string& s : v)
                   c.settings.horizons.push_back(real({s}, "horizons"));
               }});
  k.push_back(
      {"predict-every",
       kPredict,
       "predict at every n-th updated state",
       Kind::Integer,
       {},
       [](const FilterConfig& c) -> Values { return {std::to_string(c.settings.predict_every)}; },
       [](FilterConfig& c, const Values& v) {
         c.settings.predict_every = integer(v, "predict-every");
       }});
  k.push_back(
      {"predictor",
       kPredict,
       "paper (eq. 19-21), cv, ct, lap (along earlier laps) or auto (per horizon, the "
       "least recent error)",
       Kind::Choice,
       {"paper", "cv", "ct", "lap", "auto"},
       [](const FilterConfig& c) -> Values { return {c.settings.predictor}; },
       [](FilterConfig& c, const Values& v) {
         c.settings.predictor = choice(v, "predictor", {"paper", "cv", "ct", "lap", "auto"});
       }});
  k.push_back(
      {"lap-radius",
       kPredict,
       "an earlier lap matches within this [m]",
       Kind::Real,
       {},
       [](const FilterConfig& c) -> Values { return {exact(c.settings.lap_radius)}; },
       [](FilterConfig& c, const Values& v) { c.settings.lap_radius = real(v, "lap-radius"); }});
  k.push_back(
      {"lap-passages",
       kPredict,
       "earlier laps combined",
       Kind::Integer,
       {},
       [](const FilterConfig& c) -> Values { return {std::to_string(c.settings.lap_passages)}; },
       [](FilterConfig& c, const Values& v) {
         c.settings.lap_passages = integer(v, "lap-passages");
       }});
  k.push_back(
      {"lap-memory",
       kPredict,
       "seconds of track the lap predictor keeps",
       Kind::Real,
       {},
       [](const FilterConfig& c) -> Values { return {exact(c.settings.lap_memory)}; },
       [](FilterConfig& c, const Values& v) { c.settings.lap_memory = real(v, "lap-memory"); }});
}

void robustness_keys(std::vector<SettingKey>& k) {
  k.push_back({"max-gap",
               kRobust,
               "seconds without a fix before the track is lost; the next fix restarts it",
               Kind::Real,
               {},
               [](const FilterConfig& c) -> Values { return {exact(c.settings.max_gap)}; },
               [](FilterConfig& c, const Values& v) { c.settings.max_gap = real(v, "max-gap"); }});
  k.push_back({"gate-probability",
               kRobust,
               "a fix that fits S passes the NIS gate with this probability: NIS <= -2 ln(1-p), "
               "widened by the NIS's scale (0: no NIS gate)",
               Kind::Real,
               {},
               [](const FilterConfig& c) -> Values { return {exact(c.settings.gate.probability)}; },
               [](FilterConfig& c, const Values& v) {
                 c.settings.gate.probability = real(v, "gate-probability");
               }});
  k.push_back({"gate",
               kRobust,
               "a fixed NIS threshold instead, not widened (0: none; > 0 wins over "
               "gate-probability; given alone, it alone decides, as before gate-probability)",
               Kind::Real,
               {},
               [](const FilterConfig& c) -> Values { return {exact(c.settings.gate.nis)}; },
               [](FilterConfig& c, const Values& v) { c.settings.gate.nis = real(v, "gate"); }});
  k.push_back(
      {"gate-window",
       kRobust,
       "the NIS gate widens by the median of the last this many NIS over chi2(2)'s median, "
       "when above 1 (0: never widens)",
       Kind::Integer,
       {},
       [](const FilterConfig& c) -> Values { return {std::to_string(c.settings.gate.window)}; },
       [](FilterConfig& c, const Values& v) {
         c.settings.gate.window = integer(v, "gate-window");
       }});
  k.push_back(
      {"max-speed",
       kRobust,
       "speed gate: reject a fix farther from the last accepted state than this speed "
       "[m/s] allows, plus the noise (0: no speed gate)",
       Kind::Real,
       {},
       [](const FilterConfig& c) -> Values { return {exact(c.settings.gate.max_speed)}; },
       [](FilterConfig& c, const Values& v) { c.settings.gate.max_speed = real(v, "max-speed"); }});
  k.push_back({"geofence",
               kRobust,
               "reject fixes outside the rectangle e_min,n_min,e_max,n_max [m] (none: no fence)",
               Kind::Text,
               {},
               [](const FilterConfig& c) -> Values {
                 const Geofence& f = c.settings.gate.fence;
                 if (!f.on) return {"none"};
                 return {exact(f.min.x()) + "," + exact(f.min.y()) + "," + exact(f.max.x()) + "," +
                         exact(f.max.y())};
               },
               [](FilterConfig& c, const Values& v) {
                 const std::string& text = one(v, "geofence");
                 Geofence& f = c.settings.gate.fence;
                 f = Geofence{};
                 if (text == "none") return;
                 const std::vector<double> r = number_list("geofence", text, 4);
                 f = {Vec2(r[0], r[1]), Vec2(r[2], r[3]), true};
               }});
  k.push_back(
      {"max-gated",
       kRobust,
       "seconds of consecutive rejections before a restart",
       Kind::Real,
       {},
       [](const FilterConfig& c) -> Values { return {exact(c.settings.max_gated)}; },
       [](FilterConfig& c, const Values& v) { c.settings.max_gated = real(v, "max-gated"); }});
}

// The delimiter, the times' unit and the window: every format reads them
// (lib/io/log_times.hpp).
void time_keys(std::vector<SettingKey>& k) {
  k.push_back({"delimiter",
               kFormat,
               "the CSV's field separator: auto (from the header and first rows), comma, tab, "
               "semicolon or space (runs of blanks); TUM and EuRoC fix their own",
               Kind::Choice,
               {"auto", "comma", "tab", "semicolon", "space"},
               [](const FilterConfig& c) -> Values { return {c.delimiter}; },
               [](FilterConfig& c, const Values& v) {
                 const std::string& d = one(v, "delimiter");
                 delimiter_char(d);  // the one list of names, and its message
                 c.delimiter = d;
               },
               [](const FilterConfig& c) { return c.delimiter != "auto"; }});
  k.push_back({"time-scale",
               kFormat,
               "the unit the log's times are written in: s, ms, us, ns; auto: seconds, refused "
               "with a hint when magnitude or spacing says otherwise (EuRoC is ns and ULog us by "
               "their formats: another unit is refused)",
               Kind::Choice,
               {"auto", "s", "ms", "us", "ns"},
               [](const FilterConfig& c) -> Values { return {c.time.scale}; },
               [](FilterConfig& c, const Values& v) {
                 const std::string& s = one(v, "time-scale");
                 units_per_second(s);
                 c.time.scale = s;
               },
               [](const FilterConfig& c) { return c.time.scale != "auto"; }});
  k.push_back({"t-start",
               kFormat,
               "keep the log's rows from this time on [s, the log's clock after the time scale]",
               Kind::Real,
               {},
               [](const FilterConfig& c) -> Values {
                 return std::isfinite(c.time.start) ? Values{exact(c.time.start)} : Values{};
               },
               [](FilterConfig& c, const Values& v) { c.time.start = real(v, "t-start"); }});
  k.push_back({"t-end",
               kFormat,
               "keep the log's rows up to this time [s], t-start <= t <= t-end",
               Kind::Real,
               {},
               [](const FilterConfig& c) -> Values {
                 return std::isfinite(c.time.end) ? Values{exact(c.time.end)} : Values{};
               },
               [](FilterConfig& c, const Values& v) { c.time.end = real(v, "t-end"); }});
}

// A topic or frame name of a bag: one word, or none (the default).
std::string bag_name(const Values& v, const char* key) {
  const std::string& text = v.empty() ? std::string() : v.back();
  if (text.find_first_of(" \t,;") != std::string::npos)
    throw ConfigError(std::string(key) + ": expected a ROS name without spaces or commas, got '" +
                      text + "'");
  return text;
}

void format_keys(std::vector<SettingKey>& k) {
  static const UlogSelection kDefault;
  k.push_back(
      {"format",
       kFormat,
       "the log's format: auto (recognised), ulog (PX4), ros1 or ros2 (bags), euroc (ground "
       "truth), tum or csv",
       Kind::Choice,
       {"auto", "ulog", "ros1", "ros2", "euroc", "tum", "csv"},
       [](const FilterConfig& c) -> Values { return {c.format}; },
       [](FilterConfig& c, const Values& v) {
         c.format = choice(v, "format", {"auto", "ulog", "ros1", "ros2", "euroc", "tum", "csv"});
       },
       [](const FilterConfig& c) { return c.format != "auto"; }});
  k.push_back(
      {"ulog-topic",
       kFormat,
       "a ULog's topic and instance, NAME[:INSTANCE] (default: vehicle_local_position:0)",
       Kind::Text,
       {},
       [](const FilterConfig& c) -> Values { return {ulog_topic_text(c.ulog)}; },
       [](FilterConfig& c, const Values& v) { set_ulog_topic(c.ulog, one(v, "ulog-topic")); },
       [](const FilterConfig& c) {
         return c.ulog.topic != kDefault.topic || c.ulog.instance != kDefault.instance;
       }});
  k.push_back({"ulog-fields",
               kFormat,
               "a ULog topic's fields as east,north[,up], '-' to negate one (default: y,x,-z, NED "
               "to ENU)",
               Kind::Text,
               {},
               [](const FilterConfig& c) -> Values {
                 return c.ulog.fields.empty() ? Values{} : Values{ulog_fields_text(c.ulog)};
               },
               [](FilterConfig& c, const Values& v) {
                 set_ulog_fields(c.ulog, v.empty() ? "" : v.back());
               }});
  time_keys(k);
  k.push_back({"topic",
               kFormat,
               "a ROS bag's topic, /NAME (default: the bag's one topic of a type tsp reads; "
               "--list-topics shows them)",
               Kind::Text,
               {},
               [](const FilterConfig& c) -> Values {
                 return c.bag.topic.empty() ? Values{} : Values{c.bag.topic};
               },
               [](FilterConfig& c, const Values& v) { c.bag.topic = bag_name(v, "topic"); }});
  k.push_back(
      {"child-frame",
       kFormat,
       "a ROS bag's /tf child frame whose position is read (default: the first seen)",
       Kind::Text,
       {},
       [](const FilterConfig& c) -> Values {
         return c.bag.child_frame.empty() ? Values{} : Values{c.bag.child_frame};
       },
       [](FilterConfig& c, const Values& v) { c.bag.child_frame = bag_name(v, "child-frame"); }});
}

void column_keys(std::vector<SettingKey>& k) {
  k.push_back(column_entry<&ColumnMap::t>(
      "col-t", "header of the time column (default: t, time, timestamp)"));
  k.push_back(
      column_entry<&ColumnMap::pe>("col-pe", "header of the east column (default: pe, x, east)"));
  k.push_back(
      column_entry<&ColumnMap::pn>("col-pn", "header of the north column (default: pn, y, north)"));
  k.push_back(column_entry<&ColumnMap::pu>("col-pu", "header of the up column (default: pu)"));
  k.push_back(
      column_entry<&ColumnMap::speed>("col-speed", "header of the speed column (default: speed)"));
  k.push_back(column_entry<&ColumnMap::sigma>(
      "col-sigma", "header of the per-row sigma column (default: sigma)"));
  k.push_back(column_entry<&ColumnMap::r_ee>("col-r-ee", "header of the per-row r_ee column"));
  k.push_back(column_entry<&ColumnMap::r_en>("col-r-en", "header of the per-row r_en column"));
  k.push_back(column_entry<&ColumnMap::r_nn>("col-r-nn", "header of the per-row r_nn column"));
  k.push_back(
      column_entry<&ColumnMap::truth_pe>("col-truth-pe", "header of the truth east column"));
  k.push_back(
      column_entry<&ColumnMap::truth_pn>("col-truth-pn", "header of the truth north column"));
  k.push_back(column_entry<&ColumnMap::lat>(
      "col-lat", "header of the latitude column, degrees (default: lat, latitude)"));
  k.push_back(column_entry<&ColumnMap::lon>(
      "col-lon", "header of the longitude column, degrees (default: lon, longitude)"));
  k.push_back(column_entry<&ColumnMap::alt>(
      "col-alt", "header of the altitude column, m above WGS84 (default: alt, altitude)"));
  k.push_back({"origin",
               kColumns,
               "local east-north-up origin LAT,LON[,ALT] of a latitude/longitude log (default: "
               "its first fix)",
               Kind::Text,
               {},
               [](const FilterConfig& c) -> Values {
                 return c.columns.origin ? Values{origin_text(*c.columns.origin)} : Values{};
               },
               [](FilterConfig& c, const Values& v) {
                 if (v.empty() || v.back().empty())
                   c.columns.origin.reset();
                 else
                   c.columns.origin = parse_origin("origin", v.back());
               }});
  k.push_back({"ignore-column",
               kColumns,
               "a column to skip (repeatable)",
               Kind::Repeat,
               {},
               [](const FilterConfig& c) -> Values { return c.columns.ignore; },
               [](FilterConfig& c, const Values& v) { c.columns.ignore = v; }});
  k.push_back({"ignore-unknown",
               kColumns,
               "skip every column outside the data contract instead of failing",
               Kind::Flag,
               {},
               [](const FilterConfig& c) -> Values {
                 return c.columns.ignore_unknown ? Values{"true"} : Values{};
               },
               [](FilterConfig& c, const Values& v) {
                 c.columns.ignore_unknown = flag(v, "ignore-unknown");
               }});
}

std::vector<SettingKey> make_keys() {
  std::vector<SettingKey> k;
  model_keys(k);
  noise_keys(k);
  fit_keys(k);
  prediction_keys(k);
  robustness_keys(k);
  format_keys(k);
  column_keys(k);
  return k;
}

}  // namespace

const std::vector<SettingKey>& setting_keys() {
  static const std::vector<SettingKey> keys = make_keys();
  return keys;
}

std::string config_toml(const FilterConfig& c, const std::string& header_comment) {
  std::string text;
  std::size_t start = 0;
  while (start <= header_comment.size()) {
    const std::size_t end = header_comment.find('\n', start);
    text += "# " + header_comment.substr(start, end - start) + "\n";
    if (end == std::string::npos) break;
    start = end + 1;
  }
  std::string group;
  for (const SettingKey& k : setting_keys()) {
    const Values v = k.get(c);
    if (v.empty() || (k.written && !k.written(c))) continue;
    if (k.group != group) {
      group = k.group;
      text += "\n# " + group + "\n";
    }
    text += std::string("# ") + k.help + "\n" + k.key + "=" +
            (k.is_array() ? config_array(v) : config_scalar(v.front())) + "\n";
  }
  return text;
}

void apply_setting(const SettingKey& key, FilterConfig& c, const std::vector<std::string>& values) {
  try {
    key.set(c, values);
  } catch (const ConfigError& error) {
    const std::string what = error.what();
    if (what.rfind(key.key, 0) == 0) throw;
    throw ConfigError(std::string(key.key) + ": " + what);
  }
}

FilterConfig parse_config_toml(std::string_view text, const std::string& name, FilterConfig start) {
  for (const ConfigEntry& e : parse_config(text, name)) {
    const SettingKey* key = nullptr;
    for (const SettingKey& k : setting_keys())
      if (e.key == k.key) key = &k;
    if (!key)
      throw InputError(name, e.line, 0,
                       "unknown setting '" + e.key + "' (the keys are tsp-filter's long options)");
    if (e.array && !key->is_array())
      throw InputError(name, e.line, 0, e.key + ": expected one value, not an array");
    try {
      apply_setting(*key, start, e.values);
    } catch (const ConfigError& error) {
      throw InputError(name, e.line, 0, error.what());
    }
  }
  return start;
}

}  // namespace tsp
