#include "options.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

#include "config_format.hpp"
#include "core/error.hpp"
#include "number_list.hpp"

namespace tsp::cli {

namespace {

// "a,b,c" as --help shows a default list (and number_list reads it back).
std::string list_text(const std::vector<double>& v) {
  std::string text;
  for (double x : v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", x);
    text.append(text.empty() ? "" : ",").append(buf);
  }
  return text;
}

void add_scenario_options(CLI::App& app, SimulateOptions& o) {
  sim::Scenario& s = o.scenario;
  const std::string path = "Path";
  app.add_option("--shape", o.shape,
                 "Path flown: a figure of eight (Gerono or Bernoulli lemniscate), a circle, "
                 "or a leg, a left turn and a leg")
      ->check(CLI::IsMember({"gerono", "bernoulli", "circle", "straight-turn-straight"}))
      ->group(path);
  app.add_option("--speed", s.speed, "Speed along the path [m/s] (the mean with --speed-wobble)")
      ->group(path);
  app.add_option("--speed-wobble", s.speed_wobble,
                 "The speed swings by this fraction, v (1 + w sin(2 pi t / period)): laps of "
                 "changing length in time")
      ->group(path);
  app.add_option("--wobble-period", s.wobble_period, "Period of the speed's swing [s]")
      ->group(path);
  app.add_option("--size", s.size,
                 "a: half-width of a lemniscate, radius of the circle or the turn [m]")
      ->group(path);
  app.add_option("--leg", s.leg, "straight-turn-straight: length of each straight leg [m]")
      ->group(path);
  app.add_option("--turn-deg", s.turn_deg, "straight-turn-straight: angle turned, 0..360 [deg]")
      ->group(path);
  app.add_flag("--clockwise", s.clockwise,
               "Fly the mirror image (clockwise; right turn for straight-turn-straight)")
      ->group(path);

  const std::string sampling = "Sampling";
  app.add_option("--rate", s.rate, "Sample rate [Hz]")->group(sampling);
  app.add_option("--duration", s.duration, "Length of the log [s]; samples at k/rate < duration")
      ->group(sampling);
  app.add_option("--jitter", s.jitter,
                 "Timestamp jitter, std dev [s]; clamped to 0.45/rate so time keeps increasing")
      ->group(sampling);
  app.add_option("--seed", o.seed, "Random seed, an integer in [0, 2^64)")
      ->type_name("UINT")
      ->group(sampling);

  const std::string corruption = "Corruption";
  app.add_option("--sigma", s.sigma, "Measurement noise, std dev per axis [m]")->group(corruption);
  app.add_option("--dropout", s.dropout, "Probability that a sample is missing, 0..1")
      ->group(corruption);
  app.add_option("--burst-rate", s.burst_rate,
                 "Bursts of missing samples per second (Poisson process); 0 for none [1/s]")
      ->group(corruption);
  app.add_option("--burst-length", s.burst_length, "Length of each burst [s]")->group(corruption);
  app.add_option("--outliers", s.outliers, "Probability that a sample is an outlier, 0..1")
      ->group(corruption);
  app.add_option("--outlier-sigma", s.outlier_sigma,
                 "Std dev per axis of an outlier's error, instead of --sigma [m]")
      ->group(corruption);

  const std::string output = "Output";
  app.add_option("-o,--output", o.output, "The CSV file to write (whole or not at all)")
      ->required()
      ->group(output);
  app.add_flag("--omit-missing", s.omit_missing,
               "Leave missing samples out instead of writing gap rows (empty pe,pn)")
      ->group(output);
  app.add_flag("--write-sigma", s.write_sigma, "Write a per-row sigma column [m]")->group(output);
  app.add_flag("-q,--quiet", o.quiet, "No summary line on stderr")->group(output);
}

void add_video_options(CLI::App& app, SimulateOptions& o) {
  // The defaults in words are the library's.
  sim::VideoOptions& v = o.video;
  o.video_size = std::to_string(v.width) + "x" + std::to_string(v.height);
  o.distortion = list_text(v.distortion);
  o.camera_pose = list_text({v.camera.start.x(), v.camera.start.y(), v.camera.start.z(),
                             v.camera.yaw_deg, v.camera.pitch_deg, v.camera.roll_deg});
  o.camera_motion = sim::camera_motion_name(v.camera.motion);

  const std::string video = "Video (a sphere on the true path, seen by a fixed or moving camera)";
  CLI::Option* video_path =
      app.add_option("--video", o.video_path,
                     "Also write this video (.avi/.mkv), frame k at k/rate, and its calibration")
          ->group(video);
  app.add_option("--calib-out", o.calib_out,
                 "The calibration YAML; default: the video's name .yaml")
      ->group(video);
  app.add_option("--video-size", o.video_size, "WxH [px]")->group(video);
  app.add_option("--codec", o.codec,
                 "ffv1 (lossless), mjpg (Motion JPEG, full quality) or mpeg4 (MPEG-4 part 2, "
                 "lossy, as cameras and transcoders give)")
      ->check(CLI::IsMember(sim::video_codecs()))
      ->group(video);
  app.add_option("--focal", v.focal, "Focal length [px]; principal point at the centre")
      ->group(video);
  app.add_option("--distortion", o.distortion, "k1,k2,p1,p2,k3 (OpenCV's model)")->group(video);
  app.add_option("--camera-pose", o.camera_pose,
                 "e,n,u [m], yaw,pitch,roll [deg] (yaw: optical axis counter-clockwise from "
                 "east; pitch up)")
      ->group(video);
  app.add_option("--camera-motion", o.camera_motion,
                 "still (fixed at --camera-pose), line (flies east from it at --camera-speed) "
                 "orbit (circles it at --camera-radius, swaying in yaw and roll) or pan (stays "
                 "at it, sweeping 12 deg either way in yaw every 20 s); a moving or turning "
                 "camera's pose log goes beside the video as NAME.pose.csv "
                 "(t,pe,pn,pu,qw,qx,qy,qz; camera mount 0,0,0)")
      ->check(CLI::IsMember({"still", "line", "orbit", "pan"}))
      ->group(video);
  app.add_option("--background", o.background,
                 "sky (flat) or clutter (clouds, a tree line, a lattice tower with two bright "
                 "lamps, fixed in the world; on-screen text, a clock and a reticle, fixed in the "
                 "image)")
      ->check(CLI::IsMember({"sky", "clutter"}))
      ->needs(video_path)
      ->group(video);
  app.add_flag("--truth-boxes", v.truth_boxes,
               "Also write the target's box in each frame as NAME.truth_boxes.txt (x y w h "
               "[px], top-left corner, tab-separated; 0 0 0 0 out of view)")
      ->needs(video_path)
      ->group(video);
  app.add_option("--camera-speed", v.camera.speed, "Moving camera's speed [m/s]")->group(video);
  app.add_option("--camera-radius", v.camera.radius, "orbit: radius of the circle [m]")
      ->group(video);
  app.add_option("--target-height", v.target_height, "The sphere flies at up = this [m]")
      ->group(video);
  app.add_option("--target-radius", v.target_radius, "Sphere radius [m]")->group(video);
}

}  // namespace

void add_options(CLI::App& app, SimulateOptions& o) {
  app.description(
      "Writes a synthetic position log: a target flying a path at constant speed, sampled\n"
      "at a fixed rate, with Gaussian measurement noise, optional timestamp jitter,\n"
      "dropouts, bursts of missing samples and outliers. The CSV (t,pe,pn[,sigma],\n"
      "truth_pe,truth_pn; seconds, metres, local ENU) keeps the truth beside each\n"
      "measurement. Same settings and seed, same file, byte for byte.");
  app.footer(
      "Example:\n"
      "  tsp-simulate --shape gerono --size 20 --speed 4.5 --rate 20 --duration 60 \\\n"
      "               --sigma 0.5 --dropout 0.02 --seed 1 -o eight.csv\n"
      "\n"
      "Exit status: 0 done, 2 bad usage or settings, 1 anything else (no file written).");
  app.option_defaults()->always_capture_default();
  add_scenario_options(app, o);
  add_video_options(app, o);
  app.set_config("--config", "",
                 "Read settings from a TOML file, one per line by long name: rate = 20, "
                 "shape = \"circle\" (the command line wins)")
      ->type_name("FILE");
  tsp::cli::use_tsp_config_format(app);  // errors with FILE:LINE, as every tool's
  app.allow_config_extras(false);        // a misspelt key is an error, not a silent default
}

sim::Scenario scenario(const SimulateOptions& o) {
  sim::Scenario s = o.scenario;
  s.shape = sim::parse_shape(o.shape);
  s.seed = sim::parse_seed(o.seed);
  sim::validate(s);
  return s;
}

sim::VideoOptions video(const SimulateOptions& o) {
  sim::VideoOptions v = o.video;
  v.path = o.video_path;
  v.calibration = o.calib_out;
  const std::string& size = o.video_size;
  const std::size_t x = size.find('x');
  const std::vector<double> wh =
      number_list("video-size",
                  x == std::string::npos ? size : size.substr(0, x) + "," + size.substr(x + 1), 2);
  // Not a whole number of pixels: 0, which problem() rejects naming video-size.
  const auto pixels = [](double d) {
    return d == std::floor(d) && std::fabs(d) <= 1e6 ? static_cast<int>(d) : 0;
  };
  v.width = pixels(wh[0]);
  v.height = pixels(wh[1]);
  v.distortion = number_list("distortion", o.distortion, 5);
  const std::vector<double> p = number_list("camera-pose", o.camera_pose, 6);
  v.camera.start = {p[0], p[1], p[2]};
  v.camera.yaw_deg = p[3];
  v.camera.pitch_deg = p[4];
  v.camera.roll_deg = p[5];
  v.camera.motion = sim::parse_camera_motion(o.camera_motion);
  v.background = sim::parse_background(o.background);
  v.codec = sim::video_codecs().at(o.codec);
  if (const std::string problem = v.problem(); !problem.empty()) throw ConfigError(problem);
  return v;
}

}  // namespace tsp::cli
