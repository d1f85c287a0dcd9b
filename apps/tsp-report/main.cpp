// tsp-report: how good a track and its predictions are, from tsp-filter
// output folders and truth, as CSV tables, PNG plots and one HTML page.
#include <malloc.h>
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "batch.hpp"
#include "core/error.hpp"
#include "core/printable.hpp"
#include "evaluation/plots.hpp"
#include "evaluation/report.hpp"
#include "evaluation/report_json.hpp"
#include "evaluation/run_input.hpp"
#include "evaluation/truth_file.hpp"
#include "io/atomic_output.hpp"
#include "options.hpp"
#include "run/run_folder.hpp"

namespace fs = std::filesystem;

namespace {

bool is_run_folder(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p / tsp::kSummaryFile, ec);
}

// A folder of run folders (a tsp-filter batch's -o), not one run itself.
bool has_run_folders(const fs::path& p) {
  std::error_code ec;
  if (!fs::is_directory(p, ec) || is_run_folder(p)) return false;
  for (const auto& e : fs::directory_iterator(p, ec))
    if (is_run_folder(e.path())) return true;
  return false;
}

// Several runs side by side, one line each (summary.csv has every column).
std::string comparison_table(const std::vector<tsp::eval::RunReport>& reports) {
  const auto num = [](double v) {
    char s[32];
    std::snprintf(s, sizeof s, "%.3f", v);
    return std::isfinite(v) ? std::string(s) : std::string();
  };
  std::vector<std::vector<std::string>> rows;
  for (const tsp::eval::RunReport& r : reports) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    rows.push_back(
        {r.name, std::to_string(r.matched), num(r.track ? r.track->filtered.norm.rmse : nan),
         num(r.track ? r.track->raw.norm.rmse : nan), num(r.track ? r.track->ratio : nan),
         num(r.nees ? r.nees->mean : nan), num(r.nis ? r.nis->mean : nan)});
  }
  return "tsp-report: " + std::to_string(reports.size()) + " runs\n" +
         tsp::cli::table_text({"run", "matched", "filtered_rmse", "raw_rmse", "filtered_raw",
                               "nees_mean", "nis_mean"},
                              rows);
}

// The plot script and Chart.js: installed beside the tool
// (PREFIX/bin/tsp-report, PREFIX/share/tsp/), else where the build left
// them (the source tree's script, the build tree's copy of Chart.js), so
// that an installed tsp-report does not need the checkout it was built from.
tsp::eval::PlotScript plot_script(bool no_js) {
  tsp::eval::PlotScript script{TSP_PLOT_PYTHON, TSP_PLOT_SCRIPT, no_js ? "" : TSP_CHART_JS};
  std::error_code ec;
  const fs::path exe = fs::canonical("/proc/self/exe", ec);
  if (ec) return script;
  const fs::path data = exe.parent_path().parent_path() / TSP_INSTALLED_DATA_DIR;
  if (!fs::is_regular_file(data / "plot-report", ec)) return script;
  script.script = (data / "plot-report").string();
  if (!no_js)
    script.chart_js =
        fs::is_regular_file(data / "chart.min.js", ec) ? (data / "chart.min.js").string() : "";
  return script;
}

}  // namespace

