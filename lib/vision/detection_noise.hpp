#pragma once
// The second stage of tsp-ingest: the detections' own noise, estimated
// from the data, for a measurement covariance that is about right rather
// than only large enough (--pixel-sigma auto, --size-sigma auto).
//
//   std::vector<Sighting> seen = ...;                       // every frame, gaps too
//   const DetectionNoise n = estimate_detection_noise(seen);
//   if (std::isfinite(n.u)) use(n.u, n.v, n.size);          // NaN: too few runs of 5
//
// The common mistake is to estimate it from the detections alone with the
// gaps dropped: the differences would then span a gap and count the
// target's motion as noise. A gap must stay in the series as NaN.

#include <vector>

#include "vision/sightings.hpp"

namespace tsp::vision {

/// The standard deviation of the white noise on a smooth series `x` (NaN
/// marks a gap), from its fourth differences over five consecutive values:
/// they cancel any cubic, so slow motion drops out, and of noise sigma they
/// have variance 70 sigma^2. Robust: 1.4826 median |d4| / sqrt(70), so a
/// few jumps (a wrong detection) do not count. NaN with fewer than 10.
double difference_noise(const std::vector<double>& x);

/// One sigma of the detector's centre (per axis) and size [px]; NaN with
/// too few consecutive detections.
struct DetectionNoise {
  double u = 0.0, v = 0.0, size = 0.0;
};

/// difference_noise of the u, v and size series of `sightings` (a frame
/// each, in order; a gap is NaN).
DetectionNoise estimate_detection_noise(const std::vector<Sighting>& sightings);

}  // namespace tsp::vision
