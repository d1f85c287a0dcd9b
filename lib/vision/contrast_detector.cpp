#include "vision/contrast_detector.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "core/error.hpp"

namespace tsp::vision {

ContrastDetector::ContrastDetector(DetectorSettings settings, ContrastSettings contrast)
    : Detector(std::move(settings)), contrast_(std::move(contrast)) {
  if (contrast_.cells.empty()) throw ConfigError("contrast-cells: at least one cell size");
  for (int c : contrast_.cells)
    if (c < 1 || c > 31 || c % 2 == 0)
      throw ConfigError("contrast-cells: each cell side must be odd, in 1..31 px");
  if (!(contrast_.threshold > 0.0)) throw ConfigError("contrast-threshold: must be positive");
  // A cell of side c centred c px away reaches 1.5 c - 0.5 px out.
  reach_ = 3 * *std::max_element(contrast_.cells.begin(), contrast_.cells.end()) / 2;
  set_pad(reach_);
}

void ContrastDetector::respond(const cv::Mat&, const cv::Mat& gray, const cv::Rect& roi,
                               cv::Mat& binary, cv::Mat& weight) {
  const cv::Rect whole(0, 0, gray.cols, gray.rows);
  const int r = reach_;
  const cv::Rect padded = cv::Rect(roi.x - r, roi.y - r, roi.width + 2 * r, roi.height + 2 * r);
  // Beyond the frame's edge the border is repeated: a target at the edge
  // still has cells on that side, of the edge's own grey.
  cv::Mat src;
  const cv::Rect inside = padded & whole;
  cv::copyMakeBorder(gray(inside), src, inside.y - padded.y,
                     padded.y + padded.height - inside.y - inside.height, inside.x - padded.x,
                     padded.x + padded.width - inside.x - inside.width, cv::BORDER_REPLICATE);
  response_.create(roi.size(), CV_32F);
  response_.setTo(0.0f);
  const bool bright = contrast_.polarity == Polarity::bright;
  for (int c : contrast_.cells) {
    cv::boxFilter(src, mean_, CV_32F, {c, c}, {-1, -1}, true, cv::BORDER_REPLICATE);
    const cv::Mat centre = mean_(cv::Rect(r, r, roi.width, roi.height));
    // Whole-image operations on shifted views: vectorised, unlike a loop
    // over the eight neighbours of each pixel.
    for (int k = 0; k < 9; ++k) {
      if (k == 4) continue;
      const int dx = (k % 3 - 1) * c, dy = (k / 3 - 1) * c;
      const cv::Mat cell = mean_(cv::Rect(r + dx, r + dy, roi.width, roi.height));
      bright ? cv::subtract(centre, cell, diff_) : cv::subtract(cell, centre, diff_);
      if (k == 0)
        diff_.copyTo(least_);
      else
        cv::min(least_, diff_, least_);
    }
    if (c == contrast_.cells.front())
      least_.copyTo(response_);
    else
      cv::max(response_, least_, response_);
  }
  cv::threshold(response_, weight, 0.0, 0.0, cv::THRESH_TOZERO);
  cv::compare(response_, contrast_.threshold, binary, cv::CMP_GT);
}

}  // namespace tsp::vision
