// tsp-report: how good a track and its predictions are, from tsp-filter
// output folders and truth, as CSV tables, PNG plots and one HTML page.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "config_format.hpp"
#include "core/error.hpp"
#include "evaluation/plots.hpp"
#include "evaluation/report.hpp"
#include "evaluation/report_json.hpp"
#include "evaluation/run_input.hpp"
#include "evaluation/truth_file.hpp"
#include "io/atomic_output.hpp"
#include "run/run_folder.hpp"

namespace fs = std::filesystem;

namespace {

const char* kDescription =
    "tsp-report: an evaluation of tsp-filter runs, as tables, plots and one HTML page.\n"
    "\n"
    "Reads each RUN_DIR (a tsp-filter output folder: track.csv, predictions.csv,\n"
    "summary.json), the log it names (raw measurements, truth columns) or a separate\n"
    "--truth file, matches estimate and truth in time, and writes into OUTDIR:\n"
    "summary.csv (one row per run), horizons.csv (prediction error per horizon),\n"
    "errors.csv (per step), consistency.csv (NEES, NIS chi-square tests),\n"
    "autocorrelation.csv (innovations), report.json, PNG plots and report.html.\n"
    "\n"
    "Example: tsp-report out/eight out/eight-gated -o out/report\n";

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(kDescription, "tsp-report");
  app.get_formatter()->column_width(34);
  std::vector<std::string> run_dirs;
  std::string out_dir, truth_path;
  bool quiet = false, no_plots = false;
  tsp::eval::ReportSettings settings;
  app.add_option("RUN_DIR", run_dirs, "tsp-filter output folders (one or more)")
      ->required()
      ->configurable(false);
  app.add_option("-o,--output", out_dir, "output folder (created if missing)")
      ->required()
      ->configurable(false)
      ->group("Output");
  app.add_flag("--no-plots", no_plots, "write the tables only (no PNGs, no report.html)")
      ->group("Output");
  app.add_flag("-q,--quiet", quiet, "print nothing but errors")->group("Output");
  app.add_option("--truth", truth_path,
                 "truth file (CSV of the log contract, or TUM); default: the log's truth columns")
      ->group("Time association");
  app.add_option("--time-offset", settings.association.time_offset,
                 "added to truth times before matching [s]")
      ->capture_default_str()
      ->group("Time association");
  app.add_option("--max-dt", settings.association.max_dt,
                 "truth must lie this close on both sides of an estimate [s]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber)
      ->group("Time association");
  app.add_option("--intercept", settings.intercept_horizon,
                 "interception horizon of the final-point error in summary.csv [s] "
                 "(default: each run's longest)")
      ->check(CLI::PositiveNumber)
      ->group("Metrics");
  app.set_config("--config", "", "read options from a TOML file (key=value, keys as the flags)");
  tsp::cli::use_tsp_config_format(app);
  app.allow_config_extras(false);  // a misspelt key is an error, not a silent default

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::fprintf(stderr, "tsp-report: error: %s (see --help)\n", e.what());
    return 2;
  }
  if (!std::isfinite(settings.association.time_offset)) {
    std::fprintf(stderr, "tsp-report: error: --time-offset: expected a finite number\n");
    return 2;
  }

