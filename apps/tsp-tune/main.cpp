// tsp-tune: Q, R and the rotation fit's spans from position logs, written as
// a config that tsp-filter reads (--config), with the tuning table.
#include <malloc.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include "batch.hpp"
#include "core/printable.hpp"

#include "core/error.hpp"
#include "filter_options.hpp"
#include "io/atomic_output.hpp"
#include "io/log_formats.hpp"
#include "options.hpp"
#include "tuning/tune_report.hpp"
#include "tuning/tuner.hpp"

namespace {

namespace fs = std::filesystem;
using tsp::tuning::Candidate;
using tsp::tuning::matrix_text;

}  // namespace

namespace {

// What the console says, for scripts: the choice, the scores, the noise,
// the warnings and the files written.
std::string result_json(const tsp::tuning::TuneResult& r, const std::vector<tsp::PositionLog>& logs,
                        const tsp::tuning::TuneOptions& tuning, const tsp::cli::TuneCommand& cmd) {
  using nlohmann::json;
  const tsp::tuning::Candidate& chosen = r.table[r.chosen];
  const auto matrix = [](const tsp::Mat2& m) {
    return json{{m(0, 0), m(0, 1)}, {m(1, 0), m(1, 1)}};
  };
  json j;
  j["tool"] = "tsp-tune";
  j["logs"] = json::array();
  for (const tsp::PositionLog& log : logs)
    j["logs"].push_back({{"path", log.path}, {"rows", log.rows.size()}});
  j["objective"] = tsp::tuning::to_string(tuning.objective);
  j["held_out_scheme"] = r.held_out_scheme;
  j["kept_start"] = r.kept_start;
  j["held_out"] = {{"start", r.table.front().held_out}, {"chosen", chosen.held_out}};
  j["fit_window"] = chosen.window.str();
  j["baseline"] = chosen.baseline.str();
  j["Q"] = matrix(r.settings.Q);
  j["R"] = matrix(r.settings.R);
  j["r_from_estimate"] = r.r_from_estimate;
  j["candidates"] = r.table.size() - 1;
  j["warnings"] = r.warnings;
  j["config"] = cmd.config_path;
  j["table"] = cmd.table_path.empty() ? json(nullptr) : json(cmd.table_path);
  return j.dump(2);
}

}  // namespace