int main(int argc, char** argv) {
  // The scores' vectors (8-16 MB each at 1 M rows, a few dozen of them in
  // turn) reused from the heap, not each mapped afresh and faulted in page by
  // page: that was a third of tsp-report's time, most of it in the kernel.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  CLI::App app("", "tsp-report");
  tsp::cli::ReportCommand cmd;
  tsp::cli::add_report_options(app, cmd);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::fprintf(stderr, "tsp-report: error: %s (see --help)\n", tsp::printable(e.what()).c_str());
    return 2;
  }
  try {
    tsp::cli::resolve_report_options(app, cmd);
  } catch (const tsp::ConfigError& e) {
    std::fprintf(stderr, "tsp-report: error: %s\n", tsp::printable(e.what()).c_str());
    return 2;
  }

  // RUN_DIRs, a folder of run folders expanded; with several, a run that
  // fails is one line and left out of the report, not the end of it.
  std::vector<tsp::cli::BatchInput> runs = tsp::cli::expand_batch_inputs(
      cmd.run_dirs, [](const fs::path& p) { return !has_run_folders(p); }, is_run_folder,
      "tsp-filter run folders");
  const bool batch = runs.size() > 1;
  std::vector<std::string> failed;  // one line each, in the order of the runs
  const auto fail = [&](std::size_t k, const std::exception& e) {
    runs[k].error = tsp::cli::failure_line(runs[k].path, tsp::printable(e.what()));
    std::fprintf(stderr, "tsp-report: error: %s\n", runs[k].error.c_str());
  };

  try {
    // Inputs are every file read; no output may replace one of them.
    std::vector<fs::path> inputs;
    for (const auto& r : runs)
      for (const char* f :
           {tsp::kTrackFile, tsp::kPredictionsFile, tsp::kSummaryFile, tsp::kConfigFile})
        inputs.push_back(fs::path(r.path) / f);
    if (!cmd.truth_path.empty()) inputs.emplace_back(cmd.truth_path);
    if (!cmd.interceptor_log.empty()) inputs.emplace_back(cmd.interceptor_log);
    if (auto* c = app.get_config_ptr(); c && c->count() > 0)
      inputs.emplace_back(c->as<std::string>());
    std::vector<tsp::eval::RunSource> sources(runs.size());
    for (std::size_t k = 0; k < runs.size(); ++k) {
      try {
        tsp::check_run_folder(runs[k].path);
        sources[k] = {runs[k].path, tsp::read_run_summary(runs[k].path).input, ""};
        inputs.emplace_back(sources[k].log);
      } catch (const std::exception& e) {
        if (!batch) throw;
        fail(k, e);
      }
    }
    tsp::OutputSet out(cmd.out_dir, inputs);

    std::optional<tsp::eval::TimedPath> truth_file;
    if (!cmd.truth_path.empty()) {
      try {
        truth_file = tsp::eval::read_truth_file(cmd.truth_path, cmd.truth_reading);
      } catch (const tsp::InputError& e) {
        // The reader names the log's flag; for the truth it is --truth-time-scale.
        std::string line = e.what();
        if (const auto at = line.find("say --time-scale "); at != std::string::npos)
          line.replace(at, 17, "say --truth-time-scale ");
        throw std::runtime_error(line);
      }
    }
    if (!cmd.interceptor_log.empty())
      cmd.settings.interceptor->log = tsp::eval::read_interceptor_log(cmd.interceptor_log);

    // Names in the order of the runs, whichever thread scores which first.
    std::set<std::string> names;
    std::vector<std::string> run_names(runs.size());
    for (std::size_t k = 0; k < runs.size(); ++k)
      if (runs[k].error.empty()) run_names[k] = tsp::eval::run_name(runs[k].path, names);
    std::vector<std::optional<tsp::eval::RunReport>> scored(runs.size());
    std::vector<std::exception_ptr> errors(runs.size());
    {
      tsp::cli::ProgressBar bar("tsp-report", runs.size(),
                                batch && tsp::cli::show_progress(cmd.quiet || cmd.json));
      tsp::cli::run_batch(runs.size(), cmd.jobs, [&](std::size_t k) {
        try {
          if (runs[k].error.empty()) {
            tsp::eval::RunSource& src = sources[k];
            const tsp::eval::RunInput in =
                tsp::eval::load_run(src.folder, src.log, truth_file, cmd.truth_path, run_names[k],
                                    src.truth_source, cmd.truth_reading);
            scored[k] = tsp::eval::evaluate_run(in, cmd.settings);
          }
        } catch (...) {
          errors[k] = std::current_exception();
        }
        bar.done();
      });
    }
    std::vector<tsp::eval::RunReport> reports;
    std::vector<tsp::eval::RunSource> scored_sources;
    for (std::size_t k = 0; k < runs.size(); ++k) {
      if (errors[k]) {
        if (!batch) std::rethrow_exception(errors[k]);
        try {
          std::rethrow_exception(errors[k]);
        } catch (const std::exception& e) {
          fail(k, e);
        }
      }
      if (!runs[k].error.empty()) continue;
      reports.push_back(std::move(*scored[k]));
      scored_sources.push_back(sources[k]);
    }
    sources = std::move(scored_sources);
    if (reports.empty()) throw std::runtime_error("every run failed; nothing written");

    // Moved in, not copied from a list: errors.csv is 140 MB at 1 M rows.
    std::vector<tsp::eval::NamedFile> files;
    files.emplace_back("summary.csv", tsp::eval::summary_csv(reports));
    files.emplace_back("horizons.csv", tsp::eval::horizons_csv(reports));
    files.emplace_back("errors.csv", tsp::eval::errors_csv(reports));
    files.emplace_back("consistency.csv", tsp::eval::consistency_csv(reports));
    files.emplace_back("autocorrelation.csv", tsp::eval::autocorrelation_csv(reports));
    files.emplace_back("horizons_by_source.csv", tsp::eval::horizons_by_source_csv(reports));
    if (cmd.settings.interceptor) {
      files.emplace_back("interception.csv", tsp::eval::interception_csv(reports));
      files.emplace_back("interception_by_source.csv",
                         tsp::eval::interception_by_source_csv(reports));
    }
    if (!cmd.no_plots) {
      std::vector<tsp::eval::NamedFile> more;
      more.emplace_back("paths.csv", tsp::eval::paths_csv(reports));
      more.emplace_back("report.json", tsp::eval::report_json(reports, sources, cmd.settings));
      for (tsp::eval::NamedFile& f : tsp::eval::draw_plots(files, more, plot_script(cmd.no_js)))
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

    for (const auto& r : runs)
      if (!r.error.empty()) failed.push_back(r.error);
    if (cmd.json) {
      nlohmann::json j =
          nlohmann::json::parse(tsp::eval::report_json(reports, sources, cmd.settings, outputs));
      j["output"] = cmd.out_dir;
      j["failed"] = failed;
      std::printf("%s\n", j.dump(2).c_str());
    } else if (!cmd.quiet) {
      std::fputs(tsp::eval::console_summary(reports).c_str(), stdout);
      if (reports.size() > 1) std::fputs(comparison_table(reports).c_str(), stdout);
      std::printf("  wrote %s/{", cmd.out_dir.c_str());
      for (std::size_t k = 0; k < outputs.size(); ++k)
        std::printf("%s%s", k ? ", " : "", outputs[k].c_str());
      std::printf("}\n");
      if (!failed.empty())
        std::printf("  %zu of %zu runs failed (above) and are left out\n", failed.size(),
                    runs.size());
    }
    return failed.empty() ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tsp-report: error: %s\n", tsp::printable(e.what()).c_str());
    return 1;
  }
}
