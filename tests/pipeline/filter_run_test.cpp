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
  while (in >> r.t >> comma >> r.horizon >> comma >> r.pe >> comma >> r.pn >> comma >> p >>
         comma >> p >> comma >> p >> comma && std::getline(in, source))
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

}  // namespace
}  // namespace tsp
