#include "vision/detection.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/background_segm.hpp>
#include <string>

#include "core/error.hpp"

namespace tsp::vision {

namespace {

using detail::Blob;
using detail::Plane;

cv::Mat disc(int radius) {
  return cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * radius + 1, 2 * radius + 1});
}

void require(bool ok, const std::string& what) {
  if (!ok) throw ConfigError(what);
}

// Mean and std of `plane` on the ring between `inner` and `outer` (both
// clipped to the image): the target's immediate surroundings, leaving out
// the pixels `skip` marks (learnt clutter: a reticle's line beside the
// target is not its background). The std is the second lowest of the
// ring's four sides' (above, below, left, right), so that an edge across
// one or two sides (a roof behind the target) is not taken for noise,
// while texture all round (trees) still is.
void ring_stats(const Plane& plane, const cv::Rect& inner, const cv::Rect& outer,
                const cv::Mat& skip, double& mean, double& std) {
  double sum[4] = {}, sum2[4] = {};
  std::size_t n[4] = {};
  for (int y = outer.y; y < outer.y + outer.height; ++y) {
    const uchar* row = plane.image.ptr<uchar>(y - plane.origin.y) - plane.origin.x;
    const uchar* masked = skip.empty() ? nullptr : skip.ptr<uchar>(y);
    const int side_y = y < inner.y ? 0 : y >= inner.y + inner.height ? 1 : -1;
    for (int x = outer.x; x < outer.x + outer.width; ++x) {
      if (inner.contains({x, y}) || (masked && masked[x])) continue;
      const int k = side_y >= 0 ? side_y : x < inner.x ? 2 : 3;
      sum[k] += row[x];
      sum2[k] += double(row[x]) * row[x];
      ++n[k];
    }
  }
  double all = 0.0, all_n = 0.0;
  double stds[4];
  int sides = 0;
  for (int k = 0; k < 4; ++k) {
    all += sum[k];
    all_n += double(n[k]);
    if (n[k] < 3) continue;
    const double m = sum[k] / double(n[k]);
    stds[sides++] = std::sqrt(std::max(0.0, sum2[k] / double(n[k]) - m * m));
  }
  mean = all_n > 0 ? all / all_n : 0.0;
  // The second lowest (the lowest when only one side is in the frame); by
  // hand: std::sort on four doubles draws g++ 12's false -Warray-bounds.
  double lowest = 1e300, second = 1e300;
  for (int k = 0; k < sides; ++k) {
    if (stds[k] < lowest)
      second = lowest, lowest = stds[k];
    else if (stds[k] < second)
      second = stds[k];
  }
  std = sides == 0 ? 0.0 : sides == 1 ? lowest : second;
}

// The 8-connected blobs of `binary` (cleared as it goes), their pixels in
// `pixels`. A flood fill from each set pixel: the candidate pixels are few,
// and connectedComponentsWithStats cost more than the rest of a windowed
// search together.
void label_blobs(cv::Mat& binary, std::vector<cv::Point>& pixels, std::vector<Blob>& blobs) {
  pixels.clear();
  blobs.clear();
  const int w = binary.cols, h = binary.rows;
  for (int y0 = 0; y0 < h; ++y0) {
    uchar* row = binary.ptr<uchar>(y0);
    for (int x0 = 0; x0 < w; ++x0) {
      if (!row[x0]) continue;
      Blob blob;
      blob.first = pixels.size();
      row[x0] = 0;
      pixels.emplace_back(x0, y0);
      int x_min = x0, x_max = x0, y_max = y0;
      for (std::size_t q = blob.first; q < pixels.size(); ++q) {
        const cv::Point p = pixels[q];
        for (int y = std::max(0, p.y - 1); y <= std::min(h - 1, p.y + 1); ++y) {
          uchar* r = binary.ptr<uchar>(y);
          for (int x = std::max(0, p.x - 1); x <= std::min(w - 1, p.x + 1); ++x) {
            if (!r[x]) continue;
            r[x] = 0;
            pixels.emplace_back(x, y);
            x_min = std::min(x_min, x);
            x_max = std::max(x_max, x);
            y_max = std::max(y_max, y);
          }
        }
      }
      blob.count = pixels.size() - blob.first;
      blob.box = cv::Rect(x_min, y0, x_max - x_min + 1, y_max - y0 + 1);
      blobs.push_back(blob);
    }
  }
}

