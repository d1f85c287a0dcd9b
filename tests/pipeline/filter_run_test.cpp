// A whole run: the summary's errors against an independent computation
// from the output text and the truth.
#include "pipeline/filter_run.hpp"
#include "run/run_writer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "../filter/test_logs.hpp"

namespace tsp {
namespace {

struct PredictionRow {
  double t, horizon, pe, pn;
};

std::vector<PredictionRow> parse_predictions(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t,horizon,pe,pn,p_ee,p_en,p_nn,source");
  std::vector<PredictionRow> rows;
  char comma;
  double p;
  std::string source;
  PredictionRow r;
  while (in >> r.t >> comma >> r.horizon >> comma >> r.pe >> comma >> r.pn >> comma >> p >> comma >>
             p >> comma >> p >> comma &&
         std::getline(in, source))
    rows.push_back(r);
  return rows;
}

TEST(RunFilter, SummaryErrorsMatchAnIndependentComputationFromTheFiles) {
  sim::Scenario sc;
  sc.duration = 40;
  sc.dropout = 0.05;
  sc.seed = 9;
  const PositionLog log = testing::simulated_log(sc);
  const RunText text = run_filter_text(log, FilterSettings{});
  const FilterRun& run = text.run;
  const std::vector<PredictionRow> rows = parse_predictions(text.predictions_csv);
  ASSERT_EQ(rows.size(), run.predictions);
  // Truth at t + h from the scenario's exact path (arc = speed * t), not
  // from the interpolated log rows the summary uses: they must agree to
  // within the interpolation error of a 20 Hz path.
  const std::vector<double> horizons{0.5, 1, 2, 3};
  for (std::size_t k = 0; k < horizons.size(); ++k) {
    double se = 0;
    std::size_t n = 0;
    for (const PredictionRow& r : rows) {
      if (r.horizon != horizons[k] || r.t + r.horizon > log.rows.back().t) continue;
      const Vec2 truth = sim::path_position(sc, sc.speed * (r.t + r.horizon));
      se += (Vec2(r.pe, r.pn) - truth).squaredNorm();
      ++n;
    }
    EXPECT_EQ(n, run.truth.prediction_count[k]) << "horizon " << horizons[k];
    EXPECT_NEAR(std::sqrt(se / n), run.truth.prediction_rmse[k],
                0.01 * run.truth.prediction_rmse[k])
        << "horizon " << horizons[k];
  }
  // Prediction error grows with the horizon.
  EXPECT_LT(run.truth.prediction_rmse[0], run.truth.prediction_rmse[3]);
}

// Causal: a log cut at time t gives the very same predictions up to t (no
// predictor, no calibration, no choice of auto sees a row after its time).
TEST(RunFilter, PredictionsUpToATimeDoNotDependOnLaterRows) {
  sim::Scenario sc;
  sc.duration = 120;  // five laps of the eight, the lap predictor at work
  sc.seed = 4;
  const PositionLog log = testing::simulated_log(sc);
  PositionLog cut = log;
  const std::size_t keep = 1700;  // 85 s
  cut.rows.resize(keep);
  cut.truth.resize(keep);
  cut.line.resize(keep);
  // R and Q given: by default they are estimated from the whole log,
  // settings like tuned ones, and the cut log would have its own.
  FilterSettings s;
  s.noise_from_log = false;
  s.process_noise_from_log = false;
  const RunText full = run_filter_text(log, s);
  const RunText part = run_filter_text(cut, s);
  ASSERT_GT(part.predictions_csv.size(), 1000u);
  // Every line of the cut run's predictions is the full run's, in order.
  EXPECT_EQ(full.predictions_csv.compare(0, part.predictions_csv.size(), part.predictions_csv), 0);
  EXPECT_EQ(full.track_csv.compare(0, part.track_csv.size(), part.track_csv), 0);
  // And the lap predictor did make some of them.
  EXPECT_NE(part.predictions_csv.find(",lap\n"), std::string::npos);
}

// On a repeated path auto takes the lap predictor once a lap is behind it.
TEST(RunFilter, AutoTakesTheLapPredictorOnARepeatedPath) {
  sim::Scenario sc;
  sc.duration = 150;
  sc.seed = 6;
  const PositionLog log = testing::simulated_log(sc);
  const FilterRun run = run_filter(log, FilterSettings{});
  ASSERT_EQ(run.predictions_by_source.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    const auto& n = run.predictions_by_source[k];
    const double lap = static_cast<double>(n[static_cast<std::size_t>(PredictorKind::Lap)]);
    double all = 0;
    for (std::size_t c : n)
      all += static_cast<double>(c);
    // The first lap (of about 21 s in 150) has no earlier one.
    EXPECT_GT(lap / all, 0.7) << "horizon " << k;
  }
  // And it predicts better than the paper's predictor 2 and 3 s ahead.
  FilterSettings paper;
  paper.predictor = "paper";
  const FilterRun p = run_filter(log, paper);
  for (std::size_t k : {2u, 3u})
    EXPECT_LT(run.truth.prediction_rmse[k], 0.5 * p.truth.prediction_rmse[k]) << k;
}

// The lap predictor on a thread of its own beside the rest (RunThreads::Two,
// what a long log gets) must make the very same files as one thread: it is
// asked at every fix, the forecaster reads back only what it would have
// asked for. Dropouts, a predictor given alone and predictions at every
// third fix are the places a replay goes out of step.
TEST(RunFilter, TwoThreadsWriteTheSameFilesAsOne) {
  sim::Scenario sc;
  sc.duration = 100;  // four laps of the eight
  sc.dropout = 0.05;
  sc.seed = 12;
  const PositionLog log = testing::simulated_log(sc);
  struct Case {
    const char* predictor;
    FilterModel model;
    int every;
  };
  for (const Case c : {Case{"auto", FilterModel::Circle, 1}, Case{"lap", FilterModel::Circle, 1},
                       Case{"auto", FilterModel::Imm, 3}, Case{"paper", FilterModel::Cv, 1}}) {
    FilterSettings s;
    s.predictor = c.predictor;
    s.model = c.model;
    s.predict_every = c.every;
    const RunText one = run_filter_text(log, s, RunThreads::One);
    const RunText two = run_filter_text(log, s, RunThreads::Two);
    SCOPED_TRACE(std::string(c.predictor) + " every " + std::to_string(c.every));
    ASSERT_GT(one.predictions_csv.size(), 10000u);
    EXPECT_TRUE(one.track_csv == two.track_csv);
    EXPECT_TRUE(one.predictions_csv == two.predictions_csv);
    EXPECT_EQ(one.run.predictions, two.run.predictions);
    EXPECT_EQ(one.run.truth.prediction_rmse, two.run.truth.prediction_rmse);
    EXPECT_EQ(one.run.predictions_by_source, two.run.predictions_by_source);
    if (std::string(c.predictor) != "paper") {
      EXPECT_NE(two.predictions_csv.find(",lap\n"), std::string::npos);  // it did replay
    }
  }
}

}  // namespace
}  // namespace tsp
