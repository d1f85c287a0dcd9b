// evaluate_run on runs made by hand, small enough that every number is
// worked out here on paper: the predictions' coverage per horizon and per
// predictor, scoring from a time on, and the interception point with its
// miss distance.
#include "evaluation/report.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace tsp::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The target flies (10 t, t): east at 10 m/s, drifting north at 1 m/s.
Vec2 truth_at(double t) {
  return {10 * t, t};
}

TimedPath truth_path() {
  TimedPath p;
  for (int k = 0; k <= 100; ++k) {
    p.t.push_back(0.1 * k);
    p.p.push_back(truth_at(0.1 * k));
  }
  return p;
}

void add_row(RunInput& in, double t, const Vec2& x, double nis = 2, const Vec2& z_error = {0, 0}) {
  TrackRow row;
  row.t = t;
  row.x = x;
  row.P = Mat2::Identity();
  row.status = TrackStatus::Updated;
  row.nis = nis;
  in.files.track.push_back(row);
  Measurement m;
  m.t = t;
  m.z = truth_at(t) + z_error;
  m.R = 0.25 * Mat2::Identity();
  in.measurements.push_back(m);
}

void add_prediction(RunInput& in, double t, double h, const Vec2& x, const Mat2& P,
                    PredictorKind source) {
  in.files.predictions.push_back({t, h, x, P, source});
}

// Horizon 1 s, P = diag(1, 4): errors (1, 0), (0, 4), (3, 0) from cv give
// NEES 1, 4, 9; (0, 0) from lap gives 0; paper's row has no covariance (an
// old predictions.csv) and an error of (2, 0).
RunInput covered_run() {
  RunInput in;
  in.name = "hand";
  in.truth = truth_path();
  for (int k = 0; k <= 4; ++k)
    add_row(in, k, truth_at(k));
  const Mat2 P{{1, 0}, {0, 4}};
  add_prediction(in, 0, 1, truth_at(1) + Vec2(1, 0), P, PredictorKind::ConstantVelocity);
  add_prediction(in, 1, 1, truth_at(2) + Vec2(0, 4), P, PredictorKind::ConstantVelocity);
  add_prediction(in, 2, 1, truth_at(3) + Vec2(3, 0), P, PredictorKind::ConstantVelocity);
  add_prediction(in, 3, 1, truth_at(4), P, PredictorKind::Lap);
  add_prediction(in, 4, 1, truth_at(5) + Vec2(2, 0), Mat2::Constant(kNaN), PredictorKind::Paper);
  return in;
}

TEST(ReportCoverage, PooledOverPredictorsAtAHorizon) {
  const RunReport r = evaluate_run(covered_run(), {});
  ASSERT_EQ(r.horizons.size(), 1u);
  const HorizonScore& h = r.horizons[0];
  EXPECT_EQ(h.errors.norm.count, 5u);
  EXPECT_NEAR(h.errors.norm.rmse, std::sqrt((1 + 16 + 9 + 0 + 4) / 5.0), 1e-12);
  ASSERT_TRUE(h.coverage);
  EXPECT_EQ(h.coverage->count, 4u);            // the row without a covariance is left out
  EXPECT_DOUBLE_EQ(h.coverage->inside, 0.75);  // 0, 1, 4 <= 5.991 < 9
  EXPECT_DOUBLE_EQ(h.coverage->nees.mean, 14.0 / 4);
  // chi2(8) quantiles 2.179731 and 17.534546, over 4.
  EXPECT_NEAR(h.coverage->nees.mean_lower, 2.179731 / 4, 1e-6);
  EXPECT_NEAR(h.coverage->nees.mean_upper, 17.534546 / 4, 1e-6);
}