// Sub-pixel centre in the frame: the centroid of a blob's `count` pixels
// `px` (in `roi`) weighted by how much each stands out (for the top-hat:
// its contrast); nothing when none does.
std::optional<cv::Point2d> weighted_centre(const cv::Point* px, std::size_t count,
                                           const cv::Mat& weight, const cv::Rect& roi) {
  double sw = 0.0, su = 0.0, sv = 0.0;
  for (std::size_t k = 0; k < count; ++k) {
    const double w = std::max(0.0f, weight.at<float>(px[k]));
    sw += w;
    su += w * px[k].x;
    sv += w * px[k].y;
  }
  if (!(sw > 0.0)) return std::nullopt;
  return cv::Point2d(roi.x + su / sw, roi.y + sv / sw);
}

}  // namespace

void validate(const DetectorSettings& s) {
  for (const cv::Rect& m : s.masks)
    require(m.width > 0 && m.height > 0 && m.x >= 0 && m.y >= 0,
            "mask: a rectangle x,y,w,h needs x,y >= 0 and w,h > 0");
  require(s.close_radius >= 0 && s.close_radius <= 10, "close-radius: must be in 0..10 px");
  require(s.open_radius >= 0 && s.open_radius <= 10, "open-radius: must be in 0..10 px");
  require(s.min_area >= 1, "min-area: must be at least 1 px");
  require(s.max_area >= s.min_area, "max-area: must be at least min-area");
  require(s.max_extent >= 1, "max-extent: must be at least 1 px");
  require(s.max_aspect >= 1.0, "max-aspect: must be at least 1");
  require(s.min_score >= 0.0, "min-score: must not be negative");
  require(s.noise_floor > 0.0, "noise-floor: must be positive");
  require(s.window >= 0, "window: must not be negative (0 = whole frame)");
  require(s.lost_after >= 1, "lost-after: must be at least 1 frame");
  require(s.max_jump >= 0.0, "max-jump: must not be negative");
  require(s.clutter_every >= 0, "clutter-every: must not be negative (0 = off)");
  require(s.clutter_samples >= 1 && s.clutter_samples <= 8, "clutter-samples: must be in 1..8");
  require(s.clutter_fired >= 1 && s.clutter_fired <= s.clutter_samples,
          "clutter-fired: must be in 1..clutter-samples");
  require(s.confirm_frames >= 1, "confirm-frames: must be at least 1");
}

Detector::Detector(DetectorSettings settings) : settings_(std::move(settings)) {
  validate(settings_);
  if (settings_.close_radius > 0) close_kernel_ = disc(settings_.close_radius);
  if (settings_.open_radius > 0) open_kernel_ = disc(settings_.open_radius);
  // A pixel's sample bits: shifted one place per sample (the oldest beyond
  // clutter_samples dropped), and masked when enough of them are set.
  shift_lut_.create(1, 256, CV_8U);
  popcount_lut_.create(1, 256, CV_8U);
  const int keep = (1 << settings_.clutter_samples) - 1;
  for (int b = 0; b < 256; ++b) {
    shift_lut_.at<uchar>(b) = uchar((b << 1) & keep);
    popcount_lut_.at<uchar>(b) =
        __builtin_popcount(unsigned(b)) >= settings_.clutter_fired ? 255 : 0;
  }
}

void Detector::prime(const cv::Mat& frame) {
  if (settings_.clutter_every == 0 || !learns_clutter()) return;
  if (frame.depth() != CV_8U || (frame.channels() != 1 && frame.channels() != 3))
    throw InputError("frame", 0, 0, "expected an 8-bit grey or BGR image");
  const cv::Mat* gray = &frame;
  if (frame.channels() == 3) {
    cv::cvtColor(frame, gray_, cv::COLOR_BGR2GRAY);
    gray = &gray_;
  }
  learn_clutter(frame, *gray, nullptr);
}

