#pragma once
// One run evaluated whole (what tsp-report computes per tsp-filter output
// folder), and the text of the tables tsp-report writes.
//
//   RunInput in{"eight", read_run_tables("out/eight"), log.rows, truth};
//   const RunReport r = evaluate_run(in, {});   // InputError when truth never overlaps
//   out.stage("summary.csv", summary_csv({r}));

#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/measurement.hpp"
#include "evaluation/association.hpp"
#include "evaluation/interception.hpp"
#include "evaluation/metrics.hpp"
#include "run/run_folder.hpp"

namespace tsp::eval {

struct RunInput {
  std::string name;  ///< how tables and plots call the run
  RunTables files;   ///< track.csv, predictions.csv
  /// The log's rows, one per track row, with R filled in on every row (the
  /// run's r-* setting where the log has no noise columns).
  std::vector<Measurement> measurements;
  TimedPath truth;  ///< empty: no truth, consistency from NIS only
};

struct ReportSettings {
  AssociationSettings association;
  std::size_t max_lag = 10;       ///< innovation autocorrelation lags 1..max_lag
  std::size_t path_instants = 5;  ///< instants whose predicted paths are drawn
  /// The interception horizon whose final-point error the summary shows [s];
  /// NaN: each run's longest horizon.
  double intercept_horizon = std::numeric_limits<double>::quiet_NaN();
  /// Scores only from this time on [s]: the track rows at t >= from_t (errors,
  /// consistency, counts) and the predictions made at t >= from_t (errors,
  /// coverage, interception); truth is used whole. -infinity: every row.
  double from_t = -std::numeric_limits<double>::infinity();
  /// Where to aim from each decision time, and how far off that is; none:
  /// no interception scored.
  std::optional<Interceptor> interceptor;
};

/// Per track row, for errors.csv and the plots over time.
struct StepError {
  double t = 0;
  TrackStatus status = TrackStatus::Lost;
  Vec2 estimate, truth, measurement;  ///< NaN where absent or unmatched
  double nees = 0, nis = 0;           ///< NaN where absent
};

/// The predictions at one horizon scored: all of a run's, or one predictor's.
struct HorizonScore {
  HorizonErrors errors;
  std::size_t unmatched = 0;  ///< predictions without truth (or measurement) at t + horizon
  /// Without truth: mean trace(R) of the measurements scored [m^2]. A
  /// measurement's noise adds this to the mean squared error, so
  /// sqrt(rmse^2 - noise) estimates the error against the true position.
  double noise = std::numeric_limits<double>::quiet_NaN();
  /// Against truth, of the predictions with a covariance; none without
  /// truth or covariances (a predictions.csv from before them).
  std::optional<PredictionCoverage> coverage;
};

/// One predictor's predictions at one horizon (predictions.csv's source).
struct SourceHorizonScore {
  PredictorKind source = PredictorKind::Paper;
  HorizonScore score;
};

/// One decision time: where the interceptor aims and how far off it is.
struct InterceptDecision {
  double t = 0;                  ///< the decision time (a prediction time) [s]
  std::optional<Intercept> hit;  ///< none: not reachable within the longest horizon
  /// The predictor of the prediction ending hit's piece (the path's point
  /// after the aim), which the aim extrapolates.
  PredictorKind source = PredictorKind::Paper;
  /// |truth(t + h*) - aim| [m]; NaN unreachable or without truth there.
  double miss = std::numeric_limits<double>::quiet_NaN();
};

/// The miss distances of the reachable decisions (all, or one predictor's).
struct MissStats {
  std::size_t reachable = 0;
  std::optional<ErrorStats> miss;  ///< of those with truth at t + h*
};

struct InterceptionReport {
  std::string interceptor;  ///< where it is: "at (E, N) m", or "along FILE"
  double speed = 0;         ///< [m/s]
  std::vector<InterceptDecision> decisions;
  MissStats all;
  std::vector<std::pair<PredictorKind, MissStats>> by_source;  ///< predictors with a reachable aim
};

struct RunReport {
  std::string name;
  StatusCounts counts;
  /// ReportSettings::from_t, and the track rows before it, not scored.
  double scored_from = -std::numeric_limits<double>::infinity();
  std::size_t rows_before_from = 0;
  bool has_truth = false;
  std::size_t matched = 0, unmatched = 0;  ///< track rows with an estimate, against truth
  std::optional<TrackErrors> track;        ///< with truth
  /// With truth and a smoothed.csv: the smoothed track's errors, and its
  /// RMSE over the filtered track's (the rows the smoother has an estimate at).
  std::optional<PositionErrors> smoothed;
  double smoothed_ratio = std::numeric_limits<double>::quiet_NaN();
  /// Per horizon, against truth; without truth against the later
  /// measurements (no along/cross split: their direction is noise). Horizons
  /// with no match are left out.
  std::vector<HorizonScore> horizons;
  /// The same per predictor and horizon, predictors in PredictorKind order.
  std::vector<SourceHorizonScore> horizons_by_source;
  bool horizons_against_truth = true;
  std::optional<HorizonErrors> intercept;  ///< at ReportSettings::intercept_horizon
  /// With ReportSettings::interceptor.
  std::optional<InterceptionReport> interception;
  std::optional<ChiSquareTest> nees, nis;
  std::optional<Autocorrelation> innovation_east, innovation_north;
  std::vector<StepError> steps;
  std::vector<PredictionRow> paths;  ///< predictions at a few instants, for the path plot
};

/// Evaluates one run. Throws InputError when the track and the log (or
/// smoothed.csv, where the run has one) differ in length or in time, when truth is given but
/// matches no track row, when the run has no prediction at the interception horizon asked for, when
/// from_t leaves no track row, or when the interceptor's log does not cover
/// every decision time.
RunReport evaluate_run(const RunInput& in, const ReportSettings& settings);

/// The interception of one run (evaluate_run calls it): at each time of
/// `in`'s predictions, the predicted path through the filtered position and
/// the predictions at every horizon, the first point of it `interceptor`
/// can reach (intercept()), and the miss against `truth` at t + h*.
/// Throws InputError when the interceptor's log does not cover a decision
/// time, or a prediction has no track row with an estimate at its time.
InterceptionReport evaluate_interception(const RunInput& in, const Interceptor& interceptor,
                                         const AssociationSettings& association);

/// Tables, one row per run (summary), per run and horizon, per run,
/// predictor and horizon, per step, per run and statistic (consistency:
/// NEES, NIS), per run, axis and lag; with an interceptor per decision and
/// per run and predictor.
std::string summary_csv(const std::vector<RunReport>& runs);
std::string horizons_csv(const std::vector<RunReport>& runs);
std::string horizons_by_source_csv(const std::vector<RunReport>& runs);
std::string interception_csv(const std::vector<RunReport>& runs);
std::string interception_by_source_csv(const std::vector<RunReport>& runs);
std::string errors_csv(const std::vector<RunReport>& runs);
std::string consistency_csv(const std::vector<RunReport>& runs);
std::string autocorrelation_csv(const std::vector<RunReport>& runs);
std::string paths_csv(const std::vector<RunReport>& runs);

/// What tsp-report prints per run: counts, errors, the final-point error,
/// the predictions' coverage per horizon, the consistency tests and the
/// interception, a few lines each.
std::string console_summary(const std::vector<RunReport>& runs);

}  // namespace tsp::eval