int main(int argc, char** argv) {
  // Each candidate's traces (a motion input per row and piece) reused from
  // the heap, not mapped afresh and faulted in page by page: 7% of a
  // 20,000-row tune was those faults.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  CLI::App app("", "tsp-tune");
  tsp::cli::TuneCommand cmd;
  tsp::cli::add_tune_options(app, cmd);
  tsp::cli::FilterOptions options(app);
  app.allow_config_extras(false);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::fprintf(stderr, "tsp-tune: error: %s (see --help)\n", tsp::printable(e.what()).c_str());
    return 2;
  }

  try {
    const auto start_time = std::chrono::steady_clock::now();
    const tsp::FilterSettings start = options.settings();
    tsp::tuning::TuneOptions tuning = cmd.tune_options();

    // A folder stands for its logs, as for tsp-filter; all of them are tuned jointly.
    std::vector<std::string> log_paths;
    for (const tsp::cli::BatchInput& in : tsp::cli::expand_log_inputs(cmd.log_paths)) {
      if (!in.error.empty()) throw tsp::InputError(in.path, 0, 0, in.error);
      log_paths.push_back(in.path);
    }
    std::vector<fs::path> inputs(log_paths.begin(), log_paths.end());
    if (auto* c = app.get_config_ptr(); c && c->count() > 0)
      inputs.emplace_back(c->as<std::string>());
    std::vector<fs::path> files{cmd.config_path};
    if (!cmd.table_path.empty()) files.emplace_back(cmd.table_path);
    // A bad output path fails before the work; the files land together or
    // not at all, whatever their folders.
    tsp::check_output_paths(files, inputs);
    tsp::OutputSet out = tsp::OutputSet::in_existing_folders(inputs);
    for (const fs::path& f : files)
      out.make_folder_of(f.string());

    std::vector<tsp::PositionLog> logs;
    std::size_t rows = 0;
    const tsp::LogReadOptions reading = options.config().read_options();
    for (const std::string& path : log_paths) {
      logs.push_back(tsp::read_log(path, reading));
      rows += logs.back().rows.size();
    }
    if (!cmd.quiet)
      tuning.progress = [&](const Candidate& c) {
        if (!c.failed.empty()) {
          std::fprintf(stderr, "tsp-tune: %-7s %s  failed, skipped: %s\n", c.stage.c_str(),
                       tsp::tuning::candidate_text(c).c_str(), c.failed.c_str());
          return;
        }
        std::fprintf(
            stderr,
            "tsp-tune: %-7s %s  R %s  train %.5g  held-out %.5g  (%d iterations, %.2f "
            "s%s%s)\n",
            c.stage.c_str(), tsp::tuning::candidate_text(c).c_str(),
            matrix_text(c.settings.R).c_str(), c.train, c.held_out, c.iterations, c.seconds,
            c.at_bound.empty() ? "" : "; at bound: ", tsp::tuning::at_bound_text(c).c_str());
      };
    const tsp::tuning::TuneResult r = tsp::tuning::tune(logs, start, tuning);
    const Candidate& chosen = r.table[r.chosen];
    const Candidate& first = r.table.front();

    const std::string header =
        tsp::tuning::config_header(logs, tuning, r, fs::path(cmd.config_path).filename().string());
    tsp::FilterConfig tuned = options.config();  // the log's reading, with the tuned settings
    tuned.settings = r.settings;
    out.stage(cmd.config_path, tsp::config_toml(tuned, header));
    if (!cmd.table_path.empty()) out.stage(cmd.table_path, tsp::tuning::table_csv(r));
    out.commit();

    for (const std::string& w : r.warnings)  // even with --quiet: it is about the result
      std::fprintf(stderr, "tsp-tune: warning: %s\n", w.c_str());
    if (cmd.json) {
      std::printf("%s\n", result_json(r, logs, tuning, cmd).c_str());
      return 0;
    }
    if (!cmd.quiet) {
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
      std::printf("tsp-tune: %zu log%s, %zu rows; objective %s; held-out: %s\n", logs.size(),
                  logs.size() == 1 ? "" : "s", rows, tsp::tuning::to_string(tuning.objective),
                  r.held_out_scheme.c_str());
      for (const tsp::PositionLog& log : logs)
        for (const std::string& note : log.notes)
          std::printf("  %s: %s\n", log.path.c_str(), note.c_str());
      std::printf("  %s\n", tsp::tuning::chosen_text(r).c_str());
      if (r.kept_start)
        std::printf(
            "  held-out objective: starting config %.5g; no candidate beat it (best %.5g): "
            "wrote the starting settings\n",
            first.held_out, tsp::tuning::best_tuned(r).held_out);
      else
        std::printf("  held-out objective: starting config %.5g, tuned %.5g (%+.5g); train %.5g\n",
                    first.held_out, chosen.held_out, chosen.held_out - first.held_out,
                    chosen.train);
      if (const std::size_t n = tsp::tuning::best_tuned(r).outliers)
        std::printf(
            "  %zu innovations beyond chi2(2) 99.9%% at the start (NIS scaled to its median) "
            "left out of the likelihood as outliers\n",
            n);
      for (const std::string& b : r.bounds)
        std::printf("  lower bound: %s\n", b.c_str());
      if (std::isfinite(r.start_truth_rmse))
        std::printf("  filtered RMSE vs truth, all data: starting config %.4f m, tuned %.4f m\n",
                    r.start_truth_rmse, r.chosen_truth_rmse);
      std::printf("  %zu candidates tuned", r.table.size() - 1);
      if (r.skipped) std::printf(", %zu skipped (fit-window too long for the data)", r.skipped);
      std::printf(" in %.2f s; tuned with fit-source measurements%s\n", seconds,
                  r.settings.model == tsp::FilterModel::Circle
                      ? " and the gate's decisions at the start"
                      : " and no gate");
      if (r.r_from_estimate)
        std::printf("  R: the logs' noise estimate %s, kept (--tune-r tunes it too)\n",
                    matrix_text(r.settings.R).c_str());
      std::printf("  wrote %s%s%s\n", cmd.config_path.c_str(), cmd.table_path.empty() ? "" : ", ",
                  cmd.table_path.c_str());
    }
    return 0;
  } catch (const tsp::ConfigError& e) {
    std::fprintf(stderr, "tsp-tune: error: %s\n", tsp::printable(e.what()).c_str());
    return 2;
  } catch (const tsp::tuning::SolverError& e) {
    std::fprintf(stderr, "tsp-tune: error: solver failed: %s\n", tsp::printable(e.what()).c_str());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tsp-tune: error: %s\n", tsp::printable(e.what()).c_str());
    return 1;
  }
}
