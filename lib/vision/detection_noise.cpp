#include "vision/detection_noise.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tsp::vision {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A series per frame, NaN in a gap.
std::vector<double> series(const std::vector<Sighting>& sightings, double Detection::*of) {
  std::vector<double> x;
  x.reserve(sightings.size());
  for (const Sighting& s : sightings)
    x.push_back(s.detection ? (*s.detection).*of : kNaN);
  return x;
}

}  // namespace

double difference_noise(const std::vector<double>& x) {
  std::vector<double> d4;
  for (std::size_t k = 0; k + 4 < x.size(); ++k) {
    const double d = x[k] - 4 * x[k + 1] + 6 * x[k + 2] - 4 * x[k + 3] + x[k + 4];
    if (std::isfinite(d)) d4.push_back(std::fabs(d));
  }
  if (d4.size() < 10) return kNaN;
  auto mid = d4.begin() + std::ptrdiff_t(d4.size() / 2);
  std::nth_element(d4.begin(), mid, d4.end());
  return 1.482602218505602 * *mid / std::sqrt(70.0);
}

DetectionNoise estimate_detection_noise(const std::vector<Sighting>& sightings) {
  return {difference_noise(series(sightings, &Detection::u)),
          difference_noise(series(sightings, &Detection::v)),
          difference_noise(series(sightings, &Detection::size))};
}

}  // namespace tsp::vision
