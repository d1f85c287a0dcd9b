#include "options.hpp"

#include "config_format.hpp"

#include <sstream>
#include <string_view>

namespace tsp::cli {

const char* const kIngestDescription =
    "tsp-ingest: the target's detections from a recorded video, and its positions.\n"
    "\n"
    "Reads VIDEO (anything OpenCV reads through FFmpeg) frame by frame and finds the\n"
    "target in each: a bright or dark blob on a uniform background (infrared against\n"
    "sky; the default), a colour range, or motion against a learnt background. Writes\n"
    "into OUTDIR: detections.csv (frame,t,u,v,size,score,confidence; a frame without\n"
    "a detection is a gap row with empty u,v) and summary.json. With --calib, a camera\n"
    "pose (--camera-pose for a fixed camera, or --pose with the own UAV's pose log and\n"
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
    "--detections FILE takes another detector's boxes (MOT CSV, YOLO labels, or a\n"
    "CSV frame,u,v[,w,h][,score]) in place of running one; without VIDEO, frame k\n"
    "is at --start + k/--fps (or --timestamps).\n"
    "\n"
    "Example: tsp-ingest clip4.avi -o out/clip4 --mask 0,0,640,90\n";

namespace {

void add_detector_options(CLI::App& app, tsp::vision::IngestOptions& o) {
  const std::string g_det = "Detector";
  app.add_option("--detector", o.detector,
                 "blob (bright/dark on a uniform background), contrast (brighter/darker "
                 "than every direction around), color (HSV range) or motion (MOG2)")
      ->check(CLI::IsMember({"blob", "contrast", "color", "motion"}))
      ->group(g_det);
  app.add_option("--polarity", o.polarity, "blob: the target is brighter or darker than around it")
      ->check(CLI::IsMember({"bright", "dark"}))
      ->group(g_det);
  app.add_option("--threshold", o.blob.threshold, "blob: top-hat contrast of a target pixel [grey]")
      ->group(g_det);
  app.add_option("--background-radius", o.blob.background_radius,
                 "blob: half-size of the background square, above the target's half-size [px]")
      ->group(g_det);
  app.add_option("--contrast-threshold", o.contrast.threshold,
                 "contrast: least contrast against every neighbouring cell [grey]")
      ->group(g_det);
  app.add_option("--hsv-min", o.hsv_min, "color: lower H,S,V (H 0..180; H above hsv-max wraps)")
      ->group(g_det);
  app.add_option("--hsv-max", o.hsv_max, "color: upper H,S,V")->group(g_det);
  app.add_option("--history", o.motion.history, "motion: frames of background history")
      ->group(g_det);
  app.add_option("--var-threshold", o.motion.var_threshold,
                 "motion: squared distance of a foreground pixel")
      ->group(g_det);
}

void add_gate_options(CLI::App& app, tsp::vision::IngestOptions& o) {
  const std::string g_gate = "Gates and morphology";
  app.add_option("--mask", o.masks, "x,y,w,h: never detect in this rectangle (overlay); repeatable")
      ->group(g_gate);
  app.add_option("--min-area", o.gates.min_area, "blob area at least [px]")->group(g_gate);
  app.add_option("--max-area", o.gates.max_area, "blob area at most [px]")->group(g_gate);
  app.add_option("--max-extent", o.gates.max_extent, "longer side of its box at most [px]")
      ->group(g_gate);
  app.add_option("--max-aspect", o.gates.max_aspect, "longer over shorter side at most")
      ->group(g_gate);
  app.add_option("--min-score", o.gates.min_score,
                 "contrast over the surroundings' std at least (rejects textured background)")
      ->group(g_gate);
  app.add_option("--noise-floor", o.gates.noise_floor, "std used for a flat (clipped) background")
      ->group(g_gate);
  app.add_option("--close-radius", o.gates.close_radius, "morphological closing radius [px], 0 off")
      ->group(g_gate);
  app.add_option("--open-radius", o.gates.open_radius, "morphological opening radius [px], 0 off")
      ->group(g_gate);

  const std::string g_search = "Search";
  app.add_option("--window", o.gates.window,
                 "half-size of the search window about the predicted position [px]; 0: always "
                 "the whole frame")
      ->group(g_search);
  app.add_option("--lost-after", o.gates.lost_after,
                 "frames without a detection before the whole frame is searched")
      ->group(g_search);
  app.add_option("--max-jump", o.gates.max_jump,
                 "farthest from the prediction a detection may be [px]; 0: the window")
      ->group(g_search);
  app.add_option("--clutter-every", o.gates.clutter_every,
                 "static clutter (overlay text, reticle, lamps): sample the candidates every N "
                 "frames, masking pixels that keep firing; 0: off")
      ->group(g_search);
  app.add_option("--clutter-samples", o.gates.clutter_samples,
                 "static clutter: samples remembered (1..8; the first this many frames are "
                 "sampled before detection starts)")
      ->group(g_search);
  app.add_option("--clutter-fired", o.gates.clutter_fired,
                 "static clutter: a pixel a candidate in at least this many of them is masked")
      ->group(g_search);
}

void add_external_options(CLI::App& app, tsp::vision::IngestOptions& o) {
  const std::string g = "Detections from another detector (in place of --detector)";
  tsp::vision::ExternalDetectionOptions& d = o.detections;
  app.add_option("--detections", d.file,
                 "per-frame boxes or points of another detector: a MOT CSV, a folder of YOLO "
                 "NAME_<frame>.txt, or a CSV frame,u,v[,w,h][,score]; VIDEO then optional")
      ->type_name("FILE")
      ->group(g);
  app.add_option("--detections-format", d.format, "mot, yolo or csv (default: from the content)")
      ->check(CLI::IsMember({"mot", "yolo", "csv"}))
      ->group(g);
  app.add_option("--detections-id", d.id,
                 "MOT: only this track id (default: the highest conf box of each frame)")
      ->type_name("N")
      ->group(g);
  app.add_option("--detections-class", d.class_id, "YOLO: only this class")
      ->type_name("K")
      ->group(g);
  app.add_option("--detections-first-frame", d.first_frame,
                 "the file's number of the video's first frame (default: 1 for MOT and YOLO, 0 "
                 "for CSV)")
      ->type_name("N")
      ->group(g);
  app.add_option("--detections-origin", d.origin,
                 "MOT: the number of the top-left pixel in bb_left, bb_top (default 1, the MOT "
                 "devkit's; 0 for OpenCV boxes)")
      ->type_name("0|1")
      ->group(g);
  app.add_option("--frame-size", d.frame_size,
                 "WxH: the frame without a video (YOLO's normalised boxes need it; default: the "
                 "calibration's)")
      ->type_name("WxH")
      ->group(g);
}

void add_time_options(CLI::App& app, tsp::vision::IngestOptions& o) {
  const std::string g_time = "Time";
  app.add_option("--fps", o.timing.fps, "frame k at start + k/fps; 0: the container's times")
      ->group(g_time);
  app.add_option("--start", o.timing.start, "time of frame 0 with --fps [s]")->group(g_time);
  app.add_option("--timestamps", o.timestamps,
                 "per-frame times: one per line, in seconds, frame 0 first (wins over --fps)")
      ->group(g_time);
  app.add_option("--time-offset", o.timing.offset, "added to every frame time (video to log) [s]")
      ->group(g_time);
}

void add_projection_options(CLI::App& app, tsp::vision::IngestOptions& o) {
  const std::string g_proj =
      "Projection (--calib, one of --camera-pose, --pose and one of --plane-height, "
      "--target-size)";
  app.add_option("--calib", o.calib,
                 "OpenCV calibration (FileStorage YAML/XML/JSON: camera_matrix, "
                 "distortion_coefficients, image_width, image_height)")
      ->group(g_proj);
  app.add_option("--camera-pose", o.camera_pose,
                 "fixed camera: e,n,u [m] and yaw,pitch,roll [deg] (yaw: optical axis "
                 "counter-clockwise from east; pitch up)")
      ->group(g_proj);
  app.add_option("--pose", o.pose,
                 "moving camera: the own UAV's pose log (CSV: t, pe,pn,pu, qw,qx,qy,qz or "
                 "roll,pitch,yaw [deg])")
      ->group(g_proj);
  app.add_option("--mount", o.mount,
                 "with --pose: yaw,pitch,roll [deg] of the camera on the body (0,0,0: looking "
                 "along body +x, image up = body up)")
      ->group(g_proj);
  app.add_option("--mount-offset", o.mount_offset,
                 "with --pose: x,y,z of the camera in the body frame (forward, left, up) [m]")
      ->group(g_proj);
  app.add_option("--plane-height", o.plane_height, "the target flies at up = this [m]")
      ->capture_default_str()
      ->default_str("")
      ->group(g_proj);
  app.add_option("--target-size", o.target_size,
                 "the target is this wide [m] (a sphere's diameter; else the disc of its mean "
                 "apparent area): placed at the range its apparent size gives, with pu")
      ->capture_default_str()
      ->default_str("")
      ->group(g_proj);
}

void add_noise_options(CLI::App& app, tsp::vision::IngestOptions& o) {
  const std::string g_noise = "Measurement covariance (one sigma each, independent)";
  app.add_option("--pixel-sigma", o.pixel_sigma,
                 "detection noise of the centre, per axis [px]; auto: estimated from the "
                 "detections (their fourth differences)")
      ->group(g_noise);
  app.add_option("--size-sigma", o.size_sigma,
                 "with --target-size: detection noise of the apparent size [px]; auto: as for "
                 "the centre")
      ->group(g_noise);
  app.add_option("--attitude-sigma", o.noise.attitude_deg,
                 "the camera's attitude, about each axis [deg] (IMU and mount error)")
      ->group(g_noise);
  app.add_option("--position-sigma", o.noise.position, "the camera's position, per axis [m]")
      ->group(g_noise);
  app.add_option("--height-sigma", o.noise.height,
                 "with --plane-height: how far the target's height may be off it [m]")
      ->group(g_noise);
}

void add_output_options(CLI::App& app, IngestCli& cli) {
  tsp::vision::IngestOptions& o = cli.options;
  app.add_flag("--overlay", o.overlay,
               "also write overlay.avi: every frame with its detection marked (MJPG)")
      ->group("Output");
  app.add_option("--track", o.track,
                 "with --overlay and a projection: a tsp-filter output folder; draws its "
                 "filtered track (polyline) and predicted path (dots) on each frame")
      ->group("Output");
  app.add_option("--track-tail", o.track_tail,
                 "with --track: seconds of track drawn behind each frame")
      ->group("Output");
  app.add_flag("--benchmark", cli.benchmark,
               "also decode the video alone and report ingest fps against decode fps")
      ->group("Output");
}

}  // namespace

void add_ingest_options(CLI::App& app, IngestCli& cli) {
  app.get_formatter()->column_width(36);
  app.option_defaults()->always_capture_default();
  app.add_option("VIDEO", cli.video,
                 "the video to read (with --detections, optional: then --fps or --timestamps)")
      ->configurable(false);
  app.add_option("-o,--output", cli.out_dir, "output folder (created if missing)")
      ->required()
      ->configurable(false);
  app.add_flag("-q,--quiet", cli.quiet, "print nothing but errors; no progress bar")
      ->configurable(false);
  app.set_config("--config", "", "read settings from a TOML file (keys: the long option names)");
  tsp::cli::use_tsp_config_format(app);  // errors with FILE:LINE, as every tool's
  app.allow_config_extras(false);

  add_detector_options(app, cli.options);
  add_gate_options(app, cli.options);
  add_external_options(app, cli.options);
  add_time_options(app, cli.options);
  add_projection_options(app, cli.options);
  add_noise_options(app, cli.options);
  add_output_options(app, cli);
}

// Every setting as TOML, leaving out the unset ones (an empty list or
// string would not read back) and the camera mount of a run without a pose
// log (a fixed camera refuses one).
std::string config_text(const CLI::App& app, const std::string& video, bool pose_log,
                        const std::string& detections) {
  std::string text =
      video.empty() ? "# tsp-ingest settings of the run on " + detections +
                          " (no video)\n# repeat it with: tsp-ingest -o OUTDIR --config "
                          "config.toml\n"
                    : "# tsp-ingest settings of the run on " + video +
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

}  // namespace tsp::cli