// Samples the whole frame's candidate pixels (those of this frame's
// whole-frame search when there was one) into the clutter history and
// remakes the mask.
void Detector::learn_clutter(const cv::Mat& frame, const cv::Mat& gray,
                             const cv::Mat* full_binary) {
  const cv::Rect whole(0, 0, frame.cols, frame.rows);
  if (!full_binary) {
    respond(frame, gray, whole, clutter_binary_, clutter_weight_);
    full_binary = &clutter_binary_;
  }
  if (clutter_history_.empty()) clutter_history_ = cv::Mat::zeros(frame.size(), CV_8UC1);
  // Near the track the pixels keep their history: a target that hovers is
  // never learnt as clutter (a lamp is learnt before it can be taken for
  // the target, in the first samples or while the target is elsewhere).
  cv::Rect keep;
  const bool tracked = last_ && frames_since_last_ < settings_.lost_after;
  if (tracked) {
    const int r = settings_.max_extent;
    keep = cv::Rect(int(last_->x) - r, int(last_->y) - r, 2 * r + 1, 2 * r + 1) & whole;
    clutter_history_(keep).copyTo(clutter_keep_);
  }
  cv::LUT(clutter_history_, shift_lut_, clutter_history_);
  // Candidates are 255: their lowest bit is the new sample.
  cv::Mat fired;
  cv::bitwise_and(*full_binary, cv::Scalar(1), fired);
  cv::bitwise_or(clutter_history_, fired, clutter_history_);
  if (tracked && keep.area() > 0) clutter_keep_.copyTo(clutter_history_(keep));
  ++clutter_taken_;
  if (clutter_taken_ < settings_.clutter_fired) return;
  cv::LUT(clutter_history_, popcount_lut_, clutter_mask_);
  // The edges of a compressed overlay flicker by a pixel.
  cv::dilate(clutter_mask_, clutter_mask_, cv::Mat());
}

std::optional<Detection> Detector::detect(const cv::Mat& frame) {
  if (frame.depth() != CV_8U || (frame.channels() != 1 && frame.channels() != 3))
    throw InputError("frame", 0, 0, "expected an 8-bit grey or BGR image");
  const cv::Rect whole(0, 0, frame.cols, frame.rows);
  const bool colour = frame.channels() == 3;
  if (colour) gray_.create(frame.size(), CV_8UC1);  // kept from frame to frame
  const cv::Mat& gray = colour ? gray_ : frame;

  // Grey only where the search looks (the window, the background square and
  // the ring about a candidate): converting whole frames cost a fifth of
  // the decode time.
  const int pad = std::max({pad_, settings_.max_extent, 3}) + 1;
  auto grey = [&](const cv::Rect& roi) {
    if (!colour) return;
    const cv::Rect r =
        cv::Rect(roi.x - pad, roi.y - pad, roi.width + 2 * pad, roi.height + 2 * pad) & whole;
    cv::Mat dst = gray_(r);
    cv::cvtColor(frame(r), dst, cv::COLOR_BGR2GRAY);
  };

  const DetectorSettings& s = settings_;
  const bool sample =
      s.clutter_every > 0 && learns_clutter() && frame_index_ % std::size_t(s.clutter_every) == 0;
  std::optional<Detection> found;
  const bool tracking = last_ && settings_.window > 0 && frames_since_last_ < settings_.lost_after;
  if (tracking) {
    // Constant velocity from the last two detections, per frame.
    cv::Point2d predicted = *last_;
    if (previous_) predicted += (*last_ - *previous_) * double(frames_since_last_ + 1);
    const int w = settings_.window;
    const cv::Rect roi = cv::Rect(int(std::lround(predicted.x)) - w,
                                  int(std::lround(predicted.y)) - w, 2 * w + 1, 2 * w + 1) &
                         whole;
    if (roi.area() > 0) {
      if (needs_full_frame()) {
        // A learnt background must see every pixel each frame; candidates
        // are still taken from the window only.
        grey(whole);
        found = search(frame, gray, whole, &predicted);
        if (found && !roi.contains({int(found->u), int(found->v)})) found.reset();
      } else {
        grey(roi);
        found = search(frame, gray, roi, &predicted);
      }
    }
  } else {
    ++full_searches_;
    grey(whole);
    full_search_ = sample;  // its candidates are the sample: no second pass
    found = search(frame, gray, whole, nullptr);
  }

  if (found) {
    ++streak_;
    const double by_score = found->score / (found->score + s.min_score);
    const double by_track = std::min(1.0, double(streak_) / s.confirm_frames);
    found->confidence *= by_score * by_track;
  } else {
    streak_ = 0;
  }

  if (found) {
    const cv::Point2d p(found->u, found->v);
    // Keep the previous point only when it was the frame before, so the
    // velocity is per frame.
    if (last_ && frames_since_last_ == 0)
      previous_ = last_;
    else
      previous_.reset();
    last_ = p;
    frames_since_last_ = 0;
  } else {
    ++frames_since_last_;
  }
  if (sample) {
    if (!full_search_) grey(whole);
    learn_clutter(frame, gray, full_search_ ? &full_binary_ : nullptr);
  }
  full_search_ = false;
  ++frame_index_;
  return found;
}

