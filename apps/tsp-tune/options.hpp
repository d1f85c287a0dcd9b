#pragma once
// tsp-tune's own command line: the logs, the outputs and the Tuning group,
// with --help's text and --config; the starting settings are tsp-filter's
// (FilterOptions), registered after these.
//
//   CLI::App app("", "tsp-tune");
//   TuneCommand cmd;
//   add_tune_options(app, cmd);
//   FilterOptions options(app);
//   app.parse(argc, argv);
//   const tsp::tuning::TuneOptions tuning = cmd.tune_options();   // ConfigError naming the flag

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "tuning/tuner.hpp"

namespace tsp::cli {

/// The options as parsed.
struct TuneCommand {
  std::vector<std::string> log_paths;  ///< LOG...
  std::string config_path;             ///< -o
  std::string table_path;              ///< --table; empty: none
  std::string objective_name = "likelihood";
  bool quiet = false, no_refine = false, json = false;
  tuning::TuneOptions tuning;  ///< all but the objective and refine

  /// The tuning options, the objective and refine from their words,
  /// checked (TuneOptions::problem). Throws ConfigError.
  tuning::TuneOptions tune_options() const;
};

/// Registers tsp-tune's description, its own options and --config on
/// `app`, to fill `o` when `app` parses.
void add_tune_options(CLI::App& app, TuneCommand& o);

}  // namespace tsp::cli
