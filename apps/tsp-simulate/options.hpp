#pragma once
// tsp-simulate's command line: the options in their groups (Path, Sampling,
// Corruption, Output, Video), with --help's text, and the settings they
// give, read and checked.
//
//   CLI::App app{"", "tsp-simulate"};
//   SimulateOptions o;
//   add_options(app, o);
//   app.parse(argc, argv);
//   const tsp::sim::Scenario s = scenario(o);          // ConfigError naming the flag
//   if (o.wants_video()) write_video(s, video(o), files);

#include <CLI/CLI.hpp>
#include <string>

#include "simulate/scenario.hpp"
#include "simulate/video.hpp"

namespace tsp::cli {

/// The options as parsed; the values in words and lists are read by
/// scenario() and video().
struct SimulateOptions {
  sim::Scenario scenario;  ///< all but shape and seed
  std::string shape = "gerono", seed = "1";
  std::string output;  ///< -o
  bool quiet = false;
  sim::VideoOptions video;  ///< focal, target height and radius, camera speed and radius
  std::string video_path, calib_out, video_size, distortion, camera_pose;
  std::string codec = "ffv1", camera_motion = "still", background = "sky";
  bool wants_video() const { return !video_path.empty(); }
};

/// Registers every option of tsp-simulate on `app` (and its description,
/// footer and --config), to fill `o` when `app` parses.
void add_options(CLI::App& app, SimulateOptions& o);

/// The scenario: shape and seed read, and validated. Throws ConfigError.
sim::Scenario scenario(const SimulateOptions& o);

/// The video's options: WxH, the distortion and the camera pose read, and
/// validated (VideoOptions::problem). Throws ConfigError naming the option.
sim::VideoOptions video(const SimulateOptions& o);

}  // namespace tsp::cli
