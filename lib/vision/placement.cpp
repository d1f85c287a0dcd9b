#include "vision/placement.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/error.hpp"

namespace tsp::vision {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kTooFewToEstimate =
    "too few runs of 5 consecutive detections (10 needed) to estimate the ";
// An estimated noise is kept above this [px]: a noiseless (rendered, still)
// video would otherwise give a zero covariance, which no filter can use.
constexpr double kLeastNoise = 0.01;

// "12.0", "12.25": seconds as a person reads them in a message.
std::string seconds(double t) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f", t);
  std::string s = buf;
  while (s.size() > 1 && s.back() == '0' && s[s.size() - 2] != '.')
    s.pop_back();
  return s;
}

}  // namespace

std::optional<CameraPose> camera_at(const Projection& projection, double t) {
  if (!projection.pose_log) return projection.pose;
  const std::optional<BodyPose> body = interpolate(*projection.pose_log, t);
  if (!body) return std::nullopt;
  return camera_pose(*body, projection.mount);
}

void check_pose_log_covers(const Projection& projection, double t_first, double t_last) {
  const std::optional<PoseLog>& log = projection.pose_log;
  if (!log || (interpolate(*log, t_first) && interpolate(*log, t_last))) return;
  throw InputError(log->name, 0, 0,
                   "pose log covers " + seconds(log->t_first()) + ".." + seconds(log->t_last()) +
                       " s but the video runs " + seconds(t_first) + ".." + seconds(t_last) + " s");
}

PlacementNoise placement_noise(const Projection& projection, const DetectionNoise& estimated,
                               const std::string& video) {
  PlacementNoise noise = projection.noise;
  if (projection.auto_pixel) {
    if (!std::isfinite(estimated.u) || !std::isfinite(estimated.v))
      throw InputError(video, 0, 0,
                       kTooFewToEstimate + std::string("centre noise (pixel-sigma auto)"));
    noise.pixel = std::max(
        kLeastNoise, std::sqrt(0.5 * (estimated.u * estimated.u + estimated.v * estimated.v)));
  }
  if (projection.auto_size) {
    if (!std::isfinite(estimated.size))
      throw InputError(video, 0, 0,
                       kTooFewToEstimate + std::string("size noise (size-sigma auto)"));
    noise.size = std::max(kLeastNoise, estimated.size);
  }
  return noise;
}

Placement place(const Projection& projection, const Sighting& s, const PlacementNoise& noise) {
  Placement out;
  if (!s.detection) return out;
  const std::optional<CameraPose> pose = camera_at(projection, s.t);
  if (!pose) return out;
  const Detection& d = *s.detection;
  out.seen = true;
  if (projection.by_size() && d.clipped)
    out.clipped = true;
  else if (projection.by_size())
    out.fix =
        place_by_size(projection.camera, *pose, *projection.target_size, {d.u, d.v}, d.size, noise);
  else
    out.fix = place_on_plane(projection.camera, *pose, projection.plane_height, {d.u, d.v}, noise);
  return out;
}

void PlacementStats::add(const Placement& p) {
  if (p.seen) p.fix ? ++placed : ++not_placed;
  if (p.clipped) ++clipped;
  if (p.fix) ranges.push_back(p.fix->range);
}

double PlacementStats::median_range() const {
  if (ranges.empty()) return 0.0;
  std::vector<double> v = ranges;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

const char* measurement_columns(bool by_size) {
  return by_size ? "t,pe,pn,pu,r_ee,r_en,r_nn" : "t,pe,pn,r_ee,r_en,r_nn";
}

void write_measurement_row(CsvWriter& w, double t, const std::optional<Fix>& fix, bool by_size) {
  const Mat2 R = fix ? fix->R() : Mat2::Zero();
  w.fixed(t, 6);
  w.fixed(fix ? fix->p.x() : kNaN, 4);
  w.fixed(fix ? fix->p.y() : kNaN, 4);
  if (by_size) w.fixed(fix ? fix->p.z() : kNaN, 4);
  w.exact(fix ? R(0, 0) : kNaN);
  w.exact(fix ? R(0, 1) : kNaN);
  w.exact(fix ? R(1, 1) : kNaN);
  w.end_row();
}

}  // namespace tsp::vision
