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

#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "io/csv_writer.hpp"
#include "pipeline/filter_run.hpp"

namespace tsp {

/// track.csv and predictions.csv as text, handed to two sinks in chunks of
/// about a megabyte (a 1M-row log makes ~450 MB of it; holding it whole
/// cost more in page faults than formatting it). The rows are formatted and
/// handed on by a thread of its own, a batch at a time while the run makes
/// the next: formatting and writing were a third of a run, and the machine
/// has a second core. The sinks are called from that thread only, in order.
/// `model` is the run's (track.csv's header depends on it).
class RunCsvWriter : public RunRows {
 public:
  using Sink = std::function<void(std::string_view)>;
  RunCsvWriter(Sink track, Sink predictions, FilterModel model = FilterModel::Circle);
  ~RunCsvWriter() override;
  RunCsvWriter(const RunCsvWriter&) = delete;
  RunCsvWriter& operator=(const RunCsvWriter&) = delete;
  void track(const TrackPoint<double>& p) override;
  void prediction(const Prediction& p) override;
  /// Hands on what is left and waits for it; call once, after the run. A
  /// sink's exception (a disk full) comes out here, or at a row before.
  void finish();

 private:
  struct Batch {
    std::vector<TrackPoint<double>> track;
    std::vector<Prediction> predictions;
  };
  void hand_over(bool last);
  void work();
  Sink track_sink_, predictions_sink_;
  CsvWriter track_, predictions_;  // the worker's
  Batch filling_, working_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool busy_ = false, last_ = false, stop_ = false;
  std::exception_ptr error_;
  std::thread worker_;
};

/// A run with the text of its two tables in memory (tests, benchmarks).
struct RunText {
  FilterRun run;
  std::string track_csv, predictions_csv;
};
RunText run_filter_text(const PositionLog& log, const FilterSettings& settings,
                        RunThreads threads = RunThreads::Auto);

/// summary.json of the run on the log at `log_path` that took `seconds`:
/// rows, time span, gaps, statuses, resets, model use, the settings resolved
/// to samples, and the errors against truth when the log has it.
std::string summary_json(const std::string& log_path, const PositionLog& log, const FilterRun& run,
                         double seconds);

}  // namespace tsp
