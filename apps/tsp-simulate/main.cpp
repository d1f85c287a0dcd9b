// tsp-simulate: writes a synthetic position log with truth (see lib/simulate).

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/atomic_output.hpp"
#include "number_list.hpp"
#include "simulate/scenario.hpp"
#include "vision/camera.hpp"
#include "vision/pose_log.hpp"
#include "vision/render.hpp"

namespace {

using tsp::cli::number_list;

constexpr const char* kName = "tsp-simulate";

// The invocation as one shell-pasteable line, recorded in the output file.
std::string command_line(int argc, char** argv) {
  std::string cmd = kName;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool plain = !arg.empty() && arg.find_first_not_of(
                                           "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                           "0123456789-_.,/=:+@%") == std::string::npos;
    cmd += ' ';
    if (plain) {
      cmd += arg;
    } else {
      cmd += '\'';
      for (char c : arg)
        cmd += (c == '\'') ? std::string("'\\''") : std::string(1, c);
      cmd += '\'';
    }
  }
  return cmd;
}

std::string one_line(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r'))
    text.pop_back();
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  return text;
}

int fail(const std::string& message, int code) {
  std::cerr << kName << ": error: " << one_line(message) << '\n';
  return code;
}

// --codec: the names, as --help lists them.
const std::map<std::string, tsp::vision::VideoCodec> kCodecs = {
    {"ffv1", tsp::vision::VideoCodec::ffv1},
    {"mjpg", tsp::vision::VideoCodec::mjpg},
    {"mpeg4", tsp::vision::VideoCodec::mpeg4},
};

// The video of the scenario's true path at up = height, frame k at k/rate,
// seen by a fixed or moving camera; written beside its calibration (YAML)
// and, for a moving camera, its pose log (CSV).
struct VideoOptions {
  std::string path, calib, size = "640x480", distortion = "-0.05,0.01,0,0,0";
  std::string codec = "ffv1";
  std::string pose = "0,-60,0,90,9.5,0";
  double focal = 600.0, height = 10.0, radius = 0.5;
  std::string motion = "still";                    ///< still, line or orbit
  double camera_speed = 2.0, camera_radius = 5.0;  ///< [m/s], [m] (orbit)
};

// The own UAV carrying the camera (mounted 0,0,0: the body is the camera's
// forward-left-up frame) at time t, starting from the --camera-pose.
// line: flies east at camera_speed, attitude fixed. orbit: circles its
// start at camera_radius, swaying in yaw (8 deg) and roll (4 deg) as it goes,
// so that the attitude changes every frame too.
tsp::vision::BodyPose camera_body(const VideoOptions& o, const std::vector<double>& p, double t) {
  tsp::vision::BodyPose b;
  b.t = t;
  b.position = {p[0], p[1], p[2]};
  double yaw = p[3], roll = p[5];
  if (o.motion == "line") {
    b.position.x() += o.camera_speed * t;
  } else if (o.motion == "orbit") {
    const double phi = o.camera_speed * t / o.camera_radius;
    b.position += o.camera_radius * Eigen::Vector3d(std::cos(phi) - 1, std::sin(phi), 0);
    yaw += 8.0 * std::sin(phi);
    roll += 4.0 * std::sin(2 * phi);
  }
  b.attitude = Eigen::Quaterniond(tsp::vision::yaw_pitch_roll(yaw, p[4], roll));
  return b;
}

// Renders the video into `out` with its calibration and pose log; they
// appear at out.commit().
void write_video(const tsp::sim::Scenario& s, const VideoOptions& o, tsp::OutputSet& out) {
  namespace fs = std::filesystem;
  tsp::vision::SphereScene scene;
  const std::size_t x = o.size.find('x');
  const std::vector<double> wh = number_list(
      "video-size",
      x == std::string::npos ? o.size : o.size.substr(0, x) + "," + o.size.substr(x + 1), 2);
  if (wh[0] < 16 || wh[1] < 16 || wh[0] > 8192 || wh[1] > 8192 || wh[0] != std::floor(wh[0]) ||
      wh[1] != std::floor(wh[1]))
    throw tsp::ConfigError("video-size: expected WxH, 16..8192 pixels each");
  if (!(o.focal > 0)) throw tsp::ConfigError("focal: must be positive");
  if (!(o.radius > 0)) throw tsp::ConfigError("target-radius: must be positive");
  scene.camera.size = {int(wh[0]), int(wh[1])};
  scene.camera.K = cv::Matx33d(o.focal, 0, (wh[0] - 1) / 2, 0, o.focal, (wh[1] - 1) / 2, 0, 0, 1);
  scene.camera.distortion = number_list("distortion", o.distortion, 5);
  const std::vector<double> p = number_list("camera-pose", o.pose, 6);
  scene.pose.position = {p[0], p[1], p[2]};
  scene.pose.yaw_deg = p[3];
  scene.pose.pitch_deg = p[4];
  scene.pose.roll_deg = p[5];
  scene.radius = o.radius;
  const bool moving = o.motion != "still";
  if (moving && !(o.camera_speed >= 0 && std::isfinite(o.camera_speed)))
    throw tsp::ConfigError("camera-speed: must be 0 or positive");
  if (moving && !(o.camera_radius > 0)) throw tsp::ConfigError("camera-radius: must be positive");

  const fs::path video = o.path;
  const fs::path calib =
      o.calib.empty() ? fs::path(video).replace_extension(".yaml") : fs::path(o.calib);
  const fs::path pose_log = fs::path(video).replace_extension(".pose.csv");
  const fs::path temp = out.reserve(video.string());
  tsp::vision::VideoSink sink = [&] {
    try {
      return tsp::vision::VideoSink(temp, s.rate, scene.camera.size, kCodecs.at(o.codec));
    } catch (const tsp::OutputError&) {  // it names the temporary
      throw tsp::OutputError(video.string() + ": cannot write a video in " + o.codec +
                             " with this extension (FFmpeg)");
    }
  }();
  // Every name is claimed before the first frame, so that a clash (with an
  // input, with another output) does not wait for the whole render.
  out.stage(calib.string(), tsp::vision::calibration_yaml(scene.camera));
  if (moving) out.append(pose_log.string(), "t,pe,pn,pu,qw,qx,qy,qz\n");
  cv::Mat frame;
  const std::size_t n = tsp::sim::sample_count(s);
  // One row past the last frame, so that the log covers the video whatever
  // the rounding of the container's last time.
  for (std::size_t k = 0; k <= n; ++k) {
    const double t = double(k) / s.rate;
    if (moving) {
      const tsp::vision::BodyPose b = camera_body(o, p, t);
      char row[256];
      std::snprintf(row, sizeof row, "%.6f,%.9f,%.9f,%.9f,%.12f,%.12f,%.12f,%.12f\n", t,
                    b.position.x(), b.position.y(), b.position.z(), b.attitude.w(), b.attitude.x(),
                    b.attitude.y(), b.attitude.z());
      out.append(pose_log.string(), row);
      scene.pose = tsp::vision::camera_pose(b, {});
    }
    if (k == n) break;
    const tsp::Vec2 q = tsp::sim::path_position(s, s.speed * double(k) / s.rate);
    tsp::vision::render_sphere(scene, {q.x(), q.y(), o.height}, frame);
    sink.write(frame);
  }
  sink.close();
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
    tsp::sim::Scenario s;
    std::string shape = "gerono";
    std::string seed = "1";
    std::string out;
    bool quiet = false;

    CLI::App app{
        "Writes a synthetic position log: a target flying a path at constant speed, sampled\n"
        "at a fixed rate, with Gaussian measurement noise, optional timestamp jitter,\n"
        "dropouts, bursts of missing samples and outliers. The CSV (t,pe,pn[,sigma],\n"
        "truth_pe,truth_pn; seconds, metres, local ENU) keeps the truth beside each\n"
        "measurement. Same settings and seed, same file, byte for byte.",
        kName};
    app.footer(
        "Example:\n"
        "  tsp-simulate --shape gerono --size 20 --speed 4.5 --rate 20 --duration 60 \\\n"
        "               --sigma 0.5 --dropout 0.02 --seed 1 -o eight.csv\n"
        "\n"
        "Exit status: 0 done, 2 bad usage or settings, 1 anything else (no file written).");
    app.option_defaults()->always_capture_default();

    const std::string path = "Path";
    app.add_option("--shape", shape,
                   "Path flown: a figure of eight (Gerono or Bernoulli lemniscate), a circle, "
                   "or a leg, a left turn and a leg")
        ->check(CLI::IsMember({"gerono", "bernoulli", "circle", "straight-turn-straight"}))
        ->group(path);
    app.add_option("--speed", s.speed, "Speed along the path [m/s]")->group(path);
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
    app.add_option("--seed", seed, "Random seed, an integer in [0, 2^64)")
        ->type_name("UINT")
        ->group(sampling);

    const std::string corruption = "Corruption";
    app.add_option("--sigma", s.sigma, "Measurement noise, std dev per axis [m]")
        ->group(corruption);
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
    app.add_option("-o,--output", out, "The CSV file to write (whole or not at all)")
        ->required()
        ->group(output);
    app.add_flag("--omit-missing", s.omit_missing,
                 "Leave missing samples out instead of writing gap rows (empty pe,pn)")
        ->group(output);
    app.add_flag("--write-sigma", s.write_sigma, "Write a per-row sigma column [m]")->group(output);
    app.add_flag("-q,--quiet", quiet, "No summary line on stderr")->group(output);

    const std::string video = "Video (a sphere on the true path, seen by a fixed or moving camera)";
    VideoOptions vo;
    app.add_option("--video", vo.path,
                   "Also write this video (.avi/.mkv), frame k at k/rate, and its calibration")
        ->group(video);
    app.add_option("--calib-out", vo.calib, "The calibration YAML; default: the video's name .yaml")
        ->group(video);
    app.add_option("--video-size", vo.size, "WxH [px]")->group(video);
    app.add_option("--codec", vo.codec,
                   "ffv1 (lossless), mjpg (Motion JPEG, full quality) or mpeg4 (MPEG-4 part 2, "
                   "lossy, as cameras and transcoders give)")
        ->check(CLI::IsMember(kCodecs))
        ->group(video);
    app.add_option("--focal", vo.focal, "Focal length [px]; principal point at the centre")
        ->group(video);
    app.add_option("--distortion", vo.distortion, "k1,k2,p1,p2,k3 (OpenCV's model)")->group(video);
    app.add_option("--camera-pose", vo.pose,
                   "e,n,u [m], yaw,pitch,roll [deg] (yaw: optical axis counter-clockwise from "
                   "east; pitch up)")
        ->group(video);
    app.add_option("--camera-motion", vo.motion,
                   "still (fixed at --camera-pose), line (flies east from it at --camera-speed) "
                   "or orbit (circles it at --camera-radius, swaying in yaw and roll); a moving "
                   "camera's pose log goes beside the video as NAME.pose.csv "
                   "(t,pe,pn,pu,qw,qx,qy,qz; camera mount 0,0,0)")
        ->check(CLI::IsMember({"still", "line", "orbit"}))
        ->group(video);
    app.add_option("--camera-speed", vo.camera_speed, "Moving camera's speed [m/s]")->group(video);
    app.add_option("--camera-radius", vo.camera_radius, "orbit: radius of the circle [m]")
        ->group(video);
    app.add_option("--target-height", vo.height, "The sphere flies at up = this [m]")->group(video);
    app.add_option("--target-radius", vo.radius, "Sphere radius [m]")->group(video);
    app.set_config("--config", "",
                   "Read settings from a TOML file, one per line by long name: rate = 20, "
                   "shape = \"circle\" (the command line wins)")
        ->type_name("FILE");
    app.allow_config_extras(false);  // a misspelt key is an error, not a silent default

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

    s.shape = tsp::sim::parse_shape(shape);
    s.seed = tsp::sim::parse_seed(seed);
    tsp::sim::validate(s);
    const std::vector<tsp::sim::Sample> samples = tsp::sim::simulate(s);
    const std::string csv = tsp::sim::to_csv(s, samples, command_line(argc, argv));

    std::vector<std::filesystem::path> inputs;
    if (const CLI::Option* config = app.get_config_ptr(); config && config->count() > 0)
      inputs.emplace_back(config->as<std::string>());
    // -o, --video and --calib-out may name different folders, so the set
    // names each output by its own path rather than by one folder; a failure
    // at any of them, the CSV's commit included, leaves none behind. The CSV
    // is staged first so that a clash with an input stops before rendering.
    tsp::OutputSet files = tsp::OutputSet::in_existing_folders(inputs);
    files.stage(out, csv);
    if (!vo.path.empty()) write_video(s, vo, files);
    files.commit();

    if (!quiet) {
      const tsp::sim::Summary sum = tsp::sim::summarize(samples);
      std::cerr << "wrote " << out << ": " << sum.samples << " samples, " << sum.gaps << " gaps"
                << (s.omit_missing ? " (omitted)" : "") << ", " << sum.outliers << " outliers, "
                << seconds(s.duration) << " s\n";
      if (!vo.path.empty())
        std::cerr << "wrote " << vo.path << " and its calibration"
                  << (vo.motion != "still" ? " and pose log" : "") << "\n";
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
