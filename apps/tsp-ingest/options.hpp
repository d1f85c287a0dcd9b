#pragma once
// tsp-ingest's command line: every setting of vision::IngestOptions as a
// flag and a config key of the same name, in groups for --help, and the
// config.toml that repeats a run.
//
//   CLI::App app(kIngestDescription, "tsp-ingest");
//   IngestCli cli;
//   add_ingest_options(app, cli);
//   app.parse(argc, argv);                                   // then cli.options is set
//   out.stage("config.toml", config_text(app, cli.video, !cli.options.pose.empty()));

#include <CLI/CLI.hpp>
#include <string>

#include "vision/ingest_options.hpp"

namespace tsp::cli {

extern const char* const kIngestDescription;

/// What the command line gives: the video, the output folder, how to run
/// and the settings.
struct IngestCli {
  std::string video, out_dir;
  bool quiet = false, benchmark = false;
  tsp::vision::IngestOptions options;
};

/// Registers every option of `cli` with `app` (--config reads them back).
void add_ingest_options(CLI::App& app, IngestCli& cli);

/// Every setting as TOML, leaving out the unset ones and, for a run
/// without a pose log, the camera mount. `video` empty: a run on
/// --detections alone (named in the comment, and repeated without VIDEO).
std::string config_text(const CLI::App& app, const std::string& video, bool pose_log,
                        const std::string& detections = "");

}  // namespace tsp::cli
