// tsp-ingest: a recorded video in, the target's pixel detections (and, with
// a calibrated camera and its pose, its positions) out.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/printable.hpp"
#include "io/atomic_output.hpp"
#include "options.hpp"
#include "overlay/overlay.hpp"
#include "run/run_folder.hpp"
#include "vision/ingest.hpp"
#include "vision/ingest_options.hpp"
#include "vision/ingest_summary.hpp"

namespace {

constexpr const char* kName = "tsp-ingest";

void print_summary(const tsp::cli::IngestCli& cli, const tsp::vision::IngestSummary& s,
                   const tsp::vision::Projection* projection, double decode,
                   const tsp::vision::ExternalDetections* external) {
  const tsp::vision::VideoStats& v = s.video;
  const tsp::vision::PlacementStats& placed = s.placement;
  std::printf("%s: %s: %zu frames (%dx%d) over %.2f s, %zu detections, %zu gaps\n", kName,
              cli.video.empty() ? external->name.c_str() : cli.video.c_str(), v.frames, v.width,
              v.height, v.t_last - v.t_first, v.detections, v.gaps);
  if (external)
    std::printf("  detections from %s (%s, %zu read): %s; %zu frames had several\n",
                external->name.c_str(), tsp::vision::format_name(external->format), external->rows,
                external->choice.c_str(), external->frames_with_several);
  if (std::isfinite(s.noise.u) && std::isfinite(s.noise.v)) {
    std::printf("  detection noise, from the data: centre %.3f, %.3f px; size %.3f px", s.noise.u,
                s.noise.v, s.noise.size);
    if (projection)
      std::printf(" (the covariance used %.3g and %.3g: --pixel-sigma, --size-sigma)",
                  s.noise_used.pixel, s.noise_used.size);
    std::printf("\n");
  }
  if (projection && projection->by_size())
    std::printf(
        "  placed by the apparent size of a %g m target: %zu, median range %.1f m (%zu at "
        "the frame's edge or a mask not placed)\n",
        cli.options.target_size, placed.placed, placed.median_range(), placed.clipped);
  else if (projection)
    std::printf("  placed on the plane up = %g m: %zu (%zu rays missed it)\n",
                cli.options.plane_height, placed.placed, placed.not_placed);
  if (projection && projection->pose_log)
    std::printf("  camera moving with %s (%zu rows over %.2f..%.2f s)\n", cli.options.pose.c_str(),
                projection->pose_log->rows.size(), projection->pose_log->t_first(),
                projection->pose_log->t_last());
  const double fps = s.seconds > 0 ? double(v.frames) / s.seconds : 0.0;
  if (cli.benchmark)
    std::printf("  speed: ingest %.1f fps, decode alone %.1f fps (ratio %.2f)\n", fps, decode,
                decode > 0 ? fps / decode : 0.0);
  std::printf("  wrote %s/{detections.csv%s, summary.json, config.toml%s}\n", cli.out_dir.c_str(),
              projection ? ", measurements.csv" : "", cli.options.overlay ? ", overlay.avi" : "");
}

// A progress bar on a terminal: frames done of the container's count.
void print_progress(std::size_t done, std::size_t all) {
  if (all > 0) {
    const int width = 30, filled = int(width * std::min(done, all) / all);
    std::fprintf(stderr, "\r%s: [%.*s%*s] %zu/%zu frames", kName, filled,
                 "##############################", width - filled, "", done, all);
  } else {
    std::fprintf(stderr, "\r%s: %zu frames", kName, done);
  }
}

// What a run without a video cannot do, and what only a run without one needs.
void check_video_choices(const tsp::cli::IngestCli& cli) {
  const tsp::vision::IngestOptions& o = cli.options;
  // The output must not take the place of the YOLO folder it reads.
  std::error_code ec;
  if (std::filesystem::equivalent(o.detections.file, cli.out_dir, ec))
    throw tsp::ConfigError("output: " + cli.out_dir +
                           " is the --detections folder; give -o another");
  // The detector's masks would not mask the file's boxes: refused, not ignored.
  if (!o.detections.file.empty() && !o.masks.empty())
    throw tsp::ConfigError(
        "mask: masks the detector's search; --detections boxes are taken as the file gives them");
  if (!cli.video.empty()) {
    if (!o.detections.frame_size.empty())
      throw tsp::ConfigError("frame-size: for --detections without a video; the video gives it");
    return;
  }
  if (o.overlay) throw tsp::ConfigError("overlay: draws on the video's frames; give VIDEO");
  if (cli.benchmark) throw tsp::ConfigError("benchmark: times decoding the video; give VIDEO");
  if (o.timestamps.empty() && !(o.timing.fps > 0))
    throw tsp::ConfigError(
        "fps: without a video, give --fps (or --timestamps) for the frame times");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(tsp::cli::kIngestDescription, kName);
  tsp::cli::IngestCli cli;
  tsp::cli::add_ingest_options(app, cli);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::fprintf(stderr, "%s: error: %s (see --help)\n", kName, tsp::printable(e.what()).c_str());
    return 2;
  }