TEST(ReportCoverage, PerPredictor) {
  const RunReport r = evaluate_run(covered_run(), {});
  ASSERT_EQ(r.horizons_by_source.size(), 3u);  // in PredictorKind order
  const auto& [paper, p] = r.horizons_by_source[0];
  const auto& [cv, c] = r.horizons_by_source[1];
  const auto& [lap, l] = r.horizons_by_source[2];
  EXPECT_EQ(paper, PredictorKind::Paper);
  EXPECT_EQ(cv, PredictorKind::ConstantVelocity);
  EXPECT_EQ(lap, PredictorKind::Lap);
  EXPECT_EQ(p.errors.norm.count, 1u);
  EXPECT_NEAR(p.errors.norm.rmse, 2, 1e-12);
  EXPECT_FALSE(p.coverage);
  EXPECT_EQ(c.errors.norm.count, 3u);
  EXPECT_NEAR(c.errors.norm.rmse, std::sqrt(26.0 / 3), 1e-12);
  ASSERT_TRUE(c.coverage);
  EXPECT_DOUBLE_EQ(c.coverage->inside, 2.0 / 3);
  EXPECT_DOUBLE_EQ(c.coverage->nees.mean, 14.0 / 3);
  // chi2(6) quantiles 1.237344 and 14.449375, over 3.
  EXPECT_NEAR(c.coverage->nees.mean_lower, 1.237344 / 3, 1e-6);
  EXPECT_NEAR(c.coverage->nees.mean_upper, 14.449375 / 3, 1e-6);
  ASSERT_TRUE(l.coverage);
  EXPECT_DOUBLE_EQ(l.coverage->inside, 1);
  EXPECT_DOUBLE_EQ(l.coverage->nees.mean, 0);
}

TEST(ReportCoverage, NoneWithoutTruth) {
  RunInput in = covered_run();
  in.truth = {};
  const RunReport r = evaluate_run(in, {});
  ASSERT_FALSE(r.horizons.empty());
  EXPECT_FALSE(r.horizons_against_truth);
  EXPECT_FALSE(r.horizons[0].coverage);
  for (const auto& [source, score] : r.horizons_by_source)
    EXPECT_FALSE(score.coverage) << to_string(source);
}

// Rows at t = 0..5 with filtered errors (k, 0) (P = I, so NEES k^2), NIS
// k + 1, raw errors (0, 2); predictions at every row, 1 s ahead, 0.5 m north
// of the truth.
RunInput graded_run() {
  RunInput in;
  in.name = "graded";
  in.truth = truth_path();
  for (int k = 0; k <= 5; ++k) {
    add_row(in, k, truth_at(k) + Vec2(k, 0), k + 1, {0, 2});
    add_prediction(in, k, 1, truth_at(k + 1) + Vec2(0, 0.5 * (k + 1)), Mat2::Identity(),
                   PredictorKind::ConstantTurn);
  }
  return in;
}

TEST(ReportFromTime, ScoresOnlyTheRowsFromThen) {
  ReportSettings settings;
  settings.from_t = 2;
  const RunReport r = evaluate_run(graded_run(), settings);
  EXPECT_EQ(r.rows_before_from, 2u);
  EXPECT_EQ(r.counts.rows, 4u);
  EXPECT_EQ(r.matched, 4u);
  ASSERT_TRUE(r.track);
  // Rows t = 2..5: filtered errors 2, 3, 4, 5; raw 2 each.
  EXPECT_NEAR(r.track->filtered.norm.rmse, std::sqrt((4 + 9 + 16 + 25) / 4.0), 1e-12);
  EXPECT_NEAR(r.track->filtered.norm.max, 5, 1e-12);
  EXPECT_NEAR(r.track->raw.norm.rmse, 2, 1e-12);
  ASSERT_TRUE(r.nees);
  EXPECT_NEAR(r.nees->mean, (4 + 9 + 16 + 25) / 4.0, 1e-12);
  ASSERT_TRUE(r.nis);
  EXPECT_NEAR(r.nis->mean, (3 + 4 + 5 + 6) / 4.0, 1e-12);
  // Predictions made at t = 2..5: errors 1.5, 2, 2.5, 3 north.
  ASSERT_EQ(r.horizons.size(), 1u);
  EXPECT_EQ(r.horizons[0].errors.norm.count, 4u);
  EXPECT_NEAR(r.horizons[0].errors.norm.rmse, std::sqrt((2.25 + 4 + 6.25 + 9) / 4.0), 1e-12);
  EXPECT_NEAR(r.horizons[0].coverage->nees.mean, (2.25 + 4 + 6.25 + 9) / 4.0, 1e-12);
  // A time between rows starts at the next row; every row by default.
  settings.from_t = 1.5;
  EXPECT_EQ(evaluate_run(graded_run(), settings).counts.rows, 4u);
  const RunReport all = evaluate_run(graded_run(), {});
  EXPECT_EQ(all.counts.rows, 6u);
  EXPECT_EQ(all.rows_before_from, 0u);
  EXPECT_NEAR(all.track->filtered.norm.rmse, std::sqrt(55 / 6.0), 1e-12);
  // Past the last row nothing is left to score.
  settings.from_t = 6;
  EXPECT_THROW(evaluate_run(graded_run(), settings), InputError);
}

