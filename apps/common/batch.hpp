#pragma once
// A tool over many inputs at once (tsp-filter over logs, tsp-report over run
// folders): the inputs a command line names, folders expanded; one output
// name per input, clashes resolved in order; the work spread over -j
// threads, each input's result in its own slot so that the order of the
// table never depends on which thread finished first; a progress bar on a
// terminal; the summary table as aligned text and as CSV.
//
//   std::vector<BatchInput> in = expand_batch_inputs(args, is_file, is_log, "logs (.csv, ...)");
//   name_batch_outputs(in);                      // in[i].name: "flight", "flight-2"
//   ProgressBar bar("tsp-filter", in.size(), show_progress(quiet));
//   std::vector<Row> rows(in.size());
//   run_batch(in.size(), jobs, [&](std::size_t i) { rows[i] = work(in[i]); bar.done(); });
//
// The work function must not throw: a failure is a result (its row says
// so), never the end of the batch.

#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

namespace tsp::cli {

/// One input of a batch: its path as the command line gave it (or as the
/// folder it was in joined with its file name), the output name it gets,
/// why it got another name than its own (empty when it did not), and an
/// error found before any work (a folder with nothing to take).
struct BatchInput {
  std::string path;
  std::string name;
  std::string renamed;
  std::string error;
};

/// Each argument is an input, except a folder that `is_input` refuses:
/// that folder's entries that `is_member` takes, in byte order of their
/// names, hidden ones (".name") left out. A folder with none is one input
/// whose error says so, naming `what` ("logs (.csv, .ulg, ...)").
std::vector<BatchInput> expand_batch_inputs(
    const std::vector<std::string>& args,
    const std::function<bool(const std::filesystem::path&)>& is_input,
    const std::function<bool(const std::filesystem::path&)>& is_member, const std::string& what);

/// The log extensions a folder argument expands to.
const std::vector<std::string>& batch_log_extensions();

/// A folder that is one log, not a folder of logs: a ROS 2 bag (its
/// metadata.yaml, or a .db3 in it).
bool is_log_folder(const std::filesystem::path& p);

/// expand_batch_inputs for logs: a file or a log folder is one, another
/// folder its files of batch_log_extensions() and its log folders.
std::vector<BatchInput> expand_log_inputs(const std::vector<std::string>& args);

/// Each input's output name, its file name without extension (a folder's
/// own name); when that is taken by an earlier input, name-2, name-3, ...,
/// the first free, in command-line order, and `renamed` says so.
void name_batch_outputs(std::vector<BatchInput>& inputs);

/// True when `path` has one of `extensions` (".csv"; compared without case).
bool has_extension(const std::filesystem::path& path, const std::vector<std::string>& extensions);

/// The number of threads -j means by default: every core.
unsigned default_jobs();

/// Calls work(0), ..., work(n - 1) on min(jobs, n) threads, each index
/// once, and returns when all are done. `work` must not throw.
void run_batch(std::size_t n, unsigned jobs, const std::function<void(std::size_t)>& work);

/// True when a bar is wanted: not --quiet, and stderr is a terminal.
bool show_progress(bool quiet);

/// "[#####.....] 3/10 tool" on stderr, redrawn as inputs finish; nothing
/// at all when disabled. Lines printed through it (warnings, errors) clear
/// the bar first and redraw it after, so they stay whole. Thread-safe.
class ProgressBar {
 public:
  ProgressBar(std::string tool, std::size_t total, bool enabled);
  ~ProgressBar();  ///< clears the bar
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;
  /// One more input finished.
  void done();
  /// Prints `line` (a newline is added) to `to`, keeping the bar intact.
  void print(std::FILE* to, const std::string& line);

 private:
  void draw();
  void clear();
  std::mutex mutex_;
  std::string tool_;
  std::size_t total_, done_ = 0;
  bool enabled_;
};

/// The one line of a failed input: the message when it already begins
/// with the input's path (a reader's "file:line:col: ..."), else
/// "path: message".
std::string failure_line(const std::string& path, const std::string& message);

/// A table as CSV: cells with a comma, quote or newline quoted (RFC 4180).
std::string table_csv(const std::vector<std::string>& header,
                      const std::vector<std::vector<std::string>>& rows);
/// The same table for a terminal: columns padded to their widest cell.
std::string table_text(const std::vector<std::string>& header,
                       const std::vector<std::vector<std::string>>& rows);

}  // namespace tsp::cli
