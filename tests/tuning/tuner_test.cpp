// The tuner against independent computations: finite differences of its
// objective, the noise a simulation used, a brute-force grid scored by
// tsp-filter's own pipeline, and the likelihood on logs it never saw.

#include "tuning/tuner.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <random>

#include "../filter/test_logs.hpp"
#include "../support/test_paths.hpp"
#include "core/error.hpp"
#include "filter/measurement_noise.hpp"
#include "filter/model_bank.hpp"
#include "io/position_log_reader.hpp"
#include "pipeline/filter_run.hpp"
#include "tuning/tune_report.hpp"

namespace tsp::tuning {
namespace {

// The settings with R and Q as given: these tests start from a stated R
// and Q (the default estimates them from the log, EstimateNoise and the
// test below, and match_process_noise).
FilterSettings given_r() {
  FilterSettings s;
  s.noise_from_log = false;
  s.process_noise_from_log = false;
  return s;
}

using testing::simulated_log;

// One candidate: fit-window 2 s, baseline 0.5 s, no refinement.
TuneOptions one_candidate() {
  TuneOptions o;
  o.refine = false;
  o.windows = {2};
  o.baselines = {0.5};
  return o;
}

sim::Scenario eight(double duration = 60, std::uint64_t seed = 1) {
  sim::Scenario sc;  // gerono, 20 m, 4.5 m/s, 20 Hz, sigma 0.5 m
  sc.duration = duration;
  sc.seed = seed;
  return sc;
}

// A straight line at constant velocity, noise sigma_e, sigma_n per axis.
PositionLog straight_line(double sigma_e, double sigma_n, double rate, double duration) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> gauss(0.0, 1.0);
  PositionLog log;
  log.path = "line";
  const Vec2 p0(-30, 12), v(3.0, -1.5);
  for (int k = 0; k < static_cast<int>(duration * rate); ++k) {
    Measurement m;
    m.t = k / rate;
    const Vec2 truth = p0 + v * m.t;
    m.z = truth + Vec2(sigma_e * gauss(rng), sigma_n * gauss(rng));
    log.rows.push_back(m);
    log.truth.push_back(truth);
    log.line.push_back(log.rows.size());
  }
  return log;
}

// 1/2 mean(nis + log det S) over updated rows, from the Tracker's own output.
double nll_from_tracker(const PositionLog& log, const FilterSettings& s) {
  Tracker<double> tracker(resolve(s, log), NoiseModel<double>::from(s));
  double sum = 0;
  std::size_t n = 0;
  for (const Measurement& m : log.rows) {
    const TrackPoint<double>& p = tracker.step(m);
    if (p.status != TrackStatus::Updated) continue;
    sum += 0.5 * (p.nis + std::log(p.S.determinant()));
    ++n;
  }
  return sum / static_cast<double>(n);
}

void expect_gradient_matches_central_differences(const TuningProblem& problem,
                                                 std::vector<double> theta) {
  std::vector<double> gradient;
  const double f = problem.evaluate(theta, &gradient);
  ASSERT_TRUE(std::isfinite(f));
  ASSERT_EQ(gradient.size(), theta.size());
  EXPECT_NEAR(problem.evaluate(theta), f, 1e-12 * std::abs(f));
  const double h = 1e-5;
  for (std::size_t i = 0; i < theta.size(); ++i) {
    std::vector<double> up = theta, down = theta;
    up[i] += h;
    down[i] -= h;
    const double fd = (problem.evaluate(up) - problem.evaluate(down)) / (2 * h);
    EXPECT_NE(gradient[i], 0.0) << "parameter " << i;
    EXPECT_NEAR(gradient[i], fd, 1e-5 * std::abs(fd) + 1e-8) << "parameter " << i;
  }
}

TEST(TuningProblem, LikelihoodGradientMatchesCentralDifferences) {
  const PositionLog log = simulated_log(eight(20));
  const TuningProblem diagonal({&log}, given_r(), Objective::Likelihood,
                               NoiseParameters::for_matrices(true, true, false));
  expect_gradient_matches_central_differences(diagonal, {-0.3, 0.2, -0.9, -0.5});
  const TuningProblem full({&log}, given_r(), Objective::Likelihood,
                           NoiseParameters::for_matrices(true, true, true));
  expect_gradient_matches_central_differences(full, {-0.3, 0.2, 0.1, -0.9, -0.5, -0.05});
}

TEST(TuningProblem, TruthRmseGradientMatchesCentralDifferences) {
  const PositionLog log = simulated_log(eight(20));
  const TuningProblem problem({&log}, given_r(), Objective::TruthRmse,
                              NoiseParameters::for_matrices(true, false, false));
  expect_gradient_matches_central_differences(problem, {-0.4, 0.3});
}

TEST(TuningProblem, PredictionGradientMatchesCentralDifferences) {
  const PositionLog log = simulated_log(eight(20));
  const TuningProblem problem({&log}, given_r(), Objective::Prediction,
                              NoiseParameters::for_matrices(true, false, false), 1.0);
  expect_gradient_matches_central_differences(problem, {-0.4, 0.3});
}

// The truth objectives are tsp-filter's own figures (summary.json), from its pipeline.
TEST(TuningProblem, TruthObjectivesAreTheFiltersErrorsAgainstTruth) {
  sim::Scenario sc = eight(30);
  sc.dropout = 0.05;
  sc.jitter = 0.005;
  const PositionLog log = simulated_log(sc);
  FilterSettings s = given_r();
  s.Q = Mat2{{0.5, 0}, {0, 0.8}};
  s.horizons = {1.5};
  s.predictor = "paper";  // the one tsp-tune's prediction objective runs on Jets
  const TruthErrors e = run_filter(log, s).truth;
  const NoiseParameters q_only = NoiseParameters::for_matrices(true, false, false);
  const TuningProblem rmse({&log}, s, Objective::TruthRmse, q_only);
  EXPECT_NEAR(rmse.evaluate(rmse.initial()), e.filtered_rmse, 1e-9);
  const TuningProblem prediction({&log}, s, Objective::Prediction, q_only, 1.5);
  EXPECT_NEAR(prediction.evaluate(prediction.initial()), e.prediction_rmse[0], 1e-9);
  EXPECT_EQ(prediction.terms(0), e.prediction_count[0]);
}

// For predictors other than the paper's the prediction objective is
// tsp-filter's own run: its figure at the start is the summary's.
TEST(TuningProblem, PredictionObjectiveOfOtherPredictorsIsTheWholeRunsError) {
  const PositionLog log = simulated_log(eight(60));
  for (const char* predictor : {"cv", "lap", "auto"}) {
    FilterSettings s = given_r();
    s.predictor = predictor;
    s.horizons = {2.0};
    const TruthErrors e = run_filter(log, s).truth;
    const TuningProblem p({&log}, s, Objective::Prediction,
                          NoiseParameters::for_matrices(true, false, false), 2.0);
    EXPECT_NEAR(p.evaluate(p.initial()), e.prediction_rmse[0], 1e-12) << predictor;
    EXPECT_EQ(p.terms(0), e.prediction_count[0]) << predictor;
  }
}

TEST(TuningProblem, ObjectiveAtTheStartIsTheTrackersLikelihood) {
  const PositionLog log = simulated_log(eight(20));
  FilterSettings s = given_r();
  s.Q = Mat2{{0.5, 0}, {0, 0.8}};
  s.P0 = Mat2{{4.0, 0}, {0, 4.0}};  // a restart's covariance, not R: kept while tuning
  const TuningProblem problem({&log}, s, Objective::Likelihood,
                              NoiseParameters::for_matrices(true, true, false));
  EXPECT_NEAR(problem.evaluate(problem.initial()), nll_from_tracker(log, s), 1e-10);
}

// Maximum likelihood where the model matches the data: R within 10%.
TEST(TuningProblem, LikelihoodRecoversROnTheCircle) {
  sim::Scenario sc;
  sc.shape = sim::Shape::Circle;  // the paper's case: radius 20 m at 4.5 m/s
  sc.duration = 60;
  sc.sigma = 0.5;
  const PositionLog log = simulated_log(sc);
  FilterSettings start = given_r();
  start.R = Mat2::Identity() * 1.0;  // four times the truth
  const TuningProblem problem({&log}, start, Objective::Likelihood,
                              NoiseParameters::for_matrices(true, true, false));
  const FilterSettings tuned = problem.settings_for(problem.solve(problem.initial()).theta);
  const double r = sc.sigma * sc.sigma;
  EXPECT_NEAR(tuned.R(0, 0), r, 0.1 * r);
  EXPECT_NEAR(tuned.R(1, 1), r, 0.1 * r);
}

TEST(TuningProblem, LikelihoodRecoversDifferentRPerAxisOnAStraightLine) {
  const double se = 0.3, sn = 0.6;
  const PositionLog log = straight_line(se, sn, 20, 60);
  const TuningProblem problem({&log}, given_r(), Objective::Likelihood,
                              NoiseParameters::for_matrices(true, true, false));
  const FilterSettings tuned = problem.settings_for(problem.solve(problem.initial()).theta);
  EXPECT_NEAR(tuned.R(0, 0), se * se, 0.1 * se * se);
  EXPECT_NEAR(tuned.R(1, 1), sn * sn, 0.1 * sn * sn);
  EXPECT_EQ(tuned.R(0, 1), 0.0);
}

TEST(TuningProblem, FullCovarianceRecoversACorrelatedR) {
  // Noise along a diagonal: R = U diag(0.36, 0.04) U^T, U a 45-degree turn.
  PositionLog log = straight_line(0.6, 0.2, 20, 60);
  const double c = std::sqrt(0.5);
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    const Vec2 e = log.rows[i].z - log.truth[i];
    log.rows[i].z = log.truth[i] + Vec2(c * e.x() - c * e.y(), c * e.x() + c * e.y());
  }
  const TuningProblem problem({&log}, given_r(), Objective::Likelihood,
                              NoiseParameters::for_matrices(true, true, true));
  const FilterSettings tuned = problem.settings_for(problem.solve(problem.initial()).theta);
  EXPECT_NEAR(tuned.R(0, 0), 0.20, 0.02);
  EXPECT_NEAR(tuned.R(1, 1), 0.20, 0.02);
  EXPECT_NEAR(tuned.R(0, 1), 0.16, 0.02);
}

