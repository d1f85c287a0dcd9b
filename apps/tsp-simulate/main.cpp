// tsp-simulate: writes a synthetic position log with truth, and optionally
// the video of the flight (see lib/simulate).

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "command_line.hpp"
#include "core/error.hpp"
#include "core/printable.hpp"
#include "io/atomic_output.hpp"
#include "options.hpp"
#include "simulate/scenario.hpp"
#include "simulate/video.hpp"

namespace {

constexpr const char* kName = "tsp-simulate";

std::string one_line(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r'))
    text.pop_back();
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  return tsp::printable(text);
}

int fail(const std::string& message, int code) {
  std::cerr << kName << ": error: " << one_line(message) << '\n';
  return code;
}

std::string seconds(double d) {
  char buf[64];
  const bool tenths = std::fabs(d * 10.0 - std::round(d * 10.0)) < 1e-9;
  std::snprintf(buf, sizeof buf, tenths ? "%.1f" : "%.6g", d);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    CLI::App app{"", kName};
    tsp::cli::SimulateOptions o;
    tsp::cli::add_options(app, o);
    try {
      app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
      return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
      return app.exit(e);
    } catch (const CLI::ConfigError& e) {
      return fail(std::string("--config: ") + e.what(), 2);
    } catch (const CLI::ParseError& e) {
      return fail(e.what(), 2);
    }

    const tsp::sim::Scenario s = tsp::cli::scenario(o);
    const tsp::sim::VideoOptions video = o.wants_video() ? tsp::cli::video(o) : o.video;

    std::vector<std::filesystem::path> inputs;
    if (const CLI::Option* config = app.get_config_ptr(); config && config->count() > 0)
      inputs.emplace_back(config->as<std::string>());
    // -o, --video and --calib-out may name different folders, so the set
    // names each output by its own path rather than by one folder; a failure
    // at any of them, the CSV's commit included, leaves none behind. The CSV
    // is staged first so that a clash with an input stops before rendering.
    tsp::OutputSet files = tsp::OutputSet::in_existing_folders(inputs);
    const std::vector<tsp::sim::Sample> samples = tsp::sim::simulate(s);
    files.stage(o.output, tsp::sim::to_csv(s, samples, tsp::cli::command_line(kName, argc, argv)));
    if (o.wants_video()) tsp::sim::write_video(s, video, files);
    files.commit();

    if (!o.quiet) {
      const tsp::sim::Summary sum = tsp::sim::summarize(samples);
      std::cerr << "wrote " << o.output << ": " << sum.samples << " samples, " << sum.gaps
                << " gaps" << (s.omit_missing ? " (omitted)" : "") << ", " << sum.outliers
                << " outliers, " << seconds(s.duration) << " s\n";
      if (o.wants_video())
        std::cerr << "wrote " << o.video_path << " and its calibration"
                  << (video.camera.motion != tsp::sim::CameraMotion::Still ? ", pose log" : "")
                  << (video.truth_boxes ? ", truth boxes" : "") << "\n";
    }
    return 0;
  } catch (const tsp::ConfigError& e) {
    return fail(e.what(), 2);
  } catch (const tsp::OutputError& e) {
    return fail(e.what(), 1);
  } catch (const std::exception& e) {
    return fail(e.what(), 1);
  } catch (...) {
    return fail("unexpected failure", 1);
  }
}