std::optional<Detection> Detector::search(const cv::Mat& frame, const cv::Mat& gray,
                                          const cv::Rect& roi, const cv::Point2d* predicted) {
  respond(frame, gray, roi, binary_, weight_);
  if (full_search_) binary_.copyTo(full_binary_);  // the clutter's sample, unmasked
  for (const cv::Rect& m : settings_.masks) {
    const cv::Rect inside = m & roi;
    if (inside.area() > 0) binary_(inside - roi.tl()).setTo(0);
  }
  if (!clutter_mask_.empty()) {
    cv::Mat b = binary_;
    b.setTo(0, clutter_mask_(roi));
  }
  if (!close_kernel_.empty()) cv::morphologyEx(binary_, binary_, cv::MORPH_CLOSE, close_kernel_);
  if (!open_kernel_.empty()) cv::morphologyEx(binary_, binary_, cv::MORPH_OPEN, open_kernel_);
  label_blobs(binary_, pixels_, blobs_);

  const DetectorSettings& s = settings_;
  const double max_jump = s.max_jump > 0.0 ? s.max_jump : 1e300;
  std::optional<Detection> best;
  double best_rank = 0.0, best_background = 0.0;
  const Blob* best_blob = nullptr;
  for (const Blob& blob : blobs_) {
    const int area = int(blob.count);
    const int bw = blob.box.width, bh = blob.box.height;
    if (area < s.min_area || area > s.max_area) continue;
    if (std::max(bw, bh) > s.max_extent) continue;
    if (double(std::max(bw, bh)) / std::min(bw, bh) > s.max_aspect) continue;
    const cv::Point* px = pixels_.data() + blob.first;

    const std::optional<cv::Point2d> found = weighted_centre(px, blob.count, weight_, roi);
    if (!found) continue;
    const cv::Point2d centre = *found;
    if (predicted && cv::norm(centre - *predicted) > max_jump) continue;

    // Score: contrast over the surroundings' noise; low on textured
    // backgrounds (trees), which is the uniform-background gate. In grey,
    // and for a colour target also in each colour channel (one as bright as
    // the sky stands out in colour only), the best of them.
    const cv::Rect box = blob.box + roi.tl();
    const int margin = std::max(3, std::max(bw, bh));
    const cv::Rect whole(0, 0, gray.cols, gray.rows);
    const cv::Rect inner(box.x - 1, box.y - 1, box.width + 2, box.height + 2);
    const cv::Rect outer =
        cv::Rect(box.x - margin, box.y - margin, box.width + 2 * margin, box.height + 2 * margin) &
        whole;
    std::size_t planes = 1;
    planes_[0] = {gray, {0, 0}};
    if (measures_colour() && frame.channels() == 3) {
      cv::split(frame(outer), channels_);
      for (int c = 0; c < 3; ++c)
        planes_[planes++] = {channels_[c], outer.tl()};
    }
    double score = -1.0, mean = 0.0;
    std::size_t plane = 0;
    for (std::size_t k = 0; k < planes; ++k) {
      double m = 0.0, sd = 0.0, contrast = 0.0;
      ring_stats(planes_[k], inner, outer, clutter_mask_, m, sd);
      for (std::size_t q = 0; q < blob.count; ++q)
        contrast = std::max(contrast, std::fabs(planes_[k].at(px[q] + roi.tl()) - m));
      const double sk = contrast / std::max(sd, s.noise_floor);
      if (sk > score) score = sk, mean = m, plane = k;
    }
    if (score < s.min_score) continue;
    // Near a prediction the nearest candidate wins (a flock of birds may
    // stand out more than the drone); on a whole-frame search the strongest.
    const double rank = predicted ? -cv::norm(centre - *predicted) : score;
    if (best && best_rank >= rank) continue;
    best_rank = rank;
    best = Detection{centre.x, centre.y, std::sqrt(4.0 * area / M_PI), score, area, box};
    // The track's share of the confidence: 1 at the prediction, falling
    // off over the window (detect() multiplies in the score and streak).
    best->confidence =
        predicted
            ? std::exp(-0.5 *
                       std::pow(cv::norm(centre - *predicted) / std::max(1.0, 0.5 * s.window), 2))
            : 1.0;
    best_blob = &blob;
    best_background = mean;
    // The next candidate's split reuses the channels' buffers.
    best_plane_ = plane == 0 ? planes_[0] : Plane{planes_[plane].image.clone(), outer.tl()};
  }
  if (best) {
    best->size = coverage_diameter(best_plane_, *best_blob, roi.tl(), best_background, best->size);
    const cv::Rect around(best->box.x - 1, best->box.y - 1, best->box.width + 2,
                          best->box.height + 2);
    best->clipped = (around & cv::Rect(0, 0, gray.cols, gray.rows)) != around;
    for (const cv::Rect& m : s.masks)
      best->clipped = best->clipped || (around & m).area() > 0;
  }
  return best;
}

