#include "vision/render.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace tsp::vision {

std::optional<Eigen::Vector2d> render_sphere(const SphereScene& scene,
                                             const Eigen::Vector3d& centre_w, cv::Mat& frame,
                                             cv::Rect* drawn) {
  frame.create(scene.camera.size, CV_8UC3);
  frame.setTo(scene.background);
  return render_sphere_over(scene, centre_w, frame, drawn);
}

std::optional<Eigen::Vector2d> render_sphere_over(const SphereScene& scene,
                                                  const Eigen::Vector3d& centre_w, cv::Mat& frame,
                                                  cv::Rect* drawn) {
  const CameraModel& cam = scene.camera;
  if (drawn) *drawn = cv::Rect();
  const std::optional<Eigen::Vector2d> c = project(cam, scene.pose, centre_w);
  if (!c) return c;

  // The pixels the sphere can touch: a square about its projected centre,
  // its angular radius times the focal length, plus slack for distortion.
  const Eigen::Matrix3d R_c_w = scene.pose.R_w_c().transpose();
  const Eigen::Vector3d p_c = R_c_w * (centre_w - scene.pose.position);
  const double dist = p_c.norm();
  if (dist <= scene.radius) return c;
  const double reach = 1.5 * std::max(cam.K(0, 0), cam.K(1, 1)) * scene.radius /
                           std::sqrt(dist * dist - scene.radius * scene.radius) +
                       3.0;
  const cv::Rect box = cv::Rect(int(std::floor(c->x() - reach)), int(std::floor(c->y() - reach)),
                                int(2 * reach) + 2, int(2 * reach) + 2) &
                       cv::Rect(0, 0, cam.size.width, cam.size.height);
  if (box.area() <= 0) return c;

  const int n = scene.supersample;
  std::vector<cv::Point2d> pixels, rays;
  pixels.reserve(std::size_t(box.area()) * n * n);
  for (int y = box.y; y < box.y + box.height; ++y)
    for (int x = box.x; x < box.x + box.width; ++x)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)  // sub-pixel centres; pixel (x,y) spans x-0.5..x+0.5
          pixels.emplace_back(x - 0.5 + (i + 0.5) / n, y - 0.5 + (j + 0.5) / n);
  cv::undistortPoints(pixels, rays, cv::Mat(cam.K), cv::Mat(cam.distortion), cv::noArray(),
                      cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 1e-12));

  // A ray from the camera centre hits the sphere when its closest approach
  // to the centre is within the radius (and the centre is ahead).
  const double r2 = scene.radius * scene.radius;
  std::size_t k = 0;
  for (int y = box.y; y < box.y + box.height; ++y) {
    cv::Vec3b* row = frame.ptr<cv::Vec3b>(y);
    for (int x = box.x; x < box.x + box.width; ++x) {
      int hits = 0;
      for (int s = 0; s < n * n; ++s, ++k) {
        const Eigen::Vector3d d = Eigen::Vector3d(rays[k].x, rays[k].y, 1.0).normalized();
        const double along = d.dot(p_c);
        if (along > 0 && (p_c - along * d).squaredNorm() <= r2) ++hits;
      }
      if (hits == 0) continue;
      const double a = double(hits) / (n * n);
      for (int ch = 0; ch < 3; ++ch)
        row[x][ch] = cv::saturate_cast<uchar>(a * scene.color[ch] + (1 - a) * row[x][ch]);
      if (drawn) *drawn |= cv::Rect(x, y, 1, 1);
    }
  }
  return c;
}

}  // namespace tsp::vision

