#pragma once
// One tsp-filter run over a whole log: filter, predictor, and the text of
// its output files. The app only parses options and writes what this returns.

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "core/measurement.hpp"
#include "filter/tracker.hpp"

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
  bool has_truth = false;
  TruthErrors truth;
  std::string track_csv;        ///< text of track.csv
  std::string predictions_csv;  ///< text of predictions.csv
};

/// Column names of track.csv and predictions.csv, in order.
extern const char* const kTrackColumns;
extern const char* const kPredictionColumns;

/// Where the text of an output file goes, a chunk at a time.
using TextSink = std::function<void(std::string_view)>;

struct RunSinks {
  TextSink track;        ///< text of track.csv
  TextSink predictions;  ///< text of predictions.csv
  /// When set, called now and then with (rows done, rows in all).
  std::function<void(std::size_t, std::size_t)> progress;
};

/// Runs the filter and the predictor over every row of `log`; the output
/// text goes to the sinks in chunks of about a megabyte (a 1M-row log makes
/// ~350 MB of it). Throws ConfigError for settings that do not fit the log.
FilterRun run_filter(const PositionLog& log, const FilterSettings& settings, const RunSinks& sinks);

/// The same, keeping the text in run.track_csv and run.predictions_csv.
FilterRun run_filter(const PositionLog& log, const FilterSettings& settings);

}  // namespace tsp
