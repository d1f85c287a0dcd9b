#pragma once
// tsp-report's command line: the run folders, the output and the
// association and metric settings, with --help's text and --config.
//
//   CLI::App app("", "tsp-report");
//   ReportCommand cmd;
//   add_report_options(app, cmd);
//   app.parse(argc, argv);

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "evaluation/report.hpp"
#include "io/log_formats.hpp"

namespace tsp::cli {

/// The options as parsed.
struct ReportCommand {
  std::vector<std::string> run_dirs;  ///< RUN_DIR...
  std::string out_dir;                ///< -o
  std::string truth_path;             ///< --truth; empty: the logs' truth columns
  LogReadOptions truth_reading;       ///< --truth-format, --truth-delimiter, --truth-time-scale
  bool quiet = false, no_plots = false;
  bool no_js = false;  ///< --no-js: report.html with the PNGs only, no Chart.js
  bool json = false;   ///< --json: report.json on stdout instead of the console summary
  unsigned jobs = 1;   ///< -j: runs evaluated at once
  eval::ReportSettings settings;
  double from_t = 0;                        ///< --from-t, when given
  std::string interceptor;                  ///< --interceptor "E,N"
  std::string interceptor_log;              ///< --interceptor-log FILE
  double interceptor_speed = 0;             ///< --interceptor-speed, when given
  std::string association = "interpolate";  ///< --association interpolate|nearest
};

/// Registers tsp-report's description, its options and --config on `app`,
/// to fill `o` when `app` parses.
void add_report_options(CLI::App& app, ReportCommand& o);

/// After `app` parsed: checks what CLI11 cannot (finite numbers, the
/// interceptor's flags given together) and completes o.settings from them;
/// the interceptor's log is an input, for main to read into
/// o.settings.interceptor->log. Throws ConfigError naming the flag.
void resolve_report_options(const CLI::App& app, ReportCommand& o);

}  // namespace tsp::cli