double Detector::coverage_diameter(const Plane& plane, const Blob& blob, cv::Point offset,
                                   double background, double fallback) {
  // The blob's pixels on a map one pixel larger all round, then the rim
  // (the 8-neighbours it touches, where the edge pixels below the threshold
  // are) and the interior (pixels whose 4-neighbours are all in it).
  const cv::Rect box = blob.box + offset;
  cv::Mat& in = coverage_map_;
  in.create(box.height + 4, box.width + 4, CV_8UC1);
  in.setTo(0);
  const cv::Point* px = pixels_.data() + blob.first;
  const cv::Point origin = box.tl() - cv::Point(2, 2) - offset;
  for (std::size_t k = 0; k < blob.count; ++k)
    in.at<uchar>(px[k] - origin) = 1;
  const cv::Rect seen(plane.origin, plane.image.size());
  double interior = 0.0;
  int n_interior = 0;
  for (int y = 1; y + 1 < in.rows; ++y)
    for (int x = 1; x + 1 < in.cols; ++x)
      if (in.at<uchar>(y, x) && in.at<uchar>(y - 1, x) && in.at<uchar>(y + 1, x) &&
          in.at<uchar>(y, x - 1) && in.at<uchar>(y, x + 1)) {
        interior += plane.at(cv::Point(x, y) + box.tl() - cv::Point(2, 2));
        ++n_interior;
      }
  // Too small to have an inside, or too faint for the rim's grey levels to
  // say much (8-bit steps of more than 1/8 of the contrast): the
  // thresholded area is all there is.
  constexpr double kLeastContrast = 8.0;  // [grey levels]
  if (n_interior == 0) return fallback;
  const double contrast = interior / n_interior - background;
  if (std::fabs(contrast) < kLeastContrast) return fallback;
  double covered = 0.0;
  for (int y = 1; y + 1 < in.rows; ++y)
    for (int x = 1; x + 1 < in.cols; ++x) {
      bool near = false;
      for (int dy = -1; dy <= 1 && !near; ++dy)
        for (int dx = -1; dx <= 1 && !near; ++dx)
          near = in.at<uchar>(y + dy, x + dx) != 0;
      const cv::Point p = cv::Point(x, y) + box.tl() - cv::Point(2, 2);
      if (!near || !seen.contains(p)) continue;
      // A pixel's share of the target, from where its grey lies between the
      // sky's and the inside's: exact for a flat target on a flat sky.
      covered += std::clamp((plane.at(p) - background) / contrast, 0.0, 1.0);
    }
  return std::sqrt(4.0 * covered / M_PI);
}

