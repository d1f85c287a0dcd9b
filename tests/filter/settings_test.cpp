#include "filter/settings.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "filter/tracker.hpp"
#include "test_logs.hpp"

namespace tsp {
namespace {

using ::testing::HasSubstr;

TEST(SampleSpan, ParsesSamplesAndSeconds) {
  EXPECT_EQ(SampleSpan::parse("12", "k").samples(0.05), 12);
  EXPECT_EQ(SampleSpan::parse("0.5s", "k").samples(0.05), 10);
  EXPECT_EQ(SampleSpan::parse("0.5s", "k").samples(1.0 / 60), 30);
  EXPECT_EQ(SampleSpan::parse("0.01s", "k").samples(0.1), 1);  // at least one sample
  for (const char* bad : {"", "s", "-3", "2.5", "abc", "0", "1e999s", "3 s"}) {
    try {
      SampleSpan::parse(bad, "baseline");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const ConfigError& e) {
      EXPECT_THAT(e.what(), HasSubstr("baseline"));
    }
  }
}

TEST(Resolve, SecondsBecomeSamplesAtTheLogsMedianInterval) {
  const PositionLog log = testing::circle_log(Vec2(0, 0), 10, 0.3, 20, 10);
  FilterSettings s;  // fit window 2 s, baseline 0.5 s
  const ResolvedSettings rs = resolve(s, log);
  EXPECT_NEAR(rs.median_dt, 0.05, 1e-12);
  EXPECT_EQ(rs.fit.baseline, 10);
  EXPECT_EQ(rs.fit.window, 40 - 2 * 10);  // pairs = positions spanned - 2 baselines
}

TEST(Resolve, WindowShorterThanTwoBaselinesIsAConfigError) {
  const PositionLog log = testing::circle_log(Vec2(0, 0), 10, 0.3, 20, 10);
  FilterSettings s;
  s.fit_window = {3, false};
  s.baseline = {5, false};
  try {
    resolve(s, log);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("fit-window"));
    EXPECT_THAT(e.what(), HasSubstr("11 samples"));
  }
}

TEST(Resolve, LowRateLogStretchesSpansGivenInSecondsButNotInSamples) {
  const PositionLog log = testing::circle_log(Vec2(0, 0), 50, 0.05, 1.0, 120);  // 1 Hz
  const ResolvedSettings rs = resolve(FilterSettings{}, log);  // 2 s window, 0.5 s baseline
  EXPECT_EQ(rs.fit.baseline, 1);
  EXPECT_EQ(rs.fit.window, 2);  // stretched to 4 positions: two pairs
  FilterSettings s;
  s.fit_window = {2, false};
  s.baseline = {1, false};
  EXPECT_THROW(resolve(s, log), ConfigError);
}

// Spans longer than the log are taken over the whole log, said in a
// warning: 1 ns steps once made 2 s two billion samples (bad_alloc after
// 89 s); a span in samples longer than the log alike.
TEST(Resolve, SpansLongerThanTheLogAreTakenOverTheWholeLog) {
  PositionLog log = testing::circle_log(Vec2(0, 0), 10, 0.3, 20, 10);
  log.rows.resize(200);
  for (std::size_t i = 0; i < log.rows.size(); ++i)
    log.rows[i].t = 1e-9 * static_cast<double>(i);
  FilterSettings s;  // fit window 2 s, baseline 0.5 s: 4:1
  s.process_noise_from_log = false;
  const ResolvedSettings rs = resolve(s, log);
  EXPECT_EQ(rs.fit.window + 2 * rs.fit.baseline, 200);  // positions spanned: the log
  EXPECT_EQ(rs.fit.baseline, 50);                       // scaled alike
  EXPECT_EQ(rs.observer.window + 2 * rs.observer.baseline, 200);
  ASSERT_EQ(rs.warnings.size(), 2u);
  EXPECT_THAT(rs.warnings[0], HasSubstr("fit-window 2s is 2e+09 samples"));
  EXPECT_THAT(rs.warnings[0], HasSubstr("are the times in seconds?"));
  EXPECT_THAT(rs.warnings[1], HasSubstr("observation-window"));

  s.fit_window = {1000, false};
  s.baseline = {10, false};
  const ResolvedSettings samples = resolve(s, testing::circle_log(Vec2(0, 0), 10, 0.3, 20, 10));
  EXPECT_EQ(samples.fit.window + 2 * samples.fit.baseline, 201);  // 10 s at 20 Hz: 201 rows
  EXPECT_EQ(samples.fit.baseline, 10);                            // in samples: as given
  EXPECT_EQ(samples.warnings.size(), 1u);
  EXPECT_TRUE(
      resolve(FilterSettings{}, testing::circle_log(Vec2(0, 0), 10, 0.3, 20, 10)).warnings.empty());
}

TEST(Validate, NamesTheSettingOutOfRange) {
  auto message = [](FilterSettings s) {
    try {
      s.validate();
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  FilterSettings s;
  s.max_gap = -1;
  EXPECT_THAT(message(s), HasSubstr("max-gap"));
  s = {};
  s.R(0, 0) = 0;
  EXPECT_THAT(message(s), HasSubstr("r_ee"));
  s = {};
  s.Q(0, 1) = 0.1;  // not symmetric
  EXPECT_THAT(message(s), HasSubstr("q_ee"));
  s = {};
  s.horizons = {1.0, -2.0};
  EXPECT_THAT(message(s), HasSubstr("horizons"));
  s = {};
  s.gate.nis = std::nan("");
  EXPECT_THAT(message(s), HasSubstr("gate"));
  s = {};
  s.q_accel = -1;
  EXPECT_THAT(message(s), HasSubstr("q-accel"));
  s = {};
  s.q_turn = INFINITY;
  EXPECT_THAT(message(s), HasSubstr("q-turn"));
  for (double stay : {0.5, 1.0, 0.2, std::nan("")}) {
    s = {};
    s.imm_stay = stay;
    EXPECT_THAT(message(s), HasSubstr("imm-stay")) << stay;
  }
  EXPECT_EQ(message(FilterSettings{}), "accepted");
}

TEST(FilterModel, NamesReadBack) {
  for (FilterModel m : {FilterModel::Circle, FilterModel::Cv, FilterModel::Ctrv, FilterModel::Imm})
    EXPECT_EQ(parse_filter_model(to_string(m)), m);
  EXPECT_EQ(std::string(to_string(FilterModel::Ctrv)), "ctrv");
  EXPECT_THROW(parse_filter_model("kalman"), ConfigError);
}

TEST(PaperSettings, IsThePaperLiterally) {
  const FilterSettings p = paper_settings();
  EXPECT_EQ(p.baseline.value, 1);
  EXPECT_FALSE(p.baseline.seconds);
  EXPECT_EQ(p.heading, HeadingFrom::LastDifference);
  EXPECT_EQ(p.fit_source, FitSource::Measurements);
}

}  // namespace
}  // namespace tsp
