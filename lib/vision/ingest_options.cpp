#include "vision/ingest_options.hpp"

#include <utility>

#include "core/error.hpp"
#include "io/number_list.hpp"

namespace tsp::vision {

namespace {

std::unique_ptr<Detector> make_detector(const IngestOptions& o) {
  DetectorSettings ds = o.gates;
  for (const std::string& m : o.masks) {
    const std::vector<double> r = number_list("mask", m, 4);
    ds.masks.emplace_back(int(r[0]), int(r[1]), int(r[2]), int(r[3]));
  }
  if (o.polarity != "bright" && o.polarity != "dark")
    throw ConfigError("polarity: expected bright or dark, got '" + o.polarity + "'");
  BlobSettings blob = o.blob;
  blob.polarity = o.polarity == "dark" ? Polarity::dark : Polarity::bright;
  if (o.detector == "blob") return std::make_unique<BlobDetector>(ds, blob);
  if (o.detector == "color") {
    const std::vector<double> a = number_list("hsv-min", o.hsv_min, 3);
    const std::vector<double> b = number_list("hsv-max", o.hsv_max, 3);
    return std::make_unique<ColorDetector>(ds,
                                           ColorSettings{{a[0], a[1], a[2]}, {b[0], b[1], b[2]}});
  }
  if (o.detector == "motion") return std::make_unique<MotionDetector>(ds, o.motion);
  if (o.detector == "contrast") {
    ContrastSettings contrast = o.contrast;
    contrast.polarity = blob.polarity;
    return std::make_unique<ContrastDetector>(ds, contrast);
  }
  throw ConfigError("detector: expected blob, contrast, color or motion, got '" + o.detector + "'");
}

// How many of the projection's three parts are given: the calibration, a
// camera pose (fixed or a pose log) and a placement (plane or size).
int projection_parts(const IngestOptions& o) {
  const bool has_pose = !o.camera_pose.empty() || !o.pose.empty();
  const bool has_place = !std::isnan(o.plane_height) || !std::isnan(o.target_size);
  return !o.calib.empty() + has_pose + has_place;
}

// The choices that exclude or need each other.
void check_choices(const IngestOptions& o) {
  if (o.timing.fps < 0 || !std::isfinite(o.timing.fps))
    throw ConfigError("fps: must be positive (or 0 for the container's times)");
  if (!o.camera_pose.empty() && !o.pose.empty())
    throw ConfigError("camera-pose and pose: give one (a fixed camera or a pose log)");
  if (!std::isnan(o.plane_height) && !std::isnan(o.target_size))
    throw ConfigError(
        "plane-height and target-size: give one (the target on a plane, or at the range "
        "its size gives)");
  const int given = projection_parts(o);
  if (given != 0 && given != 3)
    throw ConfigError(
        "projection needs all of --calib, --camera-pose (or --pose) and --plane-height (or "
        "--target-size)");
  if (!o.track.empty() && !o.overlay)
    throw ConfigError("track: draws on the overlay; give --overlay");
  if (!o.track.empty() && given != 3)
    throw ConfigError(
        "track: needs the projection (--calib, --camera-pose or --pose, --plane-height or "
        "--target-size)");
  if (!(o.track_tail > 0)) throw ConfigError("track-tail: must be positive");
}

// The covariance's settings; pixel and size NaN-free unless auto.
PlacementNoise placement_settings(const IngestOptions& o) {
  PlacementNoise noise = o.noise;
  if (o.pixel_sigma != "auto") noise.pixel = number_list("pixel-sigma", o.pixel_sigma, 1)[0];
  if (o.size_sigma != "auto") noise.size = number_list("size-sigma", o.size_sigma, 1)[0];
  if (!(noise.pixel > 0)) throw ConfigError("pixel-sigma: must be positive or auto");
  if (!(noise.size > 0)) throw ConfigError("size-sigma: must be positive or auto");
  for (const auto& [name, sigma] : {std::pair{"attitude-sigma", noise.attitude_deg},
                                    {"position-sigma", noise.position},
                                    {"height-sigma", noise.height}})
    if (!(sigma >= 0 && std::isfinite(sigma)))
      throw ConfigError(std::string(name) + ": must be 0 or positive");
  if (!std::isnan(o.target_size) && !(o.target_size > 0 && std::isfinite(o.target_size)))
    throw ConfigError("target-size: must be positive");
  return noise;
}

// The camera on the body of a pose log.
CameraMount camera_mount(const IngestOptions& o) {
  const std::vector<double> m = number_list("mount", o.mount, 3);
  const std::vector<double> mo = number_list("mount-offset", o.mount_offset, 3);
  const bool mounted = m != std::vector<double>(3, 0.0) || mo != std::vector<double>(3, 0.0);
  if (mounted && o.pose.empty())
    throw ConfigError(
        "mount, mount-offset: place the camera on the body of a --pose log; a fixed "
        "--camera-pose gives the camera's own position and angles");
  return {m[0], m[1], m[2], {mo[0], mo[1], mo[2]}};
}

Projection make_projection(const IngestOptions& o, const PlacementNoise& noise,
                           const CameraMount& mount) {
  Projection p;
  if (!o.camera_pose.empty()) {
    const std::vector<double> c = number_list("camera-pose", o.camera_pose, 6);
    p.pose.position = {c[0], c[1], c[2]};
    p.pose.yaw_deg = c[3];
    p.pose.pitch_deg = c[4];
    p.pose.roll_deg = c[5];
  } else {
    p.mount = mount;
  }
  if (std::isnan(o.target_size))
    p.plane_height = o.plane_height;
  else
    p.target_size = o.target_size;
  p.noise = noise;
  p.auto_pixel = o.pixel_sigma == "auto";
  p.auto_size = o.size_sigma == "auto" && !std::isnan(o.target_size);
  return p;
}

}  // namespace

IngestSetup set_up_ingest(const IngestOptions& o) {
  IngestSetup setup;
  setup.detector = make_detector(o);
  check_choices(o);
  const PlacementNoise noise = placement_settings(o);
  setup.timing = o.timing;
  if (!o.timestamps.empty()) setup.inputs.emplace_back(o.timestamps);
  ExternalSpec detections = check_external_options(o.detections);
  if (!o.detections.file.empty()) {
    setup.inputs.emplace_back(o.detections.file);
    setup.detections = std::move(detections);
  }
  const CameraMount mount = camera_mount(o);
  if (projection_parts(o) == 3) {
    setup.inputs.emplace_back(o.calib);
    if (!o.pose.empty()) setup.inputs.emplace_back(o.pose);
    setup.projection = make_projection(o, noise, mount);
  }
  return setup;
}

void read_camera_files(const IngestOptions& o, IngestSetup& setup) {
  if (!setup.projection) return;
  setup.projection->camera = read_calibration(o.calib);
  if (!o.pose.empty()) setup.projection->pose_log = read_pose_log(o.pose);
}

void read_timestamps(const IngestOptions& o, IngestSetup& setup) {
  if (o.timestamps.empty()) return;
  setup.timing.times = read_frame_times(o.timestamps);
  setup.timing.times_file = o.timestamps;
}

}  // namespace tsp::vision
