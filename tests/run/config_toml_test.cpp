// config.toml as a library type: every key written and read back, what the
// file looks like, and the errors of a bad file.
#include "run/config_toml.hpp"

#include <gtest/gtest.h>

#include <set>

#include "core/error.hpp"

namespace tsp {
namespace {

// A config with every setting away from its default.
FilterConfig unusual() {
  FilterConfig c;
  FilterSettings& s = c.settings;
  s.Q << 0.3, 0.01, 0.01, 0.7;
  s.R << 0.1, -0.02, -0.02, 0.2;
  s.P0 << 2, 0.5, 0.5, 3;
  s.fit_window = {41, false};
  s.baseline = {0.25, true};
  s.min_pairs = 4;
  s.min_turn_rate = 0.0125;
  s.heading = HeadingFrom::LastDifference;
  s.fit_source = FitSource::Filtered;
  s.speed_source = SpeedSource::Column;
  s.max_gap = 1.5;
  s.gate.nis = 13.8;
  s.gate.probability = 0.9995;
  s.gate.window = 31;
  s.gate.max_speed = 12.5;
  s.gate.fence = {Vec2(-120.5, -80), Vec2(130, 90.25), true};
  s.max_gated = 0.75;
  s.observation_window = {3, true};
  s.predictor_baseline = {7, false};
  s.horizons = {0.4, 0.8, 1.2, 4};
  s.predict_every = 3;
  s.predictor = "lap";
  s.lap_radius = 3.5;
  s.lap_passages = 2;
  s.lap_memory = 120;
  ColumnMap& m = c.columns;
  m.t = "time [s]";
  m.pe = "east";
  m.pn = "north";
  m.pu = "alt";
  m.speed = "v";
  m.sigma = "s";
  m.truth_pe = "gt_x";
  m.truth_pn = "gt_y";
  m.lat = "Latitude (deg)";
  m.lon = "Longitude (deg)";
  m.alt = "h";
  m.origin = GeodeticOrigin{47.397741900000012, -122.08, 488.125, true};  // 17 digits back exactly
  m.ignore = {"frame", "b ar", "with,comma"};
  m.ignore_unknown = true;
  c.format = "ulog";
  c.ulog = {"distance_sensor", 2, {"x", "-y"}};
  return c;
}

void expect_same(const FilterConfig& a, const FilterConfig& b) {
  const FilterSettings &s = a.settings, &t = b.settings;
  EXPECT_EQ(s.Q, t.Q);
  EXPECT_EQ(s.R, t.R);
  EXPECT_EQ(s.P0, t.P0);
  EXPECT_EQ(s.fit_window.str(), t.fit_window.str());
  EXPECT_EQ(s.baseline.str(), t.baseline.str());
  EXPECT_EQ(s.observation_window.str(), t.observation_window.str());
  EXPECT_EQ(s.predictor_baseline.str(), t.predictor_baseline.str());
  EXPECT_EQ(s.min_pairs, t.min_pairs);
  EXPECT_EQ(s.min_turn_rate, t.min_turn_rate);
  EXPECT_EQ(s.heading, t.heading);
  EXPECT_EQ(s.fit_source, t.fit_source);
  EXPECT_EQ(s.speed_source, t.speed_source);
  EXPECT_EQ(s.max_gap, t.max_gap);
  EXPECT_EQ(s.gate.nis, t.gate.nis);
  EXPECT_EQ(s.gate.probability, t.gate.probability);
  EXPECT_EQ(s.gate.window, t.gate.window);
  EXPECT_EQ(s.gate.max_speed, t.gate.max_speed);
  EXPECT_EQ(s.gate.fence.on, t.gate.fence.on);
  EXPECT_EQ(s.gate.fence.min, t.gate.fence.min);
  EXPECT_EQ(s.gate.fence.max, t.gate.fence.max);
  EXPECT_EQ(s.max_gated, t.max_gated);
  EXPECT_EQ(s.horizons, t.horizons);
  EXPECT_EQ(s.predict_every, t.predict_every);
  EXPECT_EQ(s.predictor, t.predictor);
  EXPECT_EQ(s.lap_radius, t.lap_radius);
  EXPECT_EQ(s.lap_passages, t.lap_passages);
  EXPECT_EQ(s.lap_memory, t.lap_memory);
  const ColumnMap &m = a.columns, &n = b.columns;
  EXPECT_EQ(m.t, n.t);
  EXPECT_EQ(m.pe, n.pe);
  EXPECT_EQ(m.pn, n.pn);
  EXPECT_EQ(m.pu, n.pu);
  EXPECT_EQ(m.speed, n.speed);
  EXPECT_EQ(m.sigma, n.sigma);
  EXPECT_EQ(m.r_ee, n.r_ee);
  EXPECT_EQ(m.truth_pe, n.truth_pe);
  EXPECT_EQ(m.truth_pn, n.truth_pn);
  EXPECT_EQ(m.lat, n.lat);
  EXPECT_EQ(m.lon, n.lon);
  EXPECT_EQ(m.alt, n.alt);
  ASSERT_EQ(m.origin.has_value(), n.origin.has_value());
  if (m.origin) {
    EXPECT_EQ(m.origin->lat, n.origin->lat);
    EXPECT_EQ(m.origin->lon, n.origin->lon);
    EXPECT_EQ(m.origin->alt, n.origin->alt);
    EXPECT_EQ(m.origin->has_alt, n.origin->has_alt);
  }
  EXPECT_EQ(m.ignore, n.ignore);
  EXPECT_EQ(m.ignore_unknown, n.ignore_unknown);
  EXPECT_EQ(a.format, b.format);
  EXPECT_EQ(a.ulog.topic, b.ulog.topic);
  EXPECT_EQ(a.ulog.instance, b.ulog.instance);
  EXPECT_EQ(a.ulog.fields, b.ulog.fields);
}

TEST(ConfigToml, EverySettingReadsBackExactly) {
  const FilterConfig c = unusual();
  expect_same(parse_config_toml(config_toml(c, "test"), "config.toml"), c);
  // The defaults' file read over unusual settings gives the defaults back:
  // every setting is written (names and flags are written when set).
  FilterConfig over;
  over.settings = c.settings;
  expect_same(parse_config_toml(config_toml(FilterConfig{}, "defaults"), "config.toml", over),
              FilterConfig{});
}

TEST(ConfigToml, TheDefaultFileAsUsersSeeIt) {
  const std::string text = config_toml(FilterConfig{}, "made by a test\nsecond line");
  EXPECT_TRUE(
      text.starts_with("# made by a test\n# second line\n\n# Noise (what tsp-tune estimates)\n"
                       "# process noise PSD, east [m^2/s]\nq-ee=1\n"))
      << text;
  for (const char* line :
       {"\nq-ee=1\n", "\nr-nn=0.25\n", "\nfit-window=\"2s\"\n", "\nfit-source=\"measurements\"\n",
        "\nhorizons=[0.5,1,2,3]\n", "\nmin-turn-rate=0.001\n", "\nmax-gap=3\n"})
    EXPECT_NE(text.find(line), std::string::npos) << line;
  // Unset names and a false flag are left out: the defaults need no line.
  EXPECT_EQ(text.find("col-"), std::string::npos);
  EXPECT_EQ(text.find("ignore-unknown"), std::string::npos);
  EXPECT_EQ(text.find("ulog-"), std::string::npos);
  EXPECT_EQ(text.find("format="), std::string::npos);
  EXPECT_NE(config_toml(unusual(), "").find("\nignore-unknown=true\n"), std::string::npos);
  EXPECT_NE(config_toml(unusual(), "").find("\nulog-topic=\"distance_sensor:2\"\n"),
            std::string::npos);
}

TEST(ConfigToml, EveryKeyIsInTheTableOnce) {
  std::set<std::string> keys;
  for (const SettingKey& k : setting_keys())
    EXPECT_TRUE(keys.insert(k.key).second) << k.key;
  // 2 model, 13 noise, 7 fit, 8 prediction, 7 robustness, 9 log format, 17 columns
  EXPECT_EQ(keys.size(), 63u);
}

// The delimiter, time scale and window are written when set and read back,
// so tsp-report reads a run's log as tsp-filter did.
TEST(ConfigToml, TheTimeAndDelimiterKeysReadBack) {
  const std::string plain = config_toml(FilterConfig{}, "");
  for (const char* key : {"delimiter=", "time-scale=", "t-start=", "t-end="})
    EXPECT_EQ(plain.find(std::string("\n") + key), std::string::npos) << key;
  FilterConfig c;
  c.delimiter = "semicolon";
  c.time.scale = "ns";
  c.time.start = 1403715530.25;
  c.time.end = 1403715560;
  const std::string text = config_toml(c, "");
  for (const char* line : {"\ndelimiter=\"semicolon\"\n", "\ntime-scale=\"ns\"\n",
                           "\nt-start=1403715530.25\n", "\nt-end=1403715560\n"})
    EXPECT_NE(text.find(line), std::string::npos) << line << text;
  const FilterConfig back = parse_config_toml(text, "config.toml");
  EXPECT_EQ(back.delimiter, "semicolon");
  EXPECT_EQ(back.time.scale, "ns");
  EXPECT_EQ(back.time.start, 1403715530.25);
  EXPECT_EQ(back.time.end, 1403715560.0);
  const LogReadOptions o = back.read_options();
  EXPECT_EQ(o.delimiter, "semicolon");
  EXPECT_EQ(o.time.end, 1403715560.0);
  try {
    parse_config_toml("time-scale=\"min\"\n", "c.toml");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "c.toml:1: time-scale: expected one of auto, s, ms, us, ns, got 'min'");
  }
}

// The model bank's keys are in the file when the model uses them, and read
// back; a circle run's file has none of them (it is what it always was).
TEST(ConfigToml, TheModelBanksKeysAreWrittenWhenTheModelUsesThem) {
  const std::string paper = config_toml(FilterConfig{}, "");
  for (const char* key : {"model=", "q-accel=", "q-turn=", "imm-stay="})
    EXPECT_EQ(paper.find(std::string("\n") + key), std::string::npos) << key;
  FilterConfig c;
  c.settings.model = FilterModel::Imm;
  c.settings.q_accel = 2.5;
  c.settings.q_turn = 0.0625;
  c.settings.imm_stay = 0.875;
  const std::string text = config_toml(c, "");
  for (const char* line :
       {"\nmodel=\"imm\"\n", "\nq-accel=2.5\n", "\nq-turn=0.0625\n", "\nimm-stay=0.875\n"})
    EXPECT_NE(text.find(line), std::string::npos) << line << text;
  const FilterConfig back = parse_config_toml(text, "config.toml");
  EXPECT_EQ(back.settings.model, FilterModel::Imm);
  EXPECT_EQ(back.settings.q_accel, 2.5);
  EXPECT_EQ(back.settings.q_turn, 0.0625);
  EXPECT_EQ(back.settings.imm_stay, 0.875);
  c.settings.model = FilterModel::Cv;
  const std::string cv = config_toml(c, "");
  EXPECT_NE(cv.find("\nq-accel=2.5\n"), std::string::npos);
  EXPECT_EQ(cv.find("\nq-turn="), std::string::npos) << "cv does not turn";
  EXPECT_EQ(cv.find("\nimm-stay="), std::string::npos);
}

TEST(ConfigToml, ABadEntryNamesTheFileLineAndKey) {
  const auto error = [](const std::string& text) {
    try {
      parse_config_toml(text, "c.toml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error("q-ee=1\nq-xx=2\n"),
            "c.toml:2: unknown setting 'q-xx' (the keys are tsp-filter's long options)");
  EXPECT_EQ(error("q-ee=abc\n"), "c.toml:1: q-ee: expected a number, got 'abc'");
  EXPECT_EQ(error("min-pairs=1.5\n"), "c.toml:1: min-pairs: expected a whole number, got '1.5'");
  EXPECT_EQ(error("fit-source=\"raw\"\n"),
            "c.toml:1: fit-source: expected one of measurements, filtered, got 'raw'");
  EXPECT_EQ(error("gate=[1,2]\n"), "c.toml:1: gate: expected one value, not an array");
  EXPECT_EQ(error("baseline=\"x\"\n"),
            "c.toml:1: baseline: expected a whole number of samples (\"10\") or seconds "
            "(\"0.5s\"), got 'x'");
  EXPECT_EQ(error("ignore-unknown=maybe\n"),
            "c.toml:1: ignore-unknown: expected true or false, got 'maybe'");
  EXPECT_EQ(error("model=\"kalman\"\n"),
            "c.toml:1: model: expected circle, cv, ctrv or imm, got 'kalman'");
  EXPECT_EQ(error("geofence=\"1,2,3\"\n"),
            "c.toml:1: geofence: expected 4 comma-separated numbers, got '1,2,3'");
  EXPECT_EQ(error("geofence=\"0,0,x,1\"\n"), "c.toml:1: geofence: 'x' is not a number");
}

// A bag's topic and child frame: read back as written, refused with a space.
TEST(ConfigToml, ABagsTopicAndChildFrameReadBack) {
  const FilterConfig c = parse_config_toml("topic=\"/tf\"\nchild-frame=\"base_link\"\n", "c.toml");
  EXPECT_EQ(c.bag.topic, "/tf");
  EXPECT_EQ(c.bag.child_frame, "base_link");
  EXPECT_EQ(c.read_options().bag.child_frame, "base_link");
  const std::string text = config_toml(c, "");
  EXPECT_NE(text.find("\ntopic=\"/tf\"\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\nchild-frame=\"base_link\"\n"), std::string::npos) << text;
  EXPECT_EQ(config_toml(FilterConfig{}, "").find("topic="), std::string::npos);
  try {
    parse_config_toml("topic=\"/drone pose\"\n", "c.toml");
    ADD_FAILURE() << "a topic with a space was read";
  } catch (const InputError& e) {
    EXPECT_STREQ(
        e.what(),
        "c.toml:1: topic: expected a ROS name without spaces or commas, got '/drone pose'");
  }
}

}  // namespace
}  // namespace tsp