// evo's APE against tsp-report's track error on a small case worked by hand.
// evo_ape (no alignment, translation part) pairs the stamps with
// associate_trajectories and reports, over the N pairs, the RMSE
// sqrt(sum |p_est - p_ref|^2 / N), the mean and the max of |p_est - p_ref|.
// Truth every 0.3 s at 0.02 .. 0.92 s, the track every 0.1 s at
// x_k = (k, 0.2 k) but lost at 0.3 s (no pose in the trajectory evo reads);
// evo walks the shorter truth and pairs 0.02-0.0, 0.32-0.4 (0.3 has no
// pose; 0.2 is 0.12 s away), 0.62-0.6, 0.92-0.9 with --t_max_diff 0.1 (and
// tsp-report --association nearest --max-dt 0.1). Planar, as tsp is: z = 0
// in evo.
TEST(ReportAgreesWithEvo, ApeOfTheSamePairsToOneMicrometre) {
  RunInput in;
  in.name = "evo";
  in.truth = {{0.02, 0.32, 0.62, 0.92}, {{0, 0}, {3, 0}, {6, 1}, {9, 1}}};
  for (int k = 0; k <= 10; ++k) {
    TrackRow row;
    row.t = 0.1 * k;
    row.x = k == 3 ? Vec2::Constant(kNaN) : Vec2(k, 0.2 * k);
    row.P = Mat2::Identity();
    row.status = k == 3 ? TrackStatus::Lost : TrackStatus::Updated;
    in.files.track.push_back(row);
    Measurement m;
    m.t = row.t;
    m.z = Vec2(k, 0.2 * k);
    in.measurements.push_back(m);
  }
  ReportSettings settings;
  settings.association = {0.0, 0.1, AssociationMethod::Nearest};
  const RunReport r = evaluate_run(in, settings);
  EXPECT_EQ(r.matched, 4u);
  EXPECT_EQ(r.unmatched, 6u);  // of the 10 rows with an estimate
  ASSERT_TRUE(r.track);
  // Pairs: (0,0)-(0,0) = 0; (4,0.8)-(3,0) = sqrt(1.64); (6,1.2)-(6,1) = 0.2;
  // (9,1.8)-(9,1) = 0.8.
  EXPECT_NEAR(r.track->filtered.norm.rmse, std::sqrt((0 + 1.64 + 0.04 + 0.64) / 4), 1e-6);
  EXPECT_NEAR(r.track->filtered.norm.mean, (0 + std::sqrt(1.64) + 0.2 + 0.8) / 4, 1e-6);
  EXPECT_NEAR(r.track->filtered.norm.max, std::sqrt(1.64), 1e-6);
  // Interpolated at 0.1 s nothing matches; the error names the spacing.
  settings.association.method = AssociationMethod::Interpolate;
  try {
    evaluate_run(in, settings);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "track.csv: no track row has truth within --max-dt although the spans "
                 "overlap (track 0..1 s, truth 0.02..0.92 s before the offset of 0 s): truth "
                 "spacing 0.3 s, --max-dt 0.1 s: try --max-dt 0.3 or --association nearest");
  }
}

// Decisions at t = 0, 1, 5; the predictions say the target goes east at
// 10 m/s from its filtered position (the truth), missing its drift north.
// Interceptor at (30, -40), 20 m/s.
RunInput decided_run() {
  RunInput in;
  in.name = "decided";
  in.truth = truth_path();
  const PredictorKind source[] = {PredictorKind::ConstantVelocity, PredictorKind::ConstantTurn,
                                  PredictorKind::Lap};
  for (double t : {0.0, 1.0, 5.0}) {
    add_row(in, t, truth_at(t));
    for (int h = 1; h <= 3; ++h)
      add_prediction(in, t, h, truth_at(t) + Vec2(10 * h, 0), Mat2::Identity(), source[h - 1]);
  }
  return in;
}