// Against truth: the Ceres optimum against a brute-force grid over the same
// Q, both scored by tsp-filter's pipeline (run_filter), not by the tuner.
TEST(TuningProblem, TruthRmseIsWithinTwoPercentOfABruteForceGrid) {
  const PositionLog log = simulated_log(eight(40));
  const FilterSettings start = given_r();
  const TuningProblem problem({&log}, start, Objective::TruthRmse,
                              NoiseParameters::for_matrices(true, false, false));
  const FilterSettings tuned = problem.settings_for(problem.solve(problem.initial()).theta);
  const double tuned_rmse = run_filter(log, tuned).truth.filtered_rmse;

  double grid_best = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= 16; ++i)
    for (int j = 0; j <= 16; ++j) {
      FilterSettings s = start;
      s.Q = Mat2{{std::pow(10.0, -2 + i * 0.1875), 0}, {0, std::pow(10.0, -2 + j * 0.1875)}};
      grid_best = std::min(grid_best, run_filter(log, s).truth.filtered_rmse);
    }
  EXPECT_LE(tuned_rmse, 1.02 * grid_best) << "grid best " << grid_best;
  EXPECT_LT(tuned_rmse, run_filter(log, start).truth.filtered_rmse);
}

// ------------------------------------------------------------ the model bank

