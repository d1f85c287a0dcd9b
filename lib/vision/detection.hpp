#pragma once
// Finding the target in one video frame: a bright or dark blob on a uniform
// background (infrared against sky), a colour range, or motion against a
// learnt background. All three share the search window, the overlay masks,
// the morphology, the gates and the sub-pixel centre (detection.cpp).
//
//   tsp::vision::DetectorSettings s;           // gates, masks, window
//   s.masks.push_back({0, 0, 640, 100});       // on-screen text at the top
//   tsp::vision::BlobDetector blob(s, {});     // bright blob by default
//   while (video.read(frame))
//     if (auto d = blob.detect(frame)) use(d->u, d->v);   // else: a gap
//
// A detector keeps state between frames (the last detection, the learnt
// background): feed it the frames in order, one detector per video.

#include <limits>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace tsp::vision {

/// The target as seen in one frame, in pixels (u right, v down, the centre
/// of the top-left pixel at 0,0 as OpenCV has it).
struct Detection {
  double u = 0.0;  ///< sub-pixel centre, column [px]
  double v = 0.0;  ///< sub-pixel centre, row [px]
  /// Apparent size: diameter of the disc of the target's area [px], the
  /// edge pixels counted by the share of them it covers (from their grey
  /// between the surroundings' and the inside's), so it is sub-pixel on a
  /// flat target; the thresholded area for one too small or too faint in grey.
  double size = 0.0;
  /// Contrast over the local background's noise, (peak - mean) / std, in
  /// grey or, for the colour detector, the channel where it is highest.
  double score = 0.0;
  int area = 0;  ///< pixels in the blob
  cv::Rect box;  ///< bounding box of the blob's pixels
  /// The blob reaches the frame's edge or a mask: part of the target may be
  /// hidden, so its size (and the centre, a little) may be short.
  bool clipped = false;
  /// How sure the detector is that this is the target, 0..1: the score's
  /// share (score / (score + min_score)) times the track's (how many frames
  /// in a row it has been seen, up to `confirm_frames`, and how near the
  /// prediction it is). README "Detection in clutter". NaN (an empty cell)
  /// for a detection from elsewhere whose file gives none.
  double confidence = std::numeric_limits<double>::quiet_NaN();
};

/// What every detector shares: where to look, what counts as a target.
struct DetectorSettings {
  std::vector<cv::Rect> masks;  ///< never detect inside these (overlays); pixels of the frame
  // Morphology on the binary image, radius in pixels (0 = off). Closing
  // first joins a target split by a dark stripe; opening removes single
  // noise pixels.
  int close_radius = 1;
  int open_radius = 0;
  // Gates on the blob.
  int min_area = 3;          ///< [px]
  int max_area = 600;        ///< [px]
  int max_extent = 40;       ///< the box's longer side at most this [px]
  double max_aspect = 5.0;   ///< longer over shorter side of the box
  double min_score = 6.0;    ///< contrast-to-noise against its surroundings
  double noise_floor = 2.0;  ///< grey levels: the std used when the sky is flat (clipped)
  // Search window: a square of this half-size about where the last
  // detection predicts the target; the whole frame when there is none.
  int window = 32;        ///< half-size [px]; 0 = always the whole frame
  int lost_after = 3;     ///< frames without a detection before searching the whole frame
  double max_jump = 0.0;  ///< in the window: the farthest from the prediction [px]; 0 = window
  // Static clutter (overlay text, a reticle, lamps on a tower): candidate
  // pixels of the whole frame sampled every `clutter_every` frames (each of
  // the first `clutter_samples` frames, and every whole-frame search); a
  // pixel that was a candidate in at least `clutter_fired` of the last
  // `clutter_samples` samples is masked. Near a moving track the pixels
  // are not sampled, so the target itself is never learnt as clutter.
  int clutter_every = 50;   ///< frames between samples; 0 = off
  int clutter_samples = 8;  ///< samples remembered (1..8)
  int clutter_fired = 6;    ///< of them a candidate to be masked
  /// Frames in a row a track needs to reach full confidence.
  int confirm_frames = 5;
};

namespace detail {
/// A connected set of candidate pixels (the detector's working data).
struct Blob {
  cv::Rect box;                      ///< in the search region
  std::size_t first = 0, count = 0;  ///< its pixels in the detector's shared list
};
/// One 8-bit channel of (part of) the frame, addressed in frame pixels.
struct Plane {
  cv::Mat image;
  cv::Point origin;  ///< the frame pixel of image(0, 0)
  uchar at(cv::Point p) const { return image.at<uchar>(p - origin); }
};
}  // namespace detail

/// Checks a settings struct; throws ConfigError naming the setting.
void validate(const DetectorSettings& s);

class Detector {
 public:
  explicit Detector(DetectorSettings settings);
  virtual ~Detector() = default;
  Detector(const Detector&) = delete;
  Detector& operator=(const Detector&) = delete;

  /// The target in `frame` (8-bit, 1 or 3 channels, the same size every
  /// call), or nothing: a gap.
  std::optional<Detection> detect(const cv::Mat& frame);
  /// Learns the static clutter from one of the video's first frames, before
  /// the first detect(), so that an overlay is masked from frame 0 on (else
  /// the first whole-frame search may take the strongest overlay character
  /// for the target and hold it). Give it `clutter_samples` frames spread
  /// over the first second or so (SightingReader: every 4th of the first 32).
  void prime(const cv::Mat& frame);

