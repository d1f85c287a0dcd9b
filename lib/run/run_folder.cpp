#include "run/run_folder.hpp"

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "io/read_file.hpp"

namespace fs = std::filesystem;

namespace tsp {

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
  run.track = parse_track_csv(read_file(track), track.string());
  run.predictions = parse_predictions_csv(read_file(predictions), predictions.string());
  if (const fs::path smoothed = dir / kSmoothedFile; fs::exists(smoothed))
    run.smoothed = parse_smoothed_csv(read_file(smoothed), smoothed.string());
  return run;
}

RunSummary read_run_summary(const fs::path& dir) {
  const fs::path summary = dir / kSummaryFile;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_file(summary));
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
