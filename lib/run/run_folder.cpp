#include "run/run_folder.hpp"

#include <algorithm>
#include <cstdio>
#include <future>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "io/read_file.hpp"

namespace fs = std::filesystem;

namespace tsp {

namespace {

// The line of the n-th data row (0-based) of a CSV: past the header, blank
// lines and '#' comments.
std::size_t data_row_line(const std::string& text, std::size_t n) {
  std::size_t line = 0, rows = 0, pos = 0;
  bool header = true;
  while (pos < text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    ++line;
    if (end > pos && text[pos] != '#' && text[pos] != '\r') {
      if (header)
        header = false;
      else if (rows++ == n)
        return line;
    }
    pos = end + 1;
  }
  return 0;
}

// Each prediction is made at a row of the track (both files print the same
// time the same way): one at another time is from another run or edited, and
// would be scored from a state the track does not have.
void check_prediction_times(const RunTables& run, const fs::path& file) {
  std::size_t k = 0;
  for (std::size_t i = 0; i < run.predictions.size(); ++i) {
    const double t = run.predictions[i].t;
    while (k < run.track.size() && run.track[k].t < t)
      ++k;
    if (k == run.track.size() || run.track[k].t != t) {
      char when[32];
      std::snprintf(when, sizeof when, "%.6f", t);
      // Its line from the text, read again: only on this error.
      throw InputError(file.string(), data_row_line(read_file(file), i), 1,
                       std::string("time ") + when +
                           " is no row of track.csv; expected predictions made at the track's "
                           "times (files of two runs in one folder?)");
    }
  }
}

}  // namespace

void check_run_folder(const fs::path& dir) {
  const std::string name = dir.string();
  if (!fs::is_directory(dir))
    throw InputError(name, 0, 0, "not a folder (expected a tsp-filter output)");
  for (const char* f : {kTrackFile, kPredictionsFile, kSummaryFile})
    if (!fs::is_regular_file(dir / f))
      throw InputError(name, 0, 0, std::string("not a tsp-filter output folder (no ") + f + ")");
}

RunTables read_run_tables(const fs::path& dir) {
  check_run_folder(dir);
  RunTables run;
  run.dir = dir;
  const fs::path track = dir / kTrackFile, predictions = dir / kPredictionsFile;
  // The two files side by side, on two threads (reading them was half of
  // tsp-report's time); the track's error first when both have one, as
  // when they were read in turn.
  // Small files in turn: a thread costs more than it saves there (a fifth
  // of the fuzzer's time a run folder was starting one).
  std::error_code ec;
  const auto size = fs::file_size(predictions, ec);
  constexpr std::uintmax_t kWorthAThread = 1u << 20;
  if (ec || size < kWorthAThread) {
    run.track = read_track_csv(track);
    run.predictions = read_predictions_csv(predictions);
  } else {
    auto later = std::async(std::launch::async, [&] { return read_predictions_csv(predictions); });
    run.track = read_track_csv(track);
    run.predictions = later.get();
  }
  check_prediction_times(run, predictions);
  if (const fs::path smoothed = dir / kSmoothedFile; fs::exists(smoothed))
    run.smoothed = read_smoothed_csv(smoothed);
  return run;
}

RunSummary read_run_summary(const fs::path& dir) {
  const fs::path summary = dir / kSummaryFile;
  nlohmann::json j;
  const std::string text = read_file(summary);
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // Where, as every reader says it (FILE:LINE:COL), and what the parser
    // expected, without its "[json.exception.parse_error.101] ... column N" prefix.
    const std::size_t pos = e.byte > 0 ? std::min<std::size_t>(e.byte - 1, text.size()) : 0;
    const std::size_t line = 1 + std::size_t(std::count(text.begin(), text.begin() + pos, '\n'));
    const std::size_t nl = pos == 0 ? std::string::npos : text.rfind('\n', pos - 1);
    const std::size_t col = nl == std::string::npos ? pos + 1 : pos - nl;
    const std::string what = e.what();
    const std::size_t k = what.find(": ");
    throw InputError(summary.string(), line, col,
                     "not JSON: " + (k == std::string::npos ? what : what.substr(k + 2)));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(summary.string(), 0, 0, std::string("not JSON: ") + e.what());
  }
  if (!j.is_object() || j.value("tool", "") != "tsp-filter" || !j.contains("input") ||
      !j["input"].is_string())
    throw InputError(summary.string(), 0, 0,
                     "not a tsp-filter summary (expected \"tool\": \"tsp-filter\" and "
                     "\"input\": the log path)");
  return {j["input"].get<std::string>()};
}

FilterConfig read_run_config(const fs::path& dir) {
  const fs::path config = dir / kConfigFile;
  if (!fs::exists(config)) return {};
  return parse_config_toml(read_file(config), config.string());
}

}  // namespace tsp
