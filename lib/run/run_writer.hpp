#pragma once
// The writing side of the run folder: track.csv and predictions.csv made as
// a run goes (RunRows of lib/pipeline), and summary.json from its result.
//
//   tsp::OutputSet out(dir, {log_path});
//   RunCsvWriter files([&](std::string_view t) { out.append(kTrackFile, t); },
//                      [&](std::string_view t) { out.append(kPredictionsFile, t); });
//   const FilterRun run = run_filter(log, settings, &files);
//   files.finish();                                            // the last chunks
//   out.stage(kSummaryFile, summary_json(log_path, log, run, seconds));

#include <functional>
#include <string>
#include <string_view>

#include "io/csv_writer.hpp"
#include "pipeline/filter_run.hpp"

namespace tsp {

/// track.csv and predictions.csv as text, handed to two sinks in chunks of
/// about a megabyte (a 1M-row log makes ~350 MB of it; holding it whole
/// cost more in page faults than formatting it).
class RunCsvWriter : public RunRows {
 public:
  using Sink = std::function<void(std::string_view)>;
  RunCsvWriter(Sink track, Sink predictions);
  void track(const TrackPoint<double>& p) override;
  void prediction(const Prediction& p) override;
  /// Hands on what is left; call once, after the run.
  void finish();

 private:
  Sink track_sink_, predictions_sink_;
  CsvWriter track_, predictions_;
};

/// A run with the text of its two tables in memory (tests, benchmarks).
struct RunText {
  FilterRun run;
  std::string track_csv, predictions_csv;
};
RunText run_filter_text(const PositionLog& log, const FilterSettings& settings);

/// summary.json of the run on the log at `log_path` that took `seconds`:
/// rows, time span, gaps, statuses, resets, model use, the settings resolved
/// to samples, and the errors against truth when the log has it.
std::string summary_json(const std::string& log_path, const PositionLog& log, const FilterRun& run,
                         double seconds);

}  // namespace tsp
