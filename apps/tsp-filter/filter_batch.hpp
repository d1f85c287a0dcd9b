#pragma once
// tsp-filter over many logs: each log's run (main.cpp's run_one, the whole
// of a single run) into a folder of its own under -o, on -j threads; a
// failed log is one line and a row of the table, never the end of the
// batch; the table printed, written as OUTDIR/batch.csv and, with --json,
// printed as JSON instead.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/measurement.hpp"
#include "filter/settings.hpp"
#include "pipeline/filter_run.hpp"
#include "pipeline/smooth_run.hpp"

namespace tsp::cli {

/// What one run on one log made: for the lines printed and the table.
struct LogRun {
  PositionLog log;
  FilterRun run;
  std::vector<SmoothedPoint> smoothed;
  double seconds = 0;
};

struct FilterBatch {
  std::vector<std::string> logs;  ///< LOG... as given (files and folders)
  std::string out_dir;            ///< -o: one folder per log inside it
  unsigned jobs = 1;              ///< -j
  bool quiet = false, json = false;
  bool plan = false;  ///< --plan: print "LOG<TAB>OUTPUT" per log and run nothing
  /// One log into one folder; throws ConfigError for settings that do not
  /// fit the log, anything else for bad input or output.
  std::function<LogRun(const std::string& log, const std::string& out_dir,
                       const std::vector<std::filesystem::path>& inputs)>
      run_one;
  std::vector<std::filesystem::path> inputs;  ///< files no output may replace (--config)
};

/// Runs the batch; the exit code: 0 when every log was written, else 2 when
/// a failure was of the settings, else 1.
int run_filter_batch(const FilterBatch& batch);

/// --json for a single log: that run's row as the batch's JSON (`failed`
/// empty when it was written, else its one line).
std::string single_run_json(const std::string& log, const std::string& out_dir, const LogRun* run,
                            const std::string& failed);

}  // namespace tsp::cli