ReportSettings with_interceptor(const Interceptor& i) {
  ReportSettings s;
  s.interceptor = i;
  return s;
}

TEST(ReportInterception, AimsAndMissesAsWorkedByHand) {
  Interceptor fixed;
  fixed.fixed = {30, -40};
  fixed.speed = 20;
  const RunReport r = evaluate_run(decided_run(), with_interceptor(fixed));
  ASSERT_TRUE(r.interception);
  const auto& d = r.interception->decisions;
  ASSERT_EQ(d.size(), 3u);
  // t = 0, from (0, 0): (10h - 30)^2 + 40^2 = 400 h^2  <=>  3h^2 + 6h - 25 = 0.
  const double h0 = -1 + std::sqrt(336.0) / 6;
  // t = 1, from (10, 1): (10h - 20)^2 + 41^2 = 400 h^2  <=>  300h^2 + 400h - 2081 = 0.
  const double h1 = (-400 + std::sqrt(400.0 * 400 + 4 * 300 * 2081)) / 600;
  ASSERT_TRUE(d[0].hit);
  ASSERT_TRUE(d[1].hit);
  EXPECT_NEAR(d[0].hit->h, h0, 1e-9);
  EXPECT_NEAR((d[0].hit->aim - Vec2(10 * h0, 0)).norm(), 0, 1e-9);
  EXPECT_NEAR(d[1].hit->h, h1, 1e-9);
  EXPECT_NEAR((d[1].hit->aim - Vec2(10 + 10 * h1, 1)).norm(), 0, 1e-9);
  // The truth has drifted h* north of the aim by then.
  EXPECT_NEAR(d[0].miss, h0, 1e-9);
  EXPECT_NEAR(d[1].miss, h1, 1e-9);
  // Both meet between the 2 s and 3 s predictions: the 3 s one (lap) is extrapolated.
  EXPECT_EQ(d[0].source, PredictorKind::Lap);
  // t = 5, from (50, 5): -300h^2 + 400h + 2425 > 0 up to h = 3.59, past 3 s.
  EXPECT_FALSE(d[2].hit);
  EXPECT_TRUE(std::isnan(d[2].miss));

  const MissStats& all = r.interception->all;
  EXPECT_EQ(all.reachable, 2u);
  ASSERT_TRUE(all.miss);
  EXPECT_EQ(all.miss->count, 2u);
  EXPECT_NEAR(all.miss->mean, (h0 + h1) / 2, 1e-9);
  EXPECT_NEAR(all.miss->median, (h0 + h1) / 2, 1e-9);
  EXPECT_NEAR(all.miss->p95, std::min(h0, h1) + 0.95 * std::abs(h0 - h1), 1e-9);
  ASSERT_EQ(r.interception->by_source.size(), 1u);
  EXPECT_EQ(r.interception->by_source[0].first, PredictorKind::Lap);
  EXPECT_EQ(r.interception->by_source[0].second.reachable, 2u);

  // From t = 1 on, the first decision is left out.
  ReportSettings later = with_interceptor(fixed);
  later.from_t = 1;
  EXPECT_EQ(evaluate_run(decided_run(), later).interception->decisions.size(), 2u);
}

TEST(ReportInterception, AnInterceptorLogMustCoverEveryDecision) {
  Interceptor still;  // standing at (30, -40), logged from 0 to 10 s
  still.speed = 20;
  still.log = {{0, 10}, {{30, -40}, {30, -40}}};
  still.log_name = "interceptor.csv";
  const RunReport r = evaluate_run(decided_run(), with_interceptor(still));
  EXPECT_NEAR(r.interception->decisions[0].hit->h, -1 + std::sqrt(336.0) / 6, 1e-9);
  EXPECT_EQ(r.interception->all.reachable, 2u);

  still.log = {{0.5, 10}, {{30, -40}, {30, -40}}};
  try {
    evaluate_run(decided_run(), with_interceptor(still));
    FAIL() << "a log from 0.5 s covers no decision at 0 s";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "interceptor.csv");
    EXPECT_NE(std::string(e.what()).find("must cover every decision time"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace tsp::eval