  try {
    // Inputs are every file read; no output may replace one of them.
    std::vector<fs::path> inputs;
    for (const std::string& d : run_dirs)
      for (const char* f : {tsp::kTrackFile, tsp::kPredictionsFile, tsp::kSummaryFile, tsp::kConfigFile})
        inputs.push_back(fs::path(d) / f);
    if (!truth_path.empty()) inputs.emplace_back(truth_path);
    if (auto* c = app.get_config_ptr(); c && c->count() > 0)
      inputs.emplace_back(c->as<std::string>());
    std::vector<tsp::eval::RunSource> sources;
    for (const std::string& d : run_dirs) {
      tsp::check_run_folder(d);
      sources.push_back({d, tsp::read_run_summary(d).input, ""});
      inputs.emplace_back(sources.back().log);
    }
    tsp::OutputSet out(out_dir, inputs);

    std::optional<tsp::eval::TimedPath> truth_file;
    if (!truth_path.empty()) truth_file = tsp::eval::read_truth_file(truth_path);

    std::vector<tsp::eval::RunReport> reports;
    std::set<std::string> names;
    for (tsp::eval::RunSource& src : sources) {
      const tsp::eval::RunInput in =
          tsp::eval::load_run(src.folder, src.log, truth_file, truth_path,
                              tsp::eval::run_name(src.folder, names), src.truth_source);
      reports.push_back(tsp::eval::evaluate_run(in, settings));
    }

    std::vector<tsp::eval::NamedFile> files = {
        {"summary.csv", tsp::eval::summary_csv(reports)},
        {"horizons.csv", tsp::eval::horizons_csv(reports)},
        {"errors.csv", tsp::eval::errors_csv(reports)},
        {"consistency.csv", tsp::eval::consistency_csv(reports)},
        {"autocorrelation.csv", tsp::eval::autocorrelation_csv(reports)},
    };
    if (!no_plots) {
      std::vector<tsp::eval::NamedFile> plot_inputs = files;
      plot_inputs.emplace_back("paths.csv", tsp::eval::paths_csv(reports));
      plot_inputs.emplace_back("report.json", tsp::eval::report_json(reports, sources, settings));
      for (tsp::eval::NamedFile& f :
           tsp::eval::draw_plots(plot_inputs, {TSP_PLOT_PYTHON, TSP_PLOT_SCRIPT}))
        files.push_back(std::move(f));
    }
    std::vector<std::string> outputs;
    for (const auto& [name, text] : files) {
      out.stage(name, text);
      outputs.push_back(name);
    }
    outputs.push_back("report.json");
    out.stage("report.json", tsp::eval::report_json(reports, sources, settings, outputs));
    out.commit();

    if (!quiet) {
      for (const tsp::eval::RunReport& r : reports) {
        std::printf(
            "tsp-report: %s: %zu rows (%zu updated, %zu predicted, %zu gated, %zu reset, %zu "
            "lost)\n",
            r.name.c_str(), r.counts.rows, r.counts.updated, r.counts.predicted, r.counts.gated,
            r.counts.reset, r.counts.lost);
        if (r.track) {
          std::printf("  matched %zu estimates to truth, %zu unmatched\n", r.matched, r.unmatched);
          std::printf("  error: filtered %.3f m RMSE, raw %.3f m (filtered/raw %.2f)\n",
                      r.track->filtered.norm.rmse, r.track->raw.norm.rmse, r.track->ratio);
        } else {
          std::printf("  no truth: consistency from NIS only, predictions against measurements\n");
        }
        if (r.intercept && r.horizons_against_truth)
          std::printf("  final-point error at %g s: %.3f m RMSE, %.3f m median (%zu scored)\n",
                      r.intercept->horizon, r.intercept->norm.rmse, r.intercept->norm.median,
                      r.intercept->norm.count);
        if (r.nees)
          std::printf("  NEES mean %.2f (run interval %.2f..%.2f), %.1f%% inside %.3f..%.2f\n",
                      r.nees->mean, r.nees->mean_lower, r.nees->mean_upper,
                      100 * r.nees->fraction_inside, r.nees->lower, r.nees->upper);
        if (r.nis)
          std::printf("  NIS mean %.2f (run interval %.2f..%.2f), %.1f%% inside %.3f..%.2f\n",
                      r.nis->mean, r.nis->mean_lower, r.nis->mean_upper,
                      100 * r.nis->fraction_inside, r.nis->lower, r.nis->upper);
      }
      std::printf("  wrote %s/{", out_dir.c_str());
      for (std::size_t k = 0; k < outputs.size(); ++k)
        std::printf("%s%s", k ? ", " : "", outputs[k].c_str());
      std::printf("}\n");
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tsp-report: error: %s\n", e.what());
    return 1;
  }
}
