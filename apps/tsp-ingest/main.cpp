// tsp-ingest: a recorded video in, the target's pixel detections (and, with
// a calibrated fixed camera, its positions on a plane) out.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/atomic_output.hpp"
#include "number_list.hpp"
#include "overlay/overlay.hpp"
#include "run/run_folder.hpp"
#include "vision/camera.hpp"
#include "vision/detection.hpp"
#include "vision/ingest.hpp"

namespace {

using tsp::cli::number_list;

constexpr const char* kName = "tsp-ingest";

const char* kDescription =
    "tsp-ingest: the target's detections from a recorded video, and its positions.\n"
    "\n"
    "Reads VIDEO (anything OpenCV reads through FFmpeg) frame by frame and finds the\n"
    "target in each: a bright or dark blob on a uniform background (infrared against\n"
    "sky; the default), a colour range, or motion against a learnt background. Writes\n"
    "into OUTDIR: detections.csv (frame,t,u,v,size,score; a frame without a detection\n"
    "is a gap row with empty u,v) and summary.json. With --calib, a camera pose\n"
    "(--camera-pose for a fixed camera, or --pose with the own UAV's pose log and\n"
    "--mount for a moving one) and where along the ray the target is (--plane-height:\n"
    "on that plane; --target-size: at the range its apparent size gives) also\n"
    "measurements.csv, a position log for tsp-filter (t,pe,pn,r_ee,r_en,r_nn, and pu\n"
    "by size; the covariance from the detection noise, given or estimated from the\n"
    "data with auto, and the camera's pose noise, through the geometry).\n"
    "--overlay writes overlay.avi, each frame with its detection; with\n"
    "--track RUN_DIR (a tsp-filter output on these measurements) also the filtered\n"
    "track (the last --track-tail seconds, a polyline) and the predicted path made at\n"
    "the last track row before the frame (dots), seen from that frame's camera pose.\n"
    "\n"
    "Angles: world east-north-up, body forward-left-up. yaw,pitch,roll [deg] turn a\n"
    "frame in that order (ZYX): yaw about up, counter-clockwise from east; pitch\n"
    "nose up; roll about forward, right side down. The pose log (CSV, header):\n"
    "t; pe,pn,pu (or x,y,z) [m]; attitude body to world as qw,qx,qy,qz or\n"
    "roll,pitch,yaw [deg]; other columns skipped. It is interpolated to each\n"
    "frame's time (position linear, attitude slerp) and must cover the video.\n"
    "\n"
    "Example: tsp-ingest clip4.avi -o out/clip4 --mask 0,0,640,90\n";

// The median of `v` (sorted in place); 0 when empty.
double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

nlohmann::json summary_json(const std::string& video, const std::string& detector,
                            const tsp::vision::IngestSummary& s,
                            const tsp::vision::Projection* projection, bool overlay,
                            const std::string& track_dir, double decode_fps) {
  const bool projected = projection != nullptr;
  using nlohmann::json;
  json j;
  j["tool"] = kName;
  j["input"] = std::filesystem::absolute(video).lexically_normal().string();
  j["detector"] = detector;
  j["frames"] = s.video.frames;
  j["detections"] = s.video.detections;
  j["gaps"] = s.video.gaps;
  j["full_frame_searches"] = s.video.full_searches;
  j["frame_size"] = {s.video.width, s.video.height};
  j["time"] = {{"source", s.video.time_source},
               {"start", s.video.t_first},
               {"end", s.video.t_last},
               {"covered", s.video.t_last - s.video.t_first},
               {"container_fps", s.video.container_fps}};
  j["outputs"] = {"detections.csv", "summary.json", "config.toml"};
  if (overlay) j["outputs"].push_back("overlay.avi");
  if (!track_dir.empty())
    j["overlay_track"] = std::filesystem::absolute(track_dir).lexically_normal().string();
  if (projected) {
    j["placed"] = s.placement.placed;
    j["not_placed"] = s.placement.not_placed;
    const tsp::vision::PlacementNoise& noise = s.noise_used;
    if (projection->by_size())
      j["placement"] = {{"by", "size"},
                        {"target_size", *projection->target_size},
                        {"size_sigma", noise.size},
                        {"size_sigma_from_data", projection->auto_size},
                        {"clipped", s.placement.clipped}};
    else
      j["placement"] = {{"by", "plane"},
                        {"plane_height", projection->plane_height},
                        {"height_sigma", noise.height}};
    j["placement"]["pixel_sigma"] = noise.pixel;
    j["placement"]["pixel_sigma_from_data"] = projection->auto_pixel;
    j["placement"]["attitude_sigma_deg"] = noise.attitude_deg;
    j["placement"]["position_sigma"] = noise.position;
    if (!s.placement.ranges.empty())
      j["range"] = {
          {"min", *std::min_element(s.placement.ranges.begin(), s.placement.ranges.end())},
          {"median", median(s.placement.ranges)},
          {"max", *std::max_element(s.placement.ranges.begin(), s.placement.ranges.end())}};
    if (const auto& log = projection->pose_log) {
      const tsp::vision::CameraMount& m = projection->mount;
      j["camera"] = {{"pose_log", std::filesystem::absolute(log->name).lexically_normal().string()},
                     {"pose_rows", log->rows.size()},
                     {"pose_covers", {log->t_first(), log->t_last()}},
                     {"mount_yaw_pitch_roll_deg", {m.yaw_deg, m.pitch_deg, m.roll_deg}},
                     {"mount_offset", {m.offset.x(), m.offset.y(), m.offset.z()}}};
    } else {
      j["camera"] = "fixed";
    }
    j["outputs"].push_back("measurements.csv");
  }
  // NaN (too few consecutive detections) is written as null.
  j["detection_noise"] = {{"u_px", s.noise.u}, {"v_px", s.noise.v}, {"size_px", s.noise.size}};
  j["elapsed_seconds"] = s.seconds;
  j["ingest_fps"] = s.seconds > 0 ? double(s.video.frames) / s.seconds : 0.0;
  if (decode_fps > 0) {
    j["decode_fps"] = decode_fps;
    j["ingest_over_decode"] = j["ingest_fps"].get<double>() / decode_fps;
  }
  return j;
}

// Every setting as TOML, leaving out the unset ones (an empty list or
// string would not read back) and the camera mount of a run without a pose
// log (a fixed camera refuses one).
std::string config_text(const CLI::App& app, const std::string& video, bool pose_log) {
  std::string text = "# tsp-ingest settings of the run on " + video +
                     "\n# repeat it with: tsp-ingest VIDEO -o OUTDIR --config config.toml\n";
  std::istringstream in(app.config_to_str(true, false));
  for (std::string line; std::getline(in, line);) {
    auto ends = [&](std::string_view tail) {
      return line.size() >= tail.size() &&
             line.compare(line.size() - tail.size(), tail.size(), tail) == 0;
    };
    const bool unset = ends("=[]") || ends("=\"[]\"") || ends("=\"\"");
    const bool mount = line.rfind("mount", 0) == 0;
    if (!unset && (pose_log || !mount)) text += line + "\n";
  }
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(kDescription, kName);
  app.get_formatter()->column_width(36);
  std::string video, out_dir, detector_name = "blob", polarity = "bright";
  bool quiet = false, benchmark = false, overlay = false;
  std::vector<std::string> masks;
  tsp::vision::DetectorSettings ds;
  tsp::vision::BlobSettings blob;
  tsp::vision::MotionSettings motion;
  std::string hsv_min = "0,100,100", hsv_max = "10,255,255";
  tsp::vision::FrameTiming timing;
  std::string track_dir;
  double track_tail = 3.0;
  std::string calib, camera_pose, pose_file, mount = "0,0,0", mount_offset = "0,0,0";
  double plane_height = std::nan(""), target_size = std::nan("");
  tsp::vision::PlacementNoise noise;

  app.option_defaults()->always_capture_default();
  app.add_option("VIDEO", video, "the video to read")->required()->configurable(false);
  app.add_option("-o,--output", out_dir, "output folder (created if missing)")
      ->required()
      ->configurable(false);
  app.add_flag("-q,--quiet", quiet, "print nothing but errors; no progress bar")
      ->configurable(false);
  app.set_config("--config", "", "read settings from a TOML file (keys: the long option names)");
  app.allow_config_extras(false);

  const std::string g_det = "Detector";
  app.add_option("--detector", detector_name,
                 "blob (bright/dark on a uniform background), "
                 "color (HSV range) or motion (MOG2)")
      ->check(CLI::IsMember({"blob", "color", "motion"}))
      ->group(g_det);
  app.add_option("--polarity", polarity, "blob: the target is brighter or darker than around it")
      ->check(CLI::IsMember({"bright", "dark"}))
      ->group(g_det);
  app.add_option("--threshold", blob.threshold, "blob: top-hat contrast of a target pixel [grey]")
      ->group(g_det);
  app.add_option("--background-radius", blob.background_radius,
                 "blob: half-size of the background square, above the target's half-size [px]")
      ->group(g_det);
  app.add_option("--hsv-min", hsv_min, "color: lower H,S,V (H 0..180; H above hsv-max wraps)")
      ->group(g_det);
  app.add_option("--hsv-max", hsv_max, "color: upper H,S,V")->group(g_det);
  app.add_option("--history", motion.history, "motion: frames of background history")->group(g_det);
  app.add_option("--var-threshold", motion.var_threshold,
                 "motion: squared distance of a foreground pixel")
      ->group(g_det);

  const std::string g_gate = "Gates and morphology";
  app.add_option("--mask", masks, "x,y,w,h: never detect in this rectangle (overlay); repeatable")
      ->group(g_gate);
  app.add_option("--min-area", ds.min_area, "blob area at least [px]")->group(g_gate);
  app.add_option("--max-area", ds.max_area, "blob area at most [px]")->group(g_gate);
  app.add_option("--max-extent", ds.max_extent, "longer side of its box at most [px]")
      ->group(g_gate);
  app.add_option("--max-aspect", ds.max_aspect, "longer over shorter side at most")->group(g_gate);
  app.add_option("--min-score", ds.min_score,
                 "contrast over the surroundings' std at least (rejects textured background)")
      ->group(g_gate);
  app.add_option("--noise-floor", ds.noise_floor, "std used for a flat (clipped) background")
      ->group(g_gate);
  app.add_option("--close-radius", ds.close_radius, "morphological closing radius [px], 0 off")
      ->group(g_gate);
  app.add_option("--open-radius", ds.open_radius, "morphological opening radius [px], 0 off")
      ->group(g_gate);

  const std::string g_search = "Search";
  app.add_option("--window", ds.window,
                 "half-size of the search window about the predicted position [px]; 0: always "
                 "the whole frame")
      ->group(g_search);
  app.add_option("--lost-after", ds.lost_after,
                 "frames without a detection before the whole frame is searched")
      ->group(g_search);
  app.add_option("--max-jump", ds.max_jump,
                 "farthest from the prediction a detection may be [px]; 0: the window")
      ->group(g_search);

  const std::string g_time = "Time";
  app.add_option("--fps", timing.fps, "frame k at start + k/fps; 0: the container's times")
      ->group(g_time);
  app.add_option("--start", timing.start, "time of frame 0 with --fps [s]")->group(g_time);
  std::string timestamps;
  app.add_option("--timestamps", timestamps,
                 "per-frame times: one per line, in seconds, frame 0 first (wins over --fps)")
      ->group(g_time);
  app.add_option("--time-offset", timing.offset, "added to every frame time (video to log) [s]")
      ->group(g_time);

  const std::string g_proj =
      "Projection (--calib, one of --camera-pose, --pose and one of --plane-height, "
      "--target-size)";
  app.add_option("--calib", calib,
                 "OpenCV calibration (FileStorage YAML/XML/JSON: camera_matrix, "
                 "distortion_coefficients, image_width, image_height)")
      ->group(g_proj);
  app.add_option("--camera-pose", camera_pose,
                 "fixed camera: e,n,u [m] and yaw,pitch,roll [deg] (yaw: optical axis "
                 "counter-clockwise from east; pitch up)")
      ->group(g_proj);
  app.add_option("--pose", pose_file,
                 "moving camera: the own UAV's pose log (CSV: t, pe,pn,pu, qw,qx,qy,qz or "
                 "roll,pitch,yaw [deg])")
      ->group(g_proj);
  app.add_option("--mount", mount,
                 "with --pose: yaw,pitch,roll [deg] of the camera on the body (0,0,0: looking "
                 "along body +x, image up = body up)")
      ->group(g_proj);
  app.add_option("--mount-offset", mount_offset,
                 "with --pose: x,y,z of the camera in the body frame (forward, left, up) [m]")
      ->group(g_proj);
  app.add_option("--plane-height", plane_height, "the target flies at up = this [m]")
      ->capture_default_str()
      ->default_str("")
      ->group(g_proj);
  app.add_option("--target-size", target_size,
                 "the target is this wide [m] (a sphere's diameter; else the disc of its mean "
                 "apparent area): placed at the range its apparent size gives, with pu")
      ->capture_default_str()
      ->default_str("")
      ->group(g_proj);
  const std::string g_noise = "Measurement covariance (one sigma each, independent)";
  std::string pixel_sigma = "0.5", size_sigma = "0.5";
  app.add_option("--pixel-sigma", pixel_sigma,
                 "detection noise of the centre, per axis [px]; auto: estimated from the "
                 "detections (their fourth differences)")
      ->group(g_noise);
  app.add_option("--size-sigma", size_sigma,
                 "with --target-size: detection noise of the apparent size [px]; auto: as for "
                 "the centre")
      ->group(g_noise);
  app.add_option("--attitude-sigma", noise.attitude_deg,
                 "the camera's attitude, about each axis [deg] (IMU and mount error)")
      ->group(g_noise);
  app.add_option("--position-sigma", noise.position, "the camera's position, per axis [m]")
      ->group(g_noise);
  app.add_option("--height-sigma", noise.height,
                 "with --plane-height: how far the target's height may be off it [m]")
      ->group(g_noise);
  app.add_flag("--overlay", overlay,
               "also write overlay.avi: every frame with its detection marked (MJPG)")
      ->group("Output");
  app.add_option("--track", track_dir,
                 "with --overlay and a projection: a tsp-filter output folder; draws its "
                 "filtered track (polyline) and predicted path (dots) on each frame")
      ->group("Output");
  app.add_option("--track-tail", track_tail,
                 "with --track: seconds of track drawn behind each frame")
      ->group("Output");
  app.add_flag("--benchmark", benchmark,
               "also decode the video alone and report ingest fps against decode fps")
      ->group("Output");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::fprintf(stderr, "%s: error: %s (see --help)\n", kName, e.what());
    return 2;
  }

