#pragma once
// A tsp-filter output folder as one thing: track.csv, predictions.csv,
// summary.json and config.toml, read back by the tools downstream of the
// filter (tsp-report, tsp-ingest's overlay). Each file's own format lives
// beside its writer (track_csv.hpp, predictions_csv.hpp, summary_json.hpp,
// config_toml.hpp); this reads a folder of them.
//
//   const RunTables run = read_run_tables("out/eight");     // track, predictions
//   const RunSummary s = read_run_summary("out/eight");     // the log it read
//   const FilterConfig c = read_run_config("out/eight");    // its settings

#include <filesystem>
#include <string>
#include <vector>

#include "run/config_toml.hpp"
#include "run/predictions_csv.hpp"
#include "run/smoothed_csv.hpp"
#include "run/track_csv.hpp"

namespace tsp {

/// The file names of a run folder.
inline constexpr const char* kTrackFile = "track.csv";
inline constexpr const char* kPredictionsFile = "predictions.csv";
inline constexpr const char* kSummaryFile = "summary.json";
inline constexpr const char* kConfigFile = "config.toml";
inline constexpr const char* kSmoothedFile = "smoothed.csv";  ///< with --smooth only

struct RunTables {
  std::filesystem::path dir;
  std::vector<TrackRow> track;
  std::vector<PredictionRow> predictions;
  std::vector<SmoothedPoint> smoothed;  ///< empty: the folder has no smoothed.csv
};

/// Throws InputError naming `dir` when it is not a folder or lacks one of
/// track.csv, predictions.csv, summary.json.
void check_run_folder(const std::filesystem::path& dir);

/// Reads track.csv and predictions.csv (after check_run_folder), and
/// smoothed.csv where there is one.
RunTables read_run_tables(const std::filesystem::path& dir);

/// What summary.json says about the run that tsp-report needs.
struct RunSummary {
  std::string input;  ///< the log tsp-filter read (absolute)
};
/// Throws InputError naming summary.json when it is not JSON or not a
/// tsp-filter summary.
RunSummary read_run_summary(const std::filesystem::path& dir);

/// The run's settings from config.toml; the defaults when the folder has
/// none (a run from before config.toml existed). Throws InputError naming
/// the file and line of a bad entry.
FilterConfig read_run_config(const std::filesystem::path& dir);

}  // namespace tsp