// The free slots of the bank's noise are R's diagonal, then q-accel (and
// q-turn): slot order. Gradients through the model's own filter on Jets.
TEST(TuningProblem, ModelBankGradientsMatchCentralDifferences) {
  sim::Scenario sc = eight(20);
  sc.dropout = 0.05;
  const PositionLog log = simulated_log(sc);
  for (FilterModel m : {FilterModel::Cv, FilterModel::Ctrv, FilterModel::Imm}) {
    SCOPED_TRACE(to_string(m));
    FilterSettings s = given_r();
    s.model = m;
    const NoiseParameters all = NoiseParameters::for_model(m, true, true, false);
    const TuningProblem likelihood({&log}, s, Objective::Likelihood, all);
    std::vector<double> theta{-0.9, -0.5, 0.3};
    if (m != FilterModel::Cv) theta.push_back(-1.2);
    ASSERT_EQ(likelihood.initial().size(), theta.size());
    expect_gradient_matches_central_differences(likelihood, theta);
    const TuningProblem rmse({&log}, s, Objective::TruthRmse,
                             NoiseParameters::for_model(m, true, false, false));
    theta.erase(theta.begin(), theta.begin() + 2);
    expect_gradient_matches_central_differences(rmse, theta);
  }
}

// At the start the objectives are the Tracker's own: its innovations'
// likelihood, its error against truth (the IMM's likelihood is its
// mixture's, not its track's innovation's, so CV and CTRV here).
TEST(TuningProblem, ModelBankObjectivesAtTheStartAreTheTrackersOwn) {
  const PositionLog log = simulated_log(eight(20));
  for (FilterModel m : {FilterModel::Cv, FilterModel::Ctrv}) {
    FilterSettings s = given_r();
    s.model = m;
    s.q_accel = 0.7;
    s.q_turn = 0.3;
    double nll = 0, se = 0;
    std::size_t n = 0, compared = 0;
    with_tracker(resolve(s, log), NoiseModel<double>::from(s), [&](auto& tracker) {
      for (std::size_t i = 0; i < log.rows.size(); ++i) {
        const TrackPoint<double>& p = tracker.step(log.rows[i]);
        if (p.status == TrackStatus::Updated) {
          nll += 0.5 * (p.nis + std::log(p.S.determinant()));
          ++n;
        }
        se += (p.belief.x - log.truth[i]).squaredNorm();
        ++compared;
      }
    });
    const TuningProblem likelihood({&log}, s, Objective::Likelihood,
                                   NoiseParameters::for_model(m, true, true, false));
    EXPECT_NEAR(likelihood.evaluate(likelihood.initial()), nll / n, 1e-10) << to_string(m);
    const TuningProblem rmse({&log}, s, Objective::TruthRmse,
                             NoiseParameters::for_model(m, true, false, false));
    EXPECT_NEAR(rmse.evaluate(rmse.initial()), std::sqrt(se / compared), 1e-10) << to_string(m);
  }
}

