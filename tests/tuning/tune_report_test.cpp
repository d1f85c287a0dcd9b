// Tests of what tsp-tune writes about a tune: the table's rows and the
// config header, for a result made up here, checked against the numbers
// put in.

#include "tuning/tune_report.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "../support/csv_table.hpp"

namespace {

using tsp::tuning::Candidate;
using tsp::tuning::Objective;
using tsp::tuning::TuneResult;

TuneResult made_up_result() {
  TuneResult r;
  Candidate start;
  start.stage = "start";
  start.window = {2.0, true};
  start.baseline = {0.5, true};
  start.window_samples = 40;
  start.baseline_samples = 10;
  start.train = 1.5;
  start.held_out = 1.75;
  Candidate grid = start;
  grid.stage = "grid";
  grid.window = {3.0, true};
  grid.window_samples = 60;
  grid.settings.Q << 0.5, 0.125, 0.125, 2.0;
  grid.settings.R << 0.25, 0.0, 0.0, 0.3125;
  grid.train = 1.25;
  grid.held_out = 1.375;
  grid.iterations = 17;
  grid.seconds = 0.25;
  r.table = {start, grid};
  r.chosen = 1;
  r.settings = grid.settings;
  r.held_out_scheme = "2-fold time blocks of one log";
  return r;
}

TEST(TuneReport, TableHasARowPerCandidateWithTheChosenMarked) {
  const tsp::testing::Csv t = tsp::testing::parse_csv(tsp::tuning::table_csv(made_up_result()));
  EXPECT_EQ(t.header, (std::vector<std::string>{"stage",
                                                "window",
                                                "baseline",
                                                "window_samples",
                                                "baseline_samples",
                                                "observation_window",
                                                "q_ee",
                                                "q_en",
                                                "q_nn",
                                                "r_ee",
                                                "r_en",
                                                "r_nn",
                                                "p0_ee",
                                                "p0_nn",
                                                "train",
                                                "held_out",
                                                "iterations",
                                                "seconds",
                                                "starts",
                                                "start_won",
                                                "at_bound",
                                                "chosen",
                                                "failed"}));
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.cell(0, "stage"), "start");
  EXPECT_EQ(t.cell(0, "chosen"), "0");
  EXPECT_EQ(t.cell(1, "stage"), "grid");
  EXPECT_EQ(t.cell(1, "window"), "3s");
  EXPECT_EQ(t.cell(1, "window_samples"), "60");
  EXPECT_EQ(t.num(1, "q_en"), 0.125);
  EXPECT_EQ(t.num(1, "q_nn"), 2.0);
  EXPECT_EQ(t.num(1, "r_nn"), 0.3125);
  EXPECT_EQ(t.num(1, "held_out"), 1.375);
  EXPECT_EQ(t.cell(1, "iterations"), "17");
  EXPECT_EQ(t.cell(1, "seconds"), "0.250");
  EXPECT_EQ(t.cell(1, "chosen"), "1");
}

TEST(TuneReport, HeaderNamesTheDataTheObjectiveTheScoresAndTheUse) {
  tsp::PositionLog a, b;
  a.path = "a.csv";
  a.rows.resize(3);
  b.path = "logs/b.csv";
  b.rows.resize(5);
  tsp::tuning::TuneOptions o;
  o.objective = Objective::Prediction;
  o.horizon = 2.0;
  const std::vector<std::string> lines =
      tsp::testing::lines_of(tsp::tuning::config_header({a, b}, o, made_up_result(), "tuned.toml"));
  ASSERT_EQ(lines.size(), 6u);
  EXPECT_EQ(lines[0], "tsp-tune settings, tuned on a.csv (3 rows), logs/b.csv (5 rows)");
  EXPECT_EQ(lines[1].rfind("objective: prediction (RMSE of the predicted position 2 s ahead", 0),
            0u)
      << lines[1];
  EXPECT_EQ(lines[2],
            "held-out score (2-fold time blocks of one log): starting config 1.75, tuned 1.375; "
            "train 1.25");
  EXPECT_EQ(lines[3], "chosen: fit-window 3s, baseline 0.5s, the best held-out of 1 candidates");
  EXPECT_EQ(lines[5], "use it with: tsp-filter LOG -o OUTDIR --config tuned.toml");
}

TEST(TuneReport, MatrixOnOneLine) {
  tsp::Mat2 M;
  M << 0.262, 0.0, 0.0, 12345.678;
  EXPECT_EQ(tsp::tuning::matrix_text(M), "[0.262 0; 0 1.235e+04]");
}

}  // namespace
