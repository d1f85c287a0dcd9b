#pragma once
// One tsp-filter run over a whole log: the tracker, the predictor at each
// horizon, and the scores against the log's truth. The rows go to a
// RunRows consumer as they are made (the run folder's writer formats them,
// lib/run/run_writer.hpp); the app only parses options and writes files.
//
//   RunCsvWriter files(track_sink, predictions_sink);     // or nullptr: scores only
//   const FilterRun run = run_filter(log, settings, &files);
//   run.truth.filtered_rmse;                               // with truth columns

#include <array>
#include <cstddef>
#include <functional>
#include <vector>

#include "core/measurement.hpp"
#include "filter/tracker.hpp"
#include "prediction/prediction.hpp"

namespace tsp {

/// Position error of a run against the log's truth columns.
struct TruthErrors {
  std::size_t filtered_count = 0, raw_count = 0;
  double filtered_rmse = 0, raw_rmse = 0;  ///< 2-D position RMSE [m]
  double ratio() const { return raw_rmse > 0 ? filtered_rmse / raw_rmse : 0.0; }
  /// Per horizon (same order as the settings): predictions scored against
  /// truth interpolated to t + horizon, and their 2-D RMSE [m].
  std::vector<std::size_t> prediction_count;
  std::vector<double> prediction_rmse;
};

struct FilterRun {
  ResolvedSettings resolved;
  TrackStats stats;
  std::size_t gap_rows = 0;     ///< rows without a measurement
  std::size_t time_gaps = 0;    ///< intervals longer than 1.5 x the median interval
  double longest_gap = 0;       ///< [s]
  std::size_t predictions = 0;  ///< rows of predictions.csv
  /// Rows of predictions.csv per horizon (as the settings give them) and per
  /// source (PredictorKind): what auto chose, and how often lap matched.
  std::vector<std::array<std::size_t, 5>> predictions_by_source;
  bool has_truth = false;
  TruthErrors truth;
};

/// Where the rows of a run go, in order: one track point per log row, and
/// after it the predictions made there.
class RunRows {
 public:
  virtual ~RunRows() = default;
  virtual void track(const TrackPoint<double>& p) = 0;
  virtual void prediction(const Prediction& p) = 0;
};

/// Called now and then with (rows done, rows in all).
using Progress = std::function<void(std::size_t, std::size_t)>;

/// How a run uses the cores: the lap predictor (where the predictor has
/// one) on the caller's thread beside the filter, the rest of the
/// predictions and the scores on a second (Two); all on the caller's (One);
/// or Two for logs long enough to gain from it (Auto). The results are the
/// same to the bit either way.
enum class RunThreads { Auto, One, Two };

/// Runs the filter and the predictor over every row of `log`, handing each
/// row to `rows` (none: the scores only), from one thread at a time but not
/// always the caller's. Throws ConfigError for settings that do not fit the
/// log.
FilterRun run_filter(const PositionLog& log, const FilterSettings& settings,
                     RunRows* rows = nullptr, const Progress& progress = {},
                     RunThreads threads = RunThreads::Auto);

}  // namespace tsp