// Maximum likelihood with the model that made the data (a line at constant
// velocity, different noise per axis): R within 10%, through the whole tune.
TEST(Tune, TheCvModelRecoversROnAConstantVelocityLog) {
  const double se = 0.3, sn = 0.6;
  const PositionLog log = straight_line(se, sn, 20, 60);
  FilterSettings start = given_r();
  start.model = FilterModel::Cv;
  start.R = Mat2::Identity();  // 11x and 2.8x the truth
  const TuneResult r = tune({log}, start, TuneOptions{});
  ASSERT_EQ(r.table.size(), 2u) << "no grid: the start and one tuned candidate";
  EXPECT_EQ(r.table[1].stage, "tuned");
  EXPECT_EQ(r.chosen, 1u);
  EXPECT_EQ(r.settings.model, FilterModel::Cv);
  EXPECT_NEAR(r.settings.R(0, 0), se * se, 0.1 * se * se);
  EXPECT_NEAR(r.settings.R(1, 1), sn * sn, 0.1 * sn * sn);
  EXPECT_EQ(r.settings.R(0, 1), 0.0);
  EXPECT_LT(r.settings.q_accel, start.q_accel) << "a straight line needs little noise";
  EXPECT_EQ(r.settings.Q, start.Q) << "the paper's Q is not the bank's";
  EXPECT_LT(r.table[1].held_out, r.table[0].held_out);
}

// By default the tune starts from R estimated from the log's positions,
// and the config it gives states that R.
TEST(TuningProblem, StartsFromTheNoiseTheLogsPositionsShow) {
  const PositionLog log = simulated_log(eight(30));
  const TuningProblem problem({&log}, FilterSettings{}, Objective::Likelihood,
                              NoiseParameters::for_matrices(true, true, false));
  const FilterSettings start = problem.settings_for(problem.initial());
  EXPECT_FALSE(start.noise_from_log);
  // To rounding: the start goes through the solver's parameters and back.
  EXPECT_TRUE(start.R.isApprox(estimate_noise(log).R, 1e-12)) << start.R;
  // The eight's 0.5 m, to what 600 rows can tell (EstimateNoise's tests
  // hold 10% on 4000).
  EXPECT_NEAR(std::sqrt(start.R(0, 0)), 0.5, 0.075);
}

// ------------------------------------------------------------------ tune

TEST(Tune, ImprovesTheHeldOutLikelihoodOnAFigureOfEight) {
  const PositionLog log = simulated_log(eight(60));
  TuneOptions options;
  const TuneResult r = tune({log}, given_r(), options);
  ASSERT_GE(r.table.size(), 2u);
  EXPECT_EQ(r.table[0].stage, "start");
  EXPECT_NE(r.chosen, 0u);
  EXPECT_LT(r.table[r.chosen].held_out, r.table[0].held_out);
  for (const Candidate& c : r.table) {
    if (c.stage != "start") {
      EXPECT_GE(c.held_out, r.table[r.chosen].held_out);
    }
  }
  EXPECT_EQ(r.settings.fit_source, FitSource::Measurements);

  // The refinement: midpoints to the grid neighbours of the best grid row
  // (past an end, 0.75x or 1.5x), one axis at a time, where the window holds
  // 2 baselines + 2 samples at 20 Hz.
  std::size_t best_grid = 0;
  for (std::size_t i = 1; i < r.table.size(); ++i)
    if (r.table[i].stage == "grid" &&
        (best_grid == 0 || r.table[i].held_out < r.table[best_grid].held_out))
      best_grid = i;
  const auto neighbours = [](const std::vector<double>& grid, double v) {
    const auto at = std::find(grid.begin(), grid.end(), v) - grid.begin();
    const double lower = at > 0 ? (grid[at - 1] + v) / 2 : 0.75 * v;
    const double upper = at + 1 < static_cast<long>(grid.size()) ? (grid[at + 1] + v) / 2 : 1.5 * v;
    return std::vector<double>{lower, upper};
  };
  const double w0 = r.table[best_grid].window.value, b0 = r.table[best_grid].baseline.value;
  std::vector<std::pair<double, double>> expected, refined;
  const auto valid = [](double w, double b) {
    return std::lround(w * 20) >= 2 * std::lround(b * 20) + 2;
  };
  for (double w : neighbours(options.windows, w0))
    if (valid(w, b0)) expected.emplace_back(w, b0);
  for (double b : neighbours(options.baselines, b0))
    if (valid(w0, b)) expected.emplace_back(w0, b);
  for (const Candidate& c : r.table)
    if (c.stage == "refine") refined.emplace_back(c.window.value, c.baseline.value);
  EXPECT_EQ(refined, expected);

  // On a log it never saw (another seed), scored by the Tracker's own output.
  const PositionLog unseen = simulated_log(eight(60, 2));
  EXPECT_LT(nll_from_tracker(unseen, r.settings), nll_from_tracker(unseen, given_r()));
  EXPECT_LT(run_filter(unseen, r.settings).truth.filtered_rmse,
            run_filter(unseen, given_r()).truth.filtered_rmse);
}

