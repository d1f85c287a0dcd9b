#include "vision/render.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace tsp::vision {

std::optional<Eigen::Vector2d> render_sphere(const SphereScene& scene,
                                             const Eigen::Vector3d& centre_w, cv::Mat& frame) {
  const CameraModel& cam = scene.camera;
  frame.create(cam.size, CV_8UC3);
  frame.setTo(scene.background);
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
        row[x][ch] = cv::saturate_cast<uchar>(a * scene.color[ch] + (1 - a) * scene.background[ch]);
    }
  }
  return c;
}

}  // namespace tsp::vision
