// The run-folder reader of tsp-report (load_run, lib/evaluation/run_input.hpp)
// and the evaluation it feeds. The input is the folder's files one after
// another, split at the byte 0x1e (ASCII's record separator): track.csv,
// predictions.csv, summary.json, config.toml, the log the run read
// (log.csv), smoothed.csv. A file whose part is empty, or past the input's
// end, is not in the folder, as in a half-written or hand-made run.

#include <array>
#include <string>

#include "evaluation/report.hpp"
#include "evaluation/run_input.hpp"
#include "fuzz_support.hpp"
#include "run/run_folder.hpp"

namespace {
constexpr char kSeparator = '\x1e';
constexpr std::array<const char*, 6> kFiles = {tsp::kTrackFile,   tsp::kPredictionsFile,
                                               tsp::kSummaryFile, tsp::kConfigFile,
                                               "log.csv",         tsp::kSmoothedFile};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  const fs::path dir = tsp::fuzz::scratch_dir() / "run";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string_view rest = tsp::fuzz::text_of(data, size);
  for (std::size_t k = 0; k < kFiles.size() && !rest.empty(); ++k) {
    const std::size_t end = rest.find(kSeparator);
    if (end != 0) tsp::fuzz::write_file(dir / kFiles[k], rest.substr(0, end));
    rest = end == std::string_view::npos ? std::string_view() : rest.substr(end + 1);
  }
  tsp::fuzz::allow_input_errors([&] {
    tsp::check_run_folder(dir);
    // tsp-report reads the log named here; the fuzzed folder's own log
    // stands in for it, so no input reaches for files outside the folder.
    (void)tsp::read_run_summary(dir);
    std::string truth_source;
    const tsp::eval::RunInput in =
        tsp::eval::load_run(dir, (dir / "log.csv").string(), std::nullopt, "", "run", truth_source);
    (void)tsp::eval::evaluate_run(in, {});
  });
  return 0;
}