namespace tsp::vision {

namespace {

constexpr double kDeg = M_PI / 180.0;

// A hash of a lattice point to [0, 1): the texture's randomness, the same
// on every machine (no library generator's sequence involved).
double lattice(long i, long j, unsigned seed) {
  std::uint64_t h = static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ull ^
                    static_cast<std::uint64_t>(j) * 0xC2B2AE3D27D4EB4Full ^
                    (static_cast<std::uint64_t>(seed) << 32);
  h ^= h >> 33;
  h *= 0xFF51AFD7ED558CCDull;
  h ^= h >> 33;
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

// Smooth value noise in [0, 1) at (x, y) in lattice units.
double noise(double x, double y, unsigned seed) {
  const double fx = std::floor(x), fy = std::floor(y);
  const long i = static_cast<long>(fx), j = static_cast<long>(fy);
  const double a = x - fx, b = y - fy;
  const double sa = a * a * (3 - 2 * a), sb = b * b * (3 - 2 * b);  // smoothstep
  const double top = lattice(i, j, seed) * (1 - sa) + lattice(i + 1, j, seed) * sa;
  const double bottom = lattice(i, j + 1, seed) * (1 - sa) + lattice(i + 1, j + 1, seed) * sa;
  return top * (1 - sb) + bottom * sb;
}

cv::Vec3b bgr(double b, double g, double r) {
  return {cv::saturate_cast<uchar>(b), cv::saturate_cast<uchar>(g), cv::saturate_cast<uchar>(r)};
}

}  // namespace

Backdrop::Backdrop(const CameraModel& camera, BackdropSettings settings)
    : camera_(camera), settings_(settings) {
  const int w = camera.size.width, h = camera.size.height;
  std::vector<cv::Point2d> pixels, undistorted;
  pixels.reserve(std::size_t(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      pixels.emplace_back(x, y);
  cv::undistortPoints(pixels, undistorted, cv::Mat(camera.K), cv::Mat(camera.distortion),
                      cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 1e-12));
  rays_.reserve(undistorted.size());
  for (const cv::Point2d& p : undistorted) {
    const Eigen::Vector3d d = Eigen::Vector3d(p.x, p.y, 1.0).normalized();
    rays_.emplace_back(float(d.x()), float(d.y()), float(d.z()));
  }
}

cv::Vec3b Backdrop::far(const Eigen::Vector3d& d) const {
  const unsigned seed = settings_.seed;
  const double azimuth = std::atan2(d.y(), d.x()) / kDeg;  // counter-clockwise from east
  const double elevation = std::atan2(d.z(), std::hypot(d.x(), d.y())) / kDeg;
  // Azimuth unwrapped about the tower, so that the noise has no seam there.
  const double from_tower = std::remainder(azimuth - settings_.tower_azimuth_deg, 360.0);

  // The tower: a lattice 1.6 deg wide at its foot and 0.6 at its top, legs
  // and cross bracing, lamps at its top and half way up.
  const double top = settings_.tower_height_deg;
  if (elevation >= 0 && elevation <= top + 0.3) {
    for (double lamp : {top, 0.5 * top}) {
      const double dx = from_tower, dy = elevation - lamp;
      const double r = std::hypot(dx, dy);
      if (r < 0.25) return bgr(235 - 200 * r, 245 - 200 * r, 255 - 150 * r);  // warm, bright
    }
    if (elevation <= top) {
      const double half = 0.8 - 0.5 * elevation / top;
      if (std::abs(from_tower) <= half) {
        const double u = (from_tower / half + 1) / 2;  // 0..1 across
        const double leg = std::min(u, 1 - u) * 2 * half;
        // Bracing: diagonals in bays as tall as the tower is wide there.
        const double bay = elevation / (2 * half);
        const double f = bay - std::floor(bay);
        const bool brace =
            std::abs(u - f) * 2 * half < 0.06 || std::abs(1 - u - f) * 2 * half < 0.06;
        const bool rung = f < 0.04;
        if (leg < 0.08 || brace || rung) return bgr(55, 55, 60);
      }
    }
  }
  // The tree line: dark and textured, its top ragged at two scales.
  const double tree_top =
      settings_.tree_height_deg * (0.55 + 0.7 * noise(from_tower / 4.0, 0.5, seed) +
                                   0.25 * noise(from_tower / 0.6, 7.5, seed + 1));
  if (elevation >= 0 && elevation < tree_top) {
    const double leaves = noise(from_tower / 0.15, elevation / 0.15, seed + 2);
    return bgr(25 + 30 * leaves, 55 + 45 * leaves, 35 + 30 * leaves);
  }
  if (elevation < 0) {  // ground: fields, brighter far off
    const double field = noise(from_tower / 1.5, elevation / 0.4, seed + 3);
    const double haze = std::exp(elevation / 3.0);
    return bgr(50 + 30 * field + 60 * haze, 85 + 35 * field + 50 * haze,
               75 + 30 * field + 40 * haze);
  }
  // The sky: from the horizon's haze to a deeper blue, with soft clouds;
  // in grey (what blob and contrast see) 115 at the horizon to 80 at 30 deg,
  // the clouds up to 150, below the sphere's 163 as a warm drone stands
  // above the sky in infrared, but not by much over a cloud.
  const double up = std::min(elevation / 30.0, 1.0);
  const double cloud = std::max(0.0, noise(from_tower / 6.0, elevation / 2.0, seed + 4) - 0.55) * 2;
  const double b = 150 - 45 * up, g = 125 - 40 * up, r = 95 - 30 * up;
  return bgr(b + (170 - b) * cloud, g + (150 - g) * cloud, r + (135 - r) * cloud);
}

void Backdrop::draw(const CameraPose& pose, double t, cv::Mat& frame) const {
  const cv::Size size = camera_.size;
  frame.create(size, CV_8UC3);
  const Eigen::Matrix3f R = pose.R_w_c().cast<float>();
  // Rows on every core: ~100 ns a pixel (atan2, the noise), 30 ms a 640x480 frame on one.
  cv::parallel_for_(cv::Range(0, size.height), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      cv::Vec3b* row = frame.ptr<cv::Vec3b>(y);
      const cv::Vec3f* r = rays_.data() + std::size_t(y) * size.width;
      for (int x = 0; x < size.width; ++x) {
        const Eigen::Vector3f d = R * Eigen::Vector3f(r[x][0], r[x][1], r[x][2]);
        row[x] = far(d.cast<double>());
      }
    }
  });
  if (!settings_.overlays) return;
  // The camera's own overlays, fixed in the image: a reticle at the centre
  // and text, as on the real infrared clips.
  const cv::Scalar white(235, 235, 235);
  const cv::Point c(size.width / 2, size.height / 2);
  const int r = std::max(8, std::min(size.width, size.height) / 12);
  cv::circle(frame, c, r, white, 1, cv::LINE_AA);
  for (const cv::Point dir : {cv::Point(1, 0), cv::Point(-1, 0), cv::Point(0, 1), cv::Point(0, -1)})
    cv::line(frame, c + dir * (r / 3), c + dir * (2 * r), white, 1, cv::LINE_AA);
  const double scale = std::max(0.3, size.width / 1280.0);
  cv::putText(frame, "TSP SIM  CAM 1  EO  1.0X", {8, int(8 + 22 * scale)}, cv::FONT_HERSHEY_SIMPLEX,
              scale, white, 1, cv::LINE_AA);
  const long s = static_cast<long>(std::floor(t));
  char clock[32];
  std::snprintf(clock, sizeof clock, "T+%02ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  int baseline = 0;
  const cv::Size text = cv::getTextSize(clock, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline);
  cv::putText(frame, clock, {size.width - text.width - 8, size.height - 8 - baseline},
              cv::FONT_HERSHEY_SIMPLEX, scale, white, 1, cv::LINE_AA);
}

}  // namespace tsp::vision
