// A run of ten million rows keeps its accuracy (issue 11, item 6). Its
// own program, labelled `large`: 1.4 GB and a minute on a busy 2-core
// machine, too much for the sanitized run (scripts/sanitize skips it).
#include <gtest/gtest.h>

#include <random>

#include "checked_rows.hpp"
#include "pipeline/filter_run.hpp"

namespace tsp {
namespace {

using testing::CheckedRows;
using testing::rmse;

// Ten million rows (a 20 Hz logger for 5.8 days, times up to 5e5 s): the
// last hundred thousand rows are filtered as well as the first, so nothing
// accumulates (times, fits, the predictor's records, the gate's window).
TEST(RunProperties, TenMillionRowsKeepTheirAccuracy) {
  const std::size_t n = 10'000'000, part = 100'000;
  const double rate = 20, r = 20, w = 0.25, sigma = 0.3;  // 5 m/s on a 20 m circle
  std::mt19937_64 rng(11);
  std::normal_distribution<> noise(0, sigma);
  PositionLog log;
  log.path = "ten million rows";
  log.rows.resize(n);
  log.truth.resize(n);
  log.line.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    Measurement& m = log.rows[k];
    m.t = k / rate;
    log.truth[k] = Vec2(r * std::cos(w * m.t), r * std::sin(w * m.t));
    m.z = log.truth[k] + Vec2(noise(rng), noise(rng));
    log.line[k] = k + 2;
  }
  FilterSettings s;
  s.horizons = {1.0};
  CheckedRows first, last;
  // The run's rows in two windows only: the whole track would be 1 GB more.
  struct Windows : RunRows {
    CheckedRows &first, &last;
    std::size_t i = 0, n, part;
    Windows(CheckedRows& a, CheckedRows& b, std::size_t rows, std::size_t window)
        : first(a), last(b), n(rows), part(window) {}
    void track(const TrackPoint<double>& p) override {
      if (i < part) first.track(p);
      if (i >= n - part) last.track(p);
      ++i;
    }
    void prediction(const Prediction& p) override {
      if (i <= part) first.prediction(p);
      if (i > n - part) last.prediction(p);
    }
  } windows(first, last, n, part);
  const FilterRun run = run_filter(log, s, &windows);
  EXPECT_EQ(run.stats.rows, n);
  for (const std::string& f : first.faults)
    ADD_FAILURE() << "first rows: " << f;
  for (const std::string& f : last.faults)
    ADD_FAILURE() << "last rows: " << f;
  const double early = rmse(first, log, 1000, part), late = rmse(last, log, n - part, n);
  EXPECT_LT(early, sigma);
  EXPECT_NEAR(late, early, 0.05 * early);
  EXPECT_NEAR(run.truth.filtered_rmse, early, 0.05 * early);
}

}  // namespace
}  // namespace tsp