TEST(Tune, LeavesOneLogOutWithSeveralLogs) {
  const std::vector<PositionLog> logs{simulated_log(eight(30, 1)), simulated_log(eight(30, 2)),
                                      simulated_log(eight(30, 3))};
  TuneOptions options;
  options.refine = false;
  options.objective = Objective::TruthRmse;
  const TuneResult r = tune(logs, given_r(), options);
  EXPECT_EQ(r.held_out_scheme, "leave-one-log-out over 3 logs");
  EXPECT_LT(r.table[r.chosen].held_out, r.table[0].held_out);
  EXPECT_LE(r.chosen_truth_rmse, r.start_truth_rmse);
  EXPECT_EQ(r.settings.R, given_r().R) << "against truth R stays as given";
}

TEST(Tune, ImprovesTheHeldOutPredictionError) {
  TuneOptions options;
  options.objective = Objective::Prediction;
  options.horizon = 1.0;
  // The whole run per evaluation (predictor auto): one start and the start's
  // observation window keep it to a test's time (both are tested below).
  options.starts = 1;
  options.observation_windows = {2.0};
  const TuneResult r = tune({simulated_log(eight(60))}, given_r(), options);
  EXPECT_LT(r.table[r.chosen].held_out, r.table[0].held_out);
  EXPECT_EQ(r.settings.R, given_r().R);
}

TEST(Tune, KeepsTheGateItWasGiven) {
  FilterSettings start = given_r();
  start.gate.nis = 13.8;
  start.gate.probability = 0.99;
  start.gate.max_speed = 9;
  start.gate.fence = {Vec2(-100, -100), Vec2(100, 100), true};
  start.fit_source = FitSource::Filtered;
  TuneOptions options = one_candidate();
  const TuneResult r = tune({simulated_log(eight(30))}, start, options);
  EXPECT_EQ(r.settings.gate.nis, 13.8);
  EXPECT_EQ(r.settings.gate.probability, 0.99);
  EXPECT_EQ(r.settings.gate.max_speed, 9);
  EXPECT_TRUE(r.settings.gate.fence.on);
  EXPECT_EQ(r.settings.fit_source, FitSource::Measurements);
}

TEST(Tune, RefusesALogTooShortForTheWindows) {
  TuneOptions options;
  options.windows = {3};
  // 8 s at 20 Hz, two blocks of 80 rows: fewer than 3 windows of 60 each.
  EXPECT_THROW(tune({simulated_log(eight(8))}, given_r(), options), InputError);
  options.windows = {1};
  options.baselines = {0.25};
  EXPECT_NO_THROW(tune({simulated_log(eight(8))}, given_r(), options));
}

TEST(Tune, RefusesAGridWithNoWindowOfTwoBaselines) {
  TuneOptions options;
  options.windows = {1.5};
  options.baselines = {1.0};  // 30 < 2 x 20 + 2 samples at 20 Hz
  EXPECT_THROW(tune({simulated_log(eight(30))}, given_r(), options), ConfigError);
}

TEST(Tune, LeavesRAloneWhenEveryRowHasItsOwnNoise) {
  PositionLog log = simulated_log(eight(30));
  for (Measurement& m : log.rows) {
    m.has_noise = true;
    m.R = Mat2::Identity() * 0.25;
  }
  log.has_noise = true;
  FilterSettings start = given_r();
  start.R = Mat2::Identity() * 7;  // used by no row
  TuneOptions options;
  options.refine = false;
  const TuneResult r = tune({log}, start, options);
  EXPECT_EQ(r.settings.R, start.R);
  EXPECT_NE(r.settings.Q, start.Q);
}

TEST(Tune, RefusesTruthRmseWithoutTruth) {
  PositionLog log = simulated_log(eight(20));
  log.truth.clear();
  TuneOptions options;
  options.objective = Objective::TruthRmse;
  EXPECT_THROW(tune({log}, given_r(), options), ConfigError);
}

