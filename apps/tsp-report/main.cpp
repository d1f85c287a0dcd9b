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

#include "core/error.hpp"
#include "evaluation/plots.hpp"
#include "evaluation/report.hpp"
#include "evaluation/report_json.hpp"
#include "evaluation/run_input.hpp"
#include "evaluation/truth_file.hpp"
#include "io/atomic_output.hpp"
#include "options.hpp"
#include "run/run_folder.hpp"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  CLI::App app("", "tsp-report");
  tsp::cli::ReportCommand cmd;
  tsp::cli::add_report_options(app, cmd);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::fprintf(stderr, "tsp-report: error: %s (see --help)\n", e.what());
    return 2;
  }
  try {
    tsp::cli::resolve_report_options(app, cmd);
  } catch (const tsp::ConfigError& e) {
    std::fprintf(stderr, "tsp-report: error: %s\n", e.what());
    return 2;
  }

  try {
    // Inputs are every file read; no output may replace one of them.
    std::vector<fs::path> inputs;
    for (const std::string& d : cmd.run_dirs)
      for (const char* f :
           {tsp::kTrackFile, tsp::kPredictionsFile, tsp::kSummaryFile, tsp::kConfigFile})
        inputs.push_back(fs::path(d) / f);
    if (!cmd.truth_path.empty()) inputs.emplace_back(cmd.truth_path);
    if (!cmd.interceptor_log.empty()) inputs.emplace_back(cmd.interceptor_log);
    if (auto* c = app.get_config_ptr(); c && c->count() > 0)
      inputs.emplace_back(c->as<std::string>());
    std::vector<tsp::eval::RunSource> sources;
    for (const std::string& d : cmd.run_dirs) {
      tsp::check_run_folder(d);
      sources.push_back({d, tsp::read_run_summary(d).input, ""});
      inputs.emplace_back(sources.back().log);
    }
    tsp::OutputSet out(cmd.out_dir, inputs);

    std::optional<tsp::eval::TimedPath> truth_file;
    if (!cmd.truth_path.empty())
      truth_file = tsp::eval::read_truth_file(cmd.truth_path, cmd.truth_reading);
    if (!cmd.interceptor_log.empty())
      cmd.settings.interceptor->log = tsp::eval::read_interceptor_log(cmd.interceptor_log);

    std::vector<tsp::eval::RunReport> reports;
    std::set<std::string> names;
    for (tsp::eval::RunSource& src : sources) {
      const tsp::eval::RunInput in =
          tsp::eval::load_run(src.folder, src.log, truth_file, cmd.truth_path,
                              tsp::eval::run_name(src.folder, names), src.truth_source,
                              cmd.truth_reading);
      reports.push_back(tsp::eval::evaluate_run(in, cmd.settings));
    }

    std::vector<tsp::eval::NamedFile> files = {
        {"summary.csv", tsp::eval::summary_csv(reports)},
        {"horizons.csv", tsp::eval::horizons_csv(reports)},
        {"errors.csv", tsp::eval::errors_csv(reports)},
        {"consistency.csv", tsp::eval::consistency_csv(reports)},
        {"autocorrelation.csv", tsp::eval::autocorrelation_csv(reports)},
        {"horizons_by_source.csv", tsp::eval::horizons_by_source_csv(reports)},
    };
    if (cmd.settings.interceptor) {
      files.emplace_back("interception.csv", tsp::eval::interception_csv(reports));
      files.emplace_back("interception_by_source.csv",
                         tsp::eval::interception_by_source_csv(reports));
    }
    if (!cmd.no_plots) {
      std::vector<tsp::eval::NamedFile> plot_inputs = files;
      plot_inputs.emplace_back("paths.csv", tsp::eval::paths_csv(reports));
      plot_inputs.emplace_back("report.json",
                               tsp::eval::report_json(reports, sources, cmd.settings));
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
    out.stage("report.json", tsp::eval::report_json(reports, sources, cmd.settings, outputs));
    out.commit();

    if (!cmd.quiet) {
      std::fputs(tsp::eval::console_summary(reports).c_str(), stdout);
      std::printf("  wrote %s/{", cmd.out_dir.c_str());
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