  if (cli.video.empty() && cli.options.detections.file.empty()) {
    std::fprintf(stderr, "%s: error: VIDEO is required (or --detections FILE) (see --help)\n",
                 kName);
    return 2;
  }

  try {
    using namespace tsp::vision;
    const IngestOptions& o = cli.options;
    IngestSetup setup = set_up_ingest(o);
    check_video_choices(cli);
    std::vector<std::filesystem::path> inputs;
    if (!cli.video.empty()) inputs.push_back(cli.video);
    if (auto* c = app.get_config_ptr(); c && c->count() > 0)
      inputs.emplace_back(c->as<std::string>());
    inputs.insert(inputs.end(), setup.inputs.begin(), setup.inputs.end());
    // Refuse a bad output folder before the work; stage every file so all
    // of them appear or none does.
    tsp::OutputSet out(cli.out_dir, inputs);
    read_camera_files(o, setup);
    std::optional<tsp::RunTables> run;
    if (!o.track.empty()) run = tsp::read_run_tables(o.track);
    read_timestamps(o, setup);
    const Projection* projection = setup.projection ? &*setup.projection : nullptr;
    std::optional<ExternalDetections> external;
    if (setup.detections) external = read_external_detections(*setup.detections);
    const std::string input = cli.video.empty() ? o.detections.file : cli.video;

    const bool show_progress = !cli.quiet && ::isatty(STDERR_FILENO);
    IngestSinks sinks;
    sinks.detections = [&](std::string_view text) { out.append("detections.csv", text); };
    sinks.measurements = [&](std::string_view text) { out.append("measurements.csv", text); };
    if (show_progress) sinks.progress = print_progress;
    // OpenCV writes the overlay itself, to a temporary the set renames into
    // place with the other files (or removes).
    std::optional<tsp::overlay::OverlayVideo> overlay;
    if (o.overlay) {
      overlay.emplace(out.reserve("overlay.avi"), projection, run ? &*run : nullptr, o.track_tail);
      sinks.frame = [&](const FrameView& f) {
        // A point from a file has no size: marked as a point.
        if (!f.detection || !std::isnan(f.detection->size)) return overlay->add(f);
        Detection point = *f.detection;
        point.size = 0;
        overlay->add({f.image, &point, f.fps, f.t, f.pose});
      };
    }
    const IngestSummary s =
        external ? ingest(cli.video, *external, setup.timing, projection, sinks,
                          setup.detections->frame_size)
                 : ingest(cli.video, *setup.detector, setup.timing, projection, sinks);
    if (show_progress) std::fprintf(stderr, "\r%*s\r", 70, "");
    const double decode = cli.benchmark ? decode_fps(cli.video) : 0.0;

    out.stage("summary.json", ingest_summary_json(input, o, s, projection, decode,
                                                  external ? &*external : nullptr));
    // Every setting, so that `--config OUTDIR/config.toml` repeats the run.
    out.stage("config.toml",
              tsp::cli::config_text(app, cli.video, !o.pose.empty(), o.detections.file));
    if (overlay) overlay->close();
    out.commit();
    if (!cli.quiet) print_summary(cli, s, projection, decode, external ? &*external : nullptr);
    return 0;
  } catch (const tsp::ConfigError& e) {
    std::fprintf(stderr, "%s: error: %s\n", kName, tsp::printable(e.what()).c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", kName, tsp::printable(e.what()).c_str());
    return 1;
  }
}