// On the real racing laps (../shared, skipped without it) the likelihood
// ran R to zero in one grid candidate and stopped the whole tune; a failed
// candidate is now kept with its reason and skipped, and R is held at the
// noise estimate's lower limit: no candidate fails, some end on the bound,
// and the tune beats the start held-out.
TEST(Tune, HoldsRAtItsBoundAndGoesOnOnTheRealRacingLaps) {
  const std::string path = std::string(TSP_REAL_DATA_DIR) + "/uzh-fpv/indoor_forward_3.csv";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " absent";
  const ColumnMap columns{.t = "timestamp", .pe = "tx", .pn = "ty", .ignore_unknown = true};
  PositionLog log = read_position_log(path, columns);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 0.3);
  log.truth.clear();
  for (Measurement& m : log.rows) {
    log.truth.push_back(m.z);
    m.z += Vec2(n(rng), n(rng));
  }
  TuneOptions options;
  options.tune_r = true;  // by default the noise estimate stays (KeepsTheNoiseEstimate...)
  const TuneResult r = tune({log}, FilterSettings{}, options);
  std::size_t failed = 0, bounded = 0;
  for (const Candidate& c : r.table) {
    failed += !c.failed.empty();
    bounded += std::find(c.at_bound.begin(), c.at_bound.end(), kRee) != c.at_bound.end();
  }
  EXPECT_EQ(failed, 0u);
  EXPECT_GT(bounded, 0u) << "the likelihood still pulls R below the measured noise";
  EXPECT_TRUE(std::isfinite(r.table[r.chosen].held_out));
  EXPECT_LT(r.table[r.chosen].held_out, r.table[0].held_out);
  const std::string csv = table_csv(r);
  EXPECT_NE(csv.find(",at_bound,chosen,failed\n"), std::string::npos);
  EXPECT_NE(csv.find(",r_ee"), std::string::npos) << csv;
}

// The default keeps R where the log's noise estimate puts it (the
// likelihood's own R is biased low on real laps) and says so; --tune-r
// tunes it from there.
TEST(Tune, KeepsTheNoiseEstimateAsRUnlessAskedToTuneIt) {
  const PositionLog log = simulated_log(eight(40));
  TuneOptions options = one_candidate();
  const TuneResult kept = tune({log}, FilterSettings{}, options);
  EXPECT_TRUE(kept.r_from_estimate);
  ASSERT_FALSE(kept.kept_start);
  EXPECT_TRUE(kept.settings.R.isApprox(estimate_noise(log).R, 1e-12)) << kept.settings.R;
  EXPECT_NE(config_header({log}, options, kept, "t.toml").find("R: the logs' noise estimate"),
            std::string::npos);

  options.tune_r = true;
  const TuneResult tuned = tune({log}, FilterSettings{}, options);
  EXPECT_FALSE(tuned.r_from_estimate);
  EXPECT_GT((tuned.settings.R - estimate_noise(log).R).norm(), 1e-4) << "R should move";

  // An R given is the user's start, tuned as before.
  options.tune_r = false;
  EXPECT_FALSE(tune({log}, given_r(), options).r_from_estimate);
}

// Q = q I by default: one slot for both axes, at the q a 1-D grid of the
// per-axis problem along Q = q I finds (an independent path: two free
// slots set equal by the test, not tied by the parameters).
TEST(Tune, TunesOneQForBothAxesAtTheIsotropicOptimum) {
  const PositionLog log = simulated_log(eight(40));
  TuneOptions options = one_candidate();
  const TuneResult r = tune({log}, given_r(), options);
  ASSERT_EQ(r.table.size(), 2u);
  const Mat2 Q = r.table[1].settings.Q;
  EXPECT_EQ(Q(0, 0), Q(1, 1));
  EXPECT_EQ(Q(0, 1), 0.0);

  FilterSettings s = given_r();
  s.fit_window = {2, true};
  s.baseline = {0.5, true};
  const std::vector<PositionLog> blocks = time_blocks(log, options.folds);  // as the tune's pieces
  const TuningProblem per_axis({&blocks[0], &blocks[1]}, s, Objective::Likelihood,
                               NoiseParameters::for_matrices(true, false, false), 1.0,
                               /*robust=*/true);  // as the tune builds it
  double best_q = 0, best = HUGE_VAL;
  for (double lq = std::log(0.01); lq < std::log(20.0); lq += 0.01) {
    const double f = per_axis.evaluate({0.5 * lq, 0.5 * lq});
    if (f < best) best = f, best_q = std::exp(lq);
  }
  EXPECT_NEAR(std::log(Q(0, 0)), std::log(best_q), 0.02) << Q(0, 0) << " vs grid " << best_q;

  // Per axis on request: two values.
  options.q_per_axis = true;
  const TuneResult two = tune({log}, given_r(), options);
  EXPECT_NE(two.table[1].settings.Q(0, 0), two.table[1].settings.Q(1, 1));
}

TEST(Tune, SaysSoWhenTheLikelihoodHasNoMaximum) {
  // Noiseless measurements: the likelihood grows without bound as R -> 0.
  PositionLog log = straight_line(0, 0, 20, 30);
  EXPECT_THROW(tune({log}, given_r(), TuneOptions{}), SolverError);
}

TEST(Tune, RefusesBadOptions) {
  const PositionLog log = simulated_log(eight(20));
  TuneOptions options;
  options.folds = 1;
  EXPECT_THROW(tune({log}, given_r(), options), ConfigError);
  options = TuneOptions{};
  options.windows = {};
  EXPECT_THROW(tune({log}, given_r(), options), ConfigError);
  options = TuneOptions{};
  options.baselines = {-0.5};
  EXPECT_THROW(tune({log}, given_r(), options), ConfigError);
  EXPECT_THROW(tune({}, given_r(), TuneOptions{}), ConfigError);
}