// ------------------------------------------------------------------ blob

BlobDetector::BlobDetector(DetectorSettings settings, BlobSettings blob)
    : Detector(std::move(settings)), blob_(blob) {
  set_pad(blob_.background_radius);
  require(blob_.background_radius >= 1 && blob_.background_radius <= 100,
          "background-radius: must be in 1..100 px");
  require(blob_.threshold > 0.0, "threshold: must be positive");
  kernel_ = cv::getStructuringElement(
      cv::MORPH_RECT, {2 * blob_.background_radius + 1, 2 * blob_.background_radius + 1});
}

void BlobDetector::respond(const cv::Mat&, const cv::Mat& gray, const cv::Rect& roi,
                           cv::Mat& binary, cv::Mat& weight) {
  // The top-hat near the window's edge needs the background beyond it.
  const int r = blob_.background_radius;
  const cv::Rect padded = cv::Rect(roi.x - r, roi.y - r, roi.width + 2 * r, roi.height + 2 * r) &
                          cv::Rect(0, 0, gray.cols, gray.rows);
  cv::morphologyEx(gray(padded), tophat_,
                   blob_.polarity == Polarity::bright ? cv::MORPH_TOPHAT : cv::MORPH_BLACKHAT,
                   kernel_);
  const cv::Mat inner = tophat_(roi - padded.tl());
  cv::threshold(inner, binary, blob_.threshold, 255, cv::THRESH_BINARY);
  inner.convertTo(weight, CV_32F);
}

// ------------------------------------------------------------------ colour

ColorDetector::ColorDetector(DetectorSettings settings, ColorSettings color)
    : Detector(std::move(settings)), color_(color) {
  for (int k = 0; k < 3; ++k) {
    const double top = k == 0 ? 180.0 : 255.0;
    require(color_.hsv_min[k] >= 0 && color_.hsv_min[k] <= top && color_.hsv_max[k] >= 0 &&
                color_.hsv_max[k] <= top,
            "hsv-min/hsv-max: H must be in 0..180, S and V in 0..255");
    require(k == 0 || color_.hsv_min[k] <= color_.hsv_max[k],
            "hsv-min/hsv-max: S and V minimum above maximum");
  }
}

void ColorDetector::respond(const cv::Mat& frame, const cv::Mat&, const cv::Rect& roi,
                            cv::Mat& binary, cv::Mat& weight) {
  if (frame.channels() != 3) throw InputError("frame", 0, 0, "the colour detector needs colour");
  cv::cvtColor(frame(roi), hsv_, cv::COLOR_BGR2HSV);
  const cv::Scalar& a = color_.hsv_min;
  const cv::Scalar& b = color_.hsv_max;
  if (a[0] <= b[0]) {
    cv::inRange(hsv_, a, b, binary);
  } else {  // the hue range wraps around red
    cv::inRange(hsv_, a, cv::Scalar(180, b[1], b[2]), lo_);
    cv::inRange(hsv_, cv::Scalar(0, a[1], a[2]), b, hi_);
    cv::bitwise_or(lo_, hi_, binary);
  }
  binary.convertTo(weight, CV_32F, 1.0 / 255.0);
}

// ------------------------------------------------------------------ motion

struct MotionDetector::Model {
  cv::Ptr<cv::BackgroundSubtractorMOG2> mog2;
};

MotionDetector::MotionDetector(DetectorSettings settings, MotionSettings motion)
    : Detector(std::move(settings)), model_(std::make_unique<Model>()) {
  require(motion.history >= 2, "history: must be at least 2 frames");
  require(motion.var_threshold > 0.0, "var-threshold: must be positive");
  model_->mog2 = cv::createBackgroundSubtractorMOG2(motion.history, motion.var_threshold, false);
}

MotionDetector::~MotionDetector() = default;

void MotionDetector::respond(const cv::Mat& frame, const cv::Mat&, const cv::Rect& roi,
                             cv::Mat& binary, cv::Mat& weight) {
  model_->mog2->apply(frame, foreground_);
  binary = foreground_(roi).clone();
  binary.convertTo(weight, CV_32F, 1.0 / 255.0);
}

}  // namespace tsp::vision
