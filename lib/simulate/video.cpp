#include "simulate/video.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <optional>

#include "core/error.hpp"
#include "vision/camera.hpp"
#include "vision/pose_log.hpp"

namespace tsp::sim {

namespace fs = std::filesystem;

namespace {

bool pixels_ok(int n) {
  return n >= 16 && n <= 8192;
}

const std::string& codec_name(vision::VideoCodec codec) {
  for (const auto& [name, c] : video_codecs())
    if (c == codec) return name;
  static const std::string unknown = "?";
  return unknown;
}

// The own UAV at frame time t, as the pose log and tsp-ingest take it.
vision::BodyPose body_at(const CameraFlight& flight, double t) {
  const CameraState c = camera_at(flight, t);
  vision::BodyPose b;
  b.t = c.t;
  b.position = c.position;
  b.attitude = Eigen::Quaterniond(vision::yaw_pitch_roll(c.yaw_deg, c.pitch_deg, c.roll_deg));
  return b;
}

vision::SphereScene scene_of(const VideoOptions& o) {
  vision::SphereScene scene;
  const double w = o.width, h = o.height;
  scene.camera.size = {o.width, o.height};
  scene.camera.K = cv::Matx33d(o.focal, 0, (w - 1) / 2, 0, o.focal, (h - 1) / 2, 0, 0, 1);
  scene.camera.distortion = o.distortion;
  scene.pose.position = o.camera.start;
  scene.pose.yaw_deg = o.camera.yaw_deg;
  scene.pose.pitch_deg = o.camera.pitch_deg;
  scene.pose.roll_deg = o.camera.roll_deg;
  scene.radius = o.target_radius;
  return scene;
}

}  // namespace

std::string_view background_name(Background b) {
  return b == Background::Clutter ? "clutter" : "sky";
}

Background parse_background(std::string_view name) {
  for (Background b : {Background::Sky, Background::Clutter})
    if (name == background_name(b)) return b;
  throw ConfigError("--background must be sky or clutter, got " + std::string(name));
}

const std::map<std::string, vision::VideoCodec>& video_codecs() {
  static const std::map<std::string, vision::VideoCodec> codecs = {
      {"ffv1", vision::VideoCodec::ffv1},
      {"mjpg", vision::VideoCodec::mjpg},
      {"mpeg4", vision::VideoCodec::mpeg4},
  };
  return codecs;
}

std::string VideoOptions::problem() const {
  if (!pixels_ok(width) || !pixels_ok(height))
    return "video-size: expected WxH, 16..8192 pixels each";
  if (!(focal > 0)) return "focal: must be positive";
  if (!(target_radius > 0)) return "target-radius: must be positive";
  if (distortion.size() != 5) return "distortion: expected 5 numbers, k1,k2,p1,p2,k3";
  return camera.problem();
}

fs::path VideoOptions::calibration_path() const {
  return calibration.empty() ? fs::path(path).replace_extension(".yaml") : calibration;
}

fs::path VideoOptions::pose_log_path() const {
  return fs::path(path).replace_extension(".pose.csv");
}

fs::path VideoOptions::truth_boxes_path() const {
  return fs::path(path).replace_extension(".truth_boxes.txt");
}

void write_video(const Scenario& s, const VideoOptions& o, OutputSet& out) {
  if (const std::string p = o.problem(); !p.empty()) throw ConfigError(p);
  vision::SphereScene scene = scene_of(o);
  const bool moving = o.camera.motion != CameraMotion::Still;
  const fs::path calib = o.calibration_path(), pose_log = o.pose_log_path(),
                 boxes = o.truth_boxes_path();
  const fs::path temp = out.reserve(o.path.string());
  vision::VideoSink sink = [&] {
    try {
      return vision::VideoSink(temp, s.rate, scene.camera.size, o.codec);
    } catch (const OutputError&) {  // it names the temporary
      throw OutputError(o.path.string() + ": cannot write a video in " + codec_name(o.codec) +
                        " with this extension (FFmpeg)");
    }
  }();
  out.stage(calib.string(), vision::calibration_yaml(scene.camera));
  if (moving) out.append(pose_log.string(), "t,pe,pn,pu,qw,qx,qy,qz\n");
  if (o.truth_boxes) out.append(boxes.string(), "");
  std::optional<vision::Backdrop> backdrop;
  if (o.background == Background::Clutter) backdrop.emplace(scene.camera);
  cv::Mat frame;
  const std::size_t n = sample_count(s);
  for (std::size_t k = 0; k <= n; ++k) {
    const double t = double(k) / s.rate;
    if (moving) {
      const vision::BodyPose b = body_at(o.camera, t);
      char row[256];
      std::snprintf(row, sizeof row, "%.6f,%.9f,%.9f,%.9f,%.12f,%.12f,%.12f,%.12f\n", t,
                    b.position.x(), b.position.y(), b.position.z(), b.attitude.w(), b.attitude.x(),
                    b.attitude.y(), b.attitude.z());
      out.append(pose_log.string(), row);
      scene.pose = vision::camera_pose(b, {});
    }
    if (k == n) break;
    const Vec2 q = path_position(s, arc_at(s, double(k) / s.rate));
    const Eigen::Vector3d target(q.x(), q.y(), o.target_height);
    cv::Rect box;
    if (backdrop) {
      backdrop->draw(scene.pose, t, frame);
      vision::render_sphere_over(scene, target, frame, &box);
    } else {
      vision::render_sphere(scene, target, frame, &box);
    }
    if (o.truth_boxes) {
      char row[96];
      if (box.empty())
        std::snprintf(row, sizeof row, "0\t0\t0\t0\n");
      else
        std::snprintf(row, sizeof row, "%.1f\t%.1f\t%d\t%d\n", box.x - 0.5, box.y - 0.5, box.width,
                      box.height);
      out.append(boxes.string(), row);
    }
    sink.write(frame);
  }
  sink.close();
}

}  // namespace tsp::sim