// ------------------------------------------------- bounds, starts, the start kept

// A zigzag the circle model cannot follow (1.5 Hz wiggles of 1.5 m on a
// straight line), with 2 cm of noise: the likelihood explains the mismatch
// with Q and runs R towards zero.
PositionLog zigzag(double sigma = 0.02, double duration = 40) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> gauss(0.0, sigma);
  PositionLog log;
  log.path = "zigzag";
  for (int k = 0; k < static_cast<int>(duration * 20); ++k) {
    Measurement m;
    m.t = k / 20.0;
    const double w = 2 * M_PI * 1.5 * m.t;
    const Vec2 truth(3.0 * m.t + 1.5 * std::cos(1.3 * w), 1.5 * std::sin(w));
    m.z = truth + Vec2(gauss(rng), gauss(rng));
    log.rows.push_back(m);
    log.truth.push_back(truth);
    log.line.push_back(log.rows.size());
  }
  return log;
}

// R's bound is the noise estimate's lower 95% limit, computed here from the
// estimate by the formula the tuner states; the solve ends on it, and says so.
TEST(TuningProblem, HoldsRAtTheNoiseEstimatesLowerLimitWhereTheLikelihoodRunsItToZero) {
  const PositionLog log = zigzag();
  const TuningProblem problem({&log}, FilterSettings{}, Objective::Likelihood,
                              NoiseParameters::for_matrices(true, true, false));
  const NoiseEstimate e = estimate_noise(log);
  ASSERT_TRUE(e.ok);
  const double f = 1 - 1.96 * 1.17 / std::sqrt(e.differences / 5.0);
  EXPECT_NEAR(problem.lower_variance(kRee), std::pow(f * e.sigma.x(), 2), 1e-12);
  EXPECT_NEAR(problem.lower_variance(kRnn), std::pow(f * e.sigma.y(), 2), 1e-12);
  const TuningProblem::Solution s = problem.solve(problem.initial());
  const FilterSettings tuned = problem.settings_for(s.theta);
  EXPECT_FALSE(s.at_bound.empty());
  for (int slot : s.at_bound)
    EXPECT_TRUE(slot == kRee || slot == kRnn) << slot_name(slot);
  EXPECT_GE(tuned.R(0, 0), problem.lower_variance(kRee) * (1 - 1e-9));
  EXPECT_GE(tuned.R(1, 1), problem.lower_variance(kRnn) * (1 - 1e-9));
  // The bound binds: the unbounded likelihood goes lower still.
  std::vector<double> below = s.theta;
  for (std::size_t k = 0; k < s.at_bound.size(); ++k)
    below[s.at_bound[k] == kRee ? 2 : 3] -= 0.3;
  EXPECT_LT(problem.evaluate(below), s.cost);

  // Through the tune: the table's row says so and the warning names it.
  TuneOptions options = one_candidate();
  options.tune_r = true;  // by default the estimate itself stays
  const TuneResult r = tune({log}, FilterSettings{}, options);
  ASSERT_EQ(r.table.size(), 2u);
  EXPECT_EQ(r.table[1].at_bound, s.at_bound);
  ASSERT_FALSE(r.warnings.empty());
  const std::string name = slot_name(s.at_bound.front());
  EXPECT_EQ(r.warnings.front().rfind(name + " is not identifiable from these logs: at its lower "
                                            "bound",
                                     0),
            0u)
      << r.warnings.front();
  EXPECT_NE(r.warnings.front().find("the noise estimate's 95% lower limit"), std::string::npos);
  EXPECT_NE(table_csv(r).find("," + at_bound_text(r.table[1]) + ","), std::string::npos);
}

// P0 matters at the first fix only: on a long log the objective is flat in
// it, and the warning says so by name.
TEST(Tune, WarnsOfAParameterTheObjectiveIsFlatIn) {
  const PositionLog log = simulated_log(eight(60));
  TuneOptions options = one_candidate();
  options.tune_p0 = true;
  const TuneResult r = tune({log}, given_r(), options);
  ASSERT_EQ(r.table.size(), 2u);
  EXPECT_NE(r.settings.P0, Mat2::Zero()) << "P0 tuned and written";
  bool p0_flat = false, q_flat = false;
  for (const std::string& w : r.warnings) {
    p0_flat = p0_flat || w.rfind(
                             "p0_ee is not identifiable from these logs: the objective is "
                             "flat in it",
                             0) == 0;
    q_flat = q_flat || w.rfind("q_", 0) == 0;
  }
  EXPECT_TRUE(p0_flat) << (r.warnings.empty() ? "no warnings" : r.warnings.front());
  EXPECT_FALSE(q_flat) << "Q is what the likelihood identifies";
}

