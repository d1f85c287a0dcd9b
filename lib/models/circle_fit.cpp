#include "models/circle_fit.hpp"

#include <string>

namespace tsp {

std::string CircleFitSettings::problem() const {
  if (window < 1) return "fit window must be at least 1 pair, got " + std::to_string(window);
  if (baseline < 1) return "baseline must be at least 1 sample, got " + std::to_string(baseline);
  if (min_pairs < 0) return "min pairs must be >= 0, got " + std::to_string(min_pairs);
  if (!(min_turn_rate >= 0.0)) return "min turn rate must be >= 0 rad/s";
  return {};
}

const char* to_string(MotionKind kind) {
  switch (kind) {
    case MotionKind::Still:
      return "still";
    case MotionKind::Straight:
      return "straight";
    case MotionKind::Circle:
      return "circle";
  }
  return "?";
}

template class CircleFit<double>;

}  // namespace tsp