  try {
    using namespace tsp::vision;
    for (const std::string& m : masks) {
      const std::vector<double> r = number_list("mask", m, 4);
      ds.masks.emplace_back(int(r[0]), int(r[1]), int(r[2]), int(r[3]));
    }
    blob.polarity = polarity == "dark" ? Polarity::dark : Polarity::bright;
    std::unique_ptr<Detector> detector;
    if (detector_name == "blob") {
      detector = std::make_unique<BlobDetector>(ds, blob);
    } else if (detector_name == "color") {
      const std::vector<double> a = number_list("hsv-min", hsv_min, 3);
      const std::vector<double> b = number_list("hsv-max", hsv_max, 3);
      detector = std::make_unique<ColorDetector>(
          ds, ColorSettings{{a[0], a[1], a[2]}, {b[0], b[1], b[2]}});
    } else {
      detector = std::make_unique<MotionDetector>(ds, motion);
    }
    if (timing.fps < 0 || !std::isfinite(timing.fps))
      throw tsp::ConfigError("fps: must be positive (or 0 for the container's times)");

    if (!camera_pose.empty() && !pose_file.empty())
      throw tsp::ConfigError("camera-pose and pose: give one (a fixed camera or a pose log)");
    if (!std::isnan(plane_height) && !std::isnan(target_size))
      throw tsp::ConfigError(
          "plane-height and target-size: give one (the target on a plane, or at the range "
          "its size gives)");
    const bool has_pose = !camera_pose.empty() || !pose_file.empty();
    const bool has_place = !std::isnan(plane_height) || !std::isnan(target_size);
    const int given = !calib.empty() + has_pose + has_place;
    if (given != 0 && given != 3)
      throw tsp::ConfigError(
          "projection needs all of --calib, --camera-pose (or --pose) and --plane-height (or "
          "--target-size)");
    if (!track_dir.empty() && !overlay)
      throw tsp::ConfigError("track: draws on the overlay; give --overlay");
    if (!track_dir.empty() && given != 3)
      throw tsp::ConfigError(
          "track: needs the projection (--calib, --camera-pose or --pose, --plane-height or "
          "--target-size)");
    if (!(track_tail > 0)) throw tsp::ConfigError("track-tail: must be positive");
    const bool auto_pixel = pixel_sigma == "auto", auto_size = size_sigma == "auto";
    if (!auto_pixel) noise.pixel = number_list("pixel-sigma", pixel_sigma, 1)[0];
    if (!auto_size) noise.size = number_list("size-sigma", size_sigma, 1)[0];
    if (!(noise.pixel > 0)) throw tsp::ConfigError("pixel-sigma: must be positive or auto");
    if (!(noise.size > 0)) throw tsp::ConfigError("size-sigma: must be positive or auto");
    for (const auto& [name, sigma] : {std::pair{"attitude-sigma", noise.attitude_deg},
                                      {"position-sigma", noise.position},
                                      {"height-sigma", noise.height}})
      if (!(sigma >= 0 && std::isfinite(sigma)))
        throw tsp::ConfigError(std::string(name) + ": must be 0 or positive");
    if (!std::isnan(target_size) && !(target_size > 0 && std::isfinite(target_size)))
      throw tsp::ConfigError("target-size: must be positive");
    std::optional<Projection> projection;
    std::vector<std::filesystem::path> inputs{video};
    if (auto* c = app.get_config_ptr(); c && c->count() > 0)
      inputs.emplace_back(c->as<std::string>());
    if (!timestamps.empty()) inputs.emplace_back(timestamps);
    const std::vector<double> m = number_list("mount", mount, 3);
    const std::vector<double> mo = number_list("mount-offset", mount_offset, 3);
    const bool mounted = m != std::vector<double>(3, 0.0) || mo != std::vector<double>(3, 0.0);
    if (mounted && pose_file.empty())
      throw tsp::ConfigError(
          "mount, mount-offset: place the camera on the body of a --pose log; a fixed "
          "--camera-pose gives the camera's own position and angles");
    if (given == 3) {
      inputs.emplace_back(calib);
      projection.emplace();
      if (!camera_pose.empty()) {
        const std::vector<double> p = number_list("camera-pose", camera_pose, 6);
        projection->pose.position = {p[0], p[1], p[2]};
        projection->pose.yaw_deg = p[3];
        projection->pose.pitch_deg = p[4];
        projection->pose.roll_deg = p[5];
      } else {
        inputs.emplace_back(pose_file);
        projection->mount = {m[0], m[1], m[2], {mo[0], mo[1], mo[2]}};
      }
      if (std::isnan(target_size))
        projection->plane_height = plane_height;
      else
        projection->target_size = target_size;
      projection->noise = noise;
      projection->auto_pixel = auto_pixel;
      projection->auto_size = auto_size && !std::isnan(target_size);
    }

    // Refuse a bad output folder before the work; stage every file so all
    // of them appear or none does.
    tsp::OutputSet out(out_dir, inputs);
    if (projection) projection->camera = read_calibration(calib);
    if (projection && !pose_file.empty()) projection->pose_log = read_pose_log(pose_file);
    std::optional<tsp::RunTables> run;
    if (!track_dir.empty()) run = tsp::read_run_tables(track_dir);
    if (!timestamps.empty()) {
      timing.times = read_frame_times(timestamps);
      timing.times_file = timestamps;
    }

    const bool show_progress = !quiet && ::isatty(STDERR_FILENO);
    IngestSinks sinks;
    sinks.detections = [&](std::string_view text) { out.append("detections.csv", text); };
    sinks.measurements = [&](std::string_view text) { out.append("measurements.csv", text); };
    sinks.progress = [&](std::size_t done, std::size_t all) {
      if (!show_progress) return;
      if (all > 0) {
        const int width = 30, filled = int(width * std::min(done, all) / all);
        std::fprintf(stderr, "\r%s: [%.*s%*s] %zu/%zu frames", kName, filled,
                     "##############################", width - filled, "", done, all);
      } else {
        std::fprintf(stderr, "\r%s: %zu frames", kName, done);
      }
    };
    // OpenCV writes the overlay itself, to a temporary the set renames into
    // place with the other files (or removes).
    std::optional<tsp::overlay::OverlayVideo> overlay_video;
    if (overlay) {
      overlay_video.emplace(out.reserve("overlay.avi"), projection ? &*projection : nullptr,
                            run ? &*run : nullptr, track_tail);
      sinks.frame = [&](const FrameView& f) { overlay_video->add(f); };
    }
    const IngestSummary s =
        ingest(video, *detector, timing, projection ? &*projection : nullptr, sinks);
    if (show_progress) std::fprintf(stderr, "\r%*s\r", 70, "");
    const double decode = benchmark ? decode_fps(video) : 0.0;

    out.stage("summary.json",
              summary_json(video, detector_name, s, projection ? &*projection : nullptr, overlay,
                           track_dir, decode)
                      .dump(2) +
                  "\n");
    // Every setting, so that `--config OUTDIR/config.toml` repeats the run.
    out.stage("config.toml", config_text(app, video, !pose_file.empty()));
    if (overlay_video) overlay_video->close();
    out.commit();

    if (!quiet) {
      std::printf("%s: %s: %zu frames (%dx%d) over %.2f s, %zu detections, %zu gaps\n", kName,
                  video.c_str(), s.video.frames, s.video.width, s.video.height,
                  s.video.t_last - s.video.t_first, s.video.detections, s.video.gaps);
      if (std::isfinite(s.noise.u) && std::isfinite(s.noise.v)) {
        std::printf("  detection noise, from the data: centre %.3f, %.3f px; size %.3f px",
                    s.noise.u, s.noise.v, s.noise.size);
        if (projection)
          std::printf(" (the covariance used %.3g and %.3g: --pixel-sigma, --size-sigma)",
                      s.noise_used.pixel, s.noise_used.size);
        std::printf("\n");
      }
      if (projection && projection->by_size())
        std::printf(
            "  placed by the apparent size of a %g m target: %zu, median range %.1f m (%zu at "
            "the frame's edge or a mask not placed)\n",
            target_size, s.placement.placed, median(s.placement.ranges), s.placement.clipped);
      else if (projection)
        std::printf("  placed on the plane up = %g m: %zu (%zu rays missed it)\n", plane_height,
                    s.placement.placed, s.placement.not_placed);
      if (projection && projection->pose_log)
        std::printf("  camera moving with %s (%zu rows over %.2f..%.2f s)\n", pose_file.c_str(),
                    projection->pose_log->rows.size(), projection->pose_log->t_first(),
                    projection->pose_log->t_last());
      const double fps = s.seconds > 0 ? double(s.video.frames) / s.seconds : 0.0;
      if (benchmark)
        std::printf("  speed: ingest %.1f fps, decode alone %.1f fps (ratio %.2f)\n", fps, decode,
                    decode > 0 ? fps / decode : 0.0);
      std::printf("  wrote %s/{detections.csv%s, summary.json, config.toml%s}\n", out_dir.c_str(),
                  projection ? ", measurements.csv" : "", overlay ? ", overlay.avi" : "");
    }
    return 0;
  } catch (const tsp::ConfigError& e) {
    std::fprintf(stderr, "%s: error: %s\n", kName, e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", kName, e.what());
    return 1;
  }
}
