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

namespace tsp::cli {

/// The options as parsed.
struct ReportCommand {
  std::vector<std::string> run_dirs;  ///< RUN_DIR...
  std::string out_dir;                ///< -o
  std::string truth_path;             ///< --truth; empty: the logs' truth columns
  bool quiet = false, no_plots = false;
  eval::ReportSettings settings;
};

/// Registers tsp-report's description, its options and --config on `app`,
/// to fill `o` when `app` parses.
void add_report_options(CLI::App& app, ReportCommand& o);

}  // namespace tsp::cli