  const DetectorSettings& settings() const { return settings_; }
  /// Frames searched whole (lost or first) so far; the rest used the window.
  std::size_t full_searches() const { return full_searches_; }
  /// The learnt static clutter: 255 where masked (empty before the first
  /// sample), in frame pixels.
  const cv::Mat& clutter_mask() const { return clutter_mask_; }

 protected:
  /// Fills `binary` (CV_8U, 0/255: candidate pixels) and `weight` (CV_32F,
  /// how much each pixel stands out; the centre is weighted by it) for
  /// `roi` of the frame. `gray` is the whole frame in grey.
  virtual void respond(const cv::Mat& frame, const cv::Mat& gray, const cv::Rect& roi,
                       cv::Mat& binary, cv::Mat& weight) = 0;
  /// Whether the detector must see every frame whole (a learnt background).
  virtual bool needs_full_frame() const { return false; }
  /// Whether the target is told by its colour: then it is scored (and its
  /// size measured) in the colour channel where it stands out most, not
  /// only in grey.
  virtual bool measures_colour() const { return false; }
  /// Whether candidate pixels can be learnt as static clutter (not for a
  /// learnt background: its `respond` must see each frame once).
  virtual bool learns_clutter() const { return true; }
  /// How far beyond the search region `respond` reads `gray` [px].
  void set_pad(int pad) { pad_ = pad; }

 private:
  std::optional<Detection> search(const cv::Mat& frame, const cv::Mat& gray, const cv::Rect& roi,
                                  const cv::Point2d* predicted);
  double coverage_diameter(const detail::Plane& plane, const detail::Blob& blob, cv::Point offset,
                           double background, double fallback);
  void learn_clutter(const cv::Mat& frame, const cv::Mat& gray, const cv::Mat* full_binary);
  DetectorSettings settings_;
  cv::Mat gray_, binary_, weight_, coverage_map_;
  cv::Mat channels_[3];
  detail::Plane planes_[4], best_plane_;  ///< grey and B, G, R about a candidate
  std::vector<cv::Point> pixels_;
  std::vector<detail::Blob> blobs_;
  cv::Mat close_kernel_, open_kernel_;
  std::optional<cv::Point2d> last_, previous_;  ///< last two detections (for the prediction)
  int frames_since_last_ = 0;
  int pad_ = 0;
  std::size_t full_searches_ = 0;
  // Static clutter: per pixel, the last samples as bits (newest lowest).
  cv::Mat clutter_history_, clutter_mask_, clutter_binary_, clutter_weight_, clutter_keep_;
  cv::Mat full_binary_;  ///< a whole-frame search's candidates, before labelling
  cv::Mat popcount_lut_, shift_lut_;
  std::size_t frame_index_ = 0;
  int clutter_taken_ = 0;     ///< samples so far
  bool full_search_ = false;  ///< this frame is searched whole and sampled for clutter
  int streak_ = 0;            ///< frames in a row with a detection
};

enum class Polarity { bright, dark };

/// A blob brighter (or darker) than its surroundings by a top-hat filter:
/// the frame minus its morphological opening with a square of side
/// 2*background_radius+1, so the sky's slow gradients and anything larger
/// than the square (trees, clouds) go, and small warm things stay.
struct BlobSettings {
  Polarity polarity = Polarity::bright;
  int background_radius = 12;  ///< [px]; larger than the target's half-size
  double threshold = 20.0;     ///< top-hat response of a candidate pixel [grey levels]
};

class BlobDetector final : public Detector {
 public:
  BlobDetector(DetectorSettings settings, BlobSettings blob);

 private:
  void respond(const cv::Mat& frame, const cv::Mat& gray, const cv::Rect& roi, cv::Mat& binary,
               cv::Mat& weight) override;
  BlobSettings blob_;
  cv::Mat kernel_, tophat_;
};

/// Pixels whose HSV colour lies in a box (OpenCV's ranges: H 0..180, S and V
/// 0..255; h_min > h_max wraps around red).
struct ColorSettings {
  cv::Scalar hsv_min{0, 100, 100};
  cv::Scalar hsv_max{10, 255, 255};
};

class ColorDetector final : public Detector {
 public:
  ColorDetector(DetectorSettings settings, ColorSettings color);

 private:
  void respond(const cv::Mat& frame, const cv::Mat& gray, const cv::Rect& roi, cv::Mat& binary,
               cv::Mat& weight) override;
  bool measures_colour() const override { return true; }
  ColorSettings color_;
  cv::Mat hsv_, lo_, hi_;
};

/// Moving pixels against a background learnt over the last `history`
/// frames (OpenCV's MOG2); needs the whole frame every time.
struct MotionSettings {
  int history = 100;            ///< frames
  double var_threshold = 25.0;  ///< squared Mahalanobis distance of a foreground pixel
};

class MotionDetector final : public Detector {
 public:
  MotionDetector(DetectorSettings settings, MotionSettings motion);
  ~MotionDetector() override;

 private:
  void respond(const cv::Mat& frame, const cv::Mat& gray, const cv::Rect& roi, cv::Mat& binary,
               cv::Mat& weight) override;
  bool needs_full_frame() const override { return true; }
  bool learns_clutter() const override { return false; }
  struct Model;
  std::unique_ptr<Model> model_;
  cv::Mat foreground_;
};

}  // namespace tsp::vision
