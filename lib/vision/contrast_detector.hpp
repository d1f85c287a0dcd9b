#pragma once
// A small target told by its local contrast against every direction
// around it: the minimum over the eight neighbouring cells of the centre
// cell's mean minus theirs, at several cell sizes (the multiscale patch
// contrast of the infrared small-target literature: Wei, Gao, Zhang,
// "Multiscale patch-based contrast measure for small infrared target
// detection", Pattern Recognition 58, 2016, in its minimum-over-directions
// form). A blob brighter than all round stands out; an edge (a roof, a tree
// line) is brighter than one side only and a line (a reticle's, a mast)
// no brighter than its own cells along it, so both fall to about zero.
//
//   tsp::vision::ContrastDetector d(settings, {});   // bright by default
//   if (auto hit = d.detect(frame)) use(hit->u, hit->v);

#include "vision/detection.hpp"

namespace tsp::vision {

struct ContrastSettings {
  Polarity polarity = Polarity::bright;
  /// Cell sides tried, odd, smallest first [px]; the response is the
  /// largest over them (one about the target's size answers best).
  std::vector<int> cells{3, 5, 9};
  /// Minimum-over-directions contrast of a candidate pixel [grey levels].
  double threshold = 8.0;
};

class ContrastDetector final : public Detector {
 public:
  ContrastDetector(DetectorSettings settings, ContrastSettings contrast);

 private:
  void respond(const cv::Mat& frame, const cv::Mat& gray, const cv::Rect& roi, cv::Mat& binary,
               cv::Mat& weight) override;
  ContrastSettings contrast_;
  int reach_ = 0;  ///< how far beyond a pixel its cells reach [px]
  cv::Mat mean_, response_, diff_, least_;
};

}  // namespace tsp::vision
