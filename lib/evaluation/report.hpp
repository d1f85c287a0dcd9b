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
#include <vector>

#include "core/measurement.hpp"
#include "evaluation/association.hpp"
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
};

/// Per track row, for errors.csv and the plots over time.
struct StepError {
  double t = 0;
  TrackStatus status = TrackStatus::Lost;
  Vec2 estimate, truth, measurement;  ///< NaN where absent or unmatched
  double nees = 0, nis = 0;           ///< NaN where absent
};

struct RunReport {
  std::string name;
  StatusCounts counts;
  bool has_truth = false;
  std::size_t matched = 0, unmatched = 0;  ///< track rows with an estimate, against truth
  std::optional<TrackErrors> track;        ///< with truth
  /// Per horizon, against truth; without truth against the later
  /// measurements (no along/cross split: their direction is noise). Horizons
  /// with no match are left out.
  std::vector<HorizonErrors> horizons;
  std::vector<std::size_t> horizon_unmatched;  ///< same order as horizons
  bool horizons_against_truth = true;
  /// Without truth: mean trace(R) of the measurements scored, per horizon.
  /// A measurement's noise adds this to the mean squared error, so
  /// sqrt(rmse^2 - noise) estimates the error against the true position.
  std::vector<double> horizon_noise;
  std::optional<HorizonErrors> intercept;  ///< at ReportSettings::intercept_horizon
  std::optional<ChiSquareTest> nees, nis;
  std::optional<Autocorrelation> innovation_east, innovation_north;
  std::vector<StepError> steps;
  std::vector<PredictionRow> paths;  ///< predictions at a few instants, for the path plot
};

/// Evaluates one run. Throws InputError when the track and the log differ
/// in length or in time, when truth is given but matches no track row, or
/// when the run has no prediction at the interception horizon asked for.
RunReport evaluate_run(const RunInput& in, const ReportSettings& settings);

/// Tables, one row per run (summary), per run and horizon, per step, per run
/// and statistic (consistency: NEES, NIS), per run, axis and lag.
std::string summary_csv(const std::vector<RunReport>& runs);
std::string horizons_csv(const std::vector<RunReport>& runs);
std::string errors_csv(const std::vector<RunReport>& runs);
std::string consistency_csv(const std::vector<RunReport>& runs);
std::string autocorrelation_csv(const std::vector<RunReport>& runs);
std::string paths_csv(const std::vector<RunReport>& runs);

/// What tsp-report prints per run: counts, errors, the final-point error
/// and the consistency tests, a few lines each.
std::string console_summary(const std::vector<RunReport>& runs);

}  // namespace tsp::eval