// From a bad start (Q 10^6 times too large) with one iteration, the start
// x0.1 gets closer: the best of three starts beats the one start.
TEST(Tune, SeveralStartsFindABetterOptimumThanOneBadStart) {
  const PositionLog log = simulated_log(eight(40));
  FilterSettings start = given_r();
  start.Q = Mat2::Identity() * 1e6;
  TuneOptions options = one_candidate();
  options.objective = Objective::TruthRmse;
  options.max_iterations = 1;
  options.starts = 1;
  const TuneResult one = tune({log}, start, options);
  options.starts = 3;
  const TuneResult three = tune({log}, start, options);
  ASSERT_EQ(one.table.size(), 2u);
  ASSERT_EQ(three.table.size(), 2u);
  EXPECT_EQ(one.table[1].starts, 1);
  EXPECT_EQ(one.table[1].start_won, "warm");
  EXPECT_EQ(three.table[1].starts, 3);
  EXPECT_EQ(three.table[1].start_won, "Qx0.1");
  EXPECT_LT(three.table[1].train, 0.95 * one.table[1].train) << "one start " << one.table[1].train;
}

// The prediction objective searches the predictor's observation window: a
// long one on a noisy circle (its radius holds), a short one on a small,
// quick eight (the curvature changes within a second).
TEST(Tune, ThePredictionObjectiveChoosesTheObservationWindowTheDataFavour) {
  TuneOptions options;
  options.objective = Objective::Prediction;
  options.horizon = 1.0;
  options.refine = false;
  options.windows = {2};
  options.baselines = {0.5};
  options.observation_windows = {0.75, 3};
  FilterSettings start = given_r();
  start.predictor = "paper";
  start.observation_window = {1.5, true};

  sim::Scenario circle;
  circle.shape = sim::Shape::Circle;
  circle.duration = 60;
  circle.sigma = 1.0;
  const TuneResult on_circle = tune({simulated_log(circle)}, start, options);
  sim::Scenario quick = eight(60);
  quick.size = 6;
  quick.sigma = 0.05;
  const TuneResult on_eight = tune({simulated_log(quick)}, start, options);
  for (const TuneResult* r : {&on_circle, &on_eight}) {
    std::size_t observe = 0;
    for (const Candidate& c : r->table)
      observe += c.stage == "observe";
    EXPECT_EQ(observe, 2u);
  }
  EXPECT_EQ(on_circle.settings.observation_window.value, 3.0);
  EXPECT_EQ(on_eight.settings.observation_window.value, 0.75);
}

// A grid of poor windows does not beat a good start held-out: the start is
// written, not the best of a worse lot.
TEST(Tune, WritesTheStartWhenNothingBeatsItHeldOut) {
  sim::Scenario sc;
  sc.shape = sim::Shape::Circle;
  sc.duration = 60;
  sc.sigma = 0.8;
  const PositionLog log = simulated_log(sc);
  FilterSettings start = given_r();
  start.R = Mat2::Identity() * 0.64;
  start.Q = Mat2::Identity() * 0.3;
  start.fit_window = {4.5, true};
  start.baseline = {1.0, true};
  TuneOptions options;
  options.objective = Objective::TruthRmse;
  options.refine = false;
  options.windows = {0.75};
  options.baselines = {0.25};
  const TuneResult r = tune({log}, start, options);
  ASSERT_EQ(r.table.size(), 2u);
  EXPECT_TRUE(std::isfinite(r.table[1].held_out));
  EXPECT_GT(r.table[1].held_out, r.table[0].held_out);
  EXPECT_TRUE(r.kept_start);
  EXPECT_EQ(r.chosen, 0u);
  EXPECT_EQ(r.best, 1u);
  EXPECT_EQ(r.settings.fit_window.value, 4.5);
  EXPECT_EQ(r.settings.Q, start.Q);
  EXPECT_EQ(r.settings.R, start.R);
  EXPECT_NE(chosen_text(r).find("the starting settings"), std::string::npos);
}

TEST(TimeBlocks, CutsALogIntoConsecutivePiecesWithTheirTruth) {
  const PositionLog log = simulated_log(eight(10));  // 200 rows
  const std::vector<PositionLog> blocks = time_blocks(log, 3);
  ASSERT_EQ(blocks.size(), 3u);
  std::size_t row = 0;
  for (const PositionLog& b : blocks) {
    ASSERT_EQ(b.truth.size(), b.rows.size());
    for (std::size_t i = 0; i < b.rows.size(); ++i, ++row) {
      EXPECT_EQ(b.rows[i].t, log.rows[row].t);
      EXPECT_EQ(b.truth[i], log.truth[row]);
    }
  }
  EXPECT_EQ(row, log.rows.size());
  EXPECT_EQ(blocks[1].path, "simulated (block 2 of 3)");
}

}  // namespace
}  // namespace tsp::tuning
