#pragma once
// The measurements' own noise estimated from the measurements, causally:
// fourth differences of consecutive positions cancel any cubic motion, so
// slow motion drops out, and of white noise of deviation sigma they have
// variance 70 sigma^2. Robust: sigma = 1.4826 median |d4| / sqrt(70) over
// the last `window` differences, so a few jumps (outliers) do not count.
//
//   RunningNoise noise;
//   noise.add(t, z);                       // each measurement, in time order
//   if (noise.ready()) R = noise.covariance();

#include <cstddef>
#include <vector>

#include "core/types.hpp"

namespace tsp {

class RunningNoise {
 public:
  explicit RunningNoise(std::size_t window = 2048) : window_(window) {}
  /// The next measurement; a gap longer than twice the last interval starts
  /// a new run of consecutive positions.
  void add(double t, const Vec2& z);
  /// Enough differences for an estimate (32).
  bool ready() const { return ready_; }
  /// Per axis [m].
  Vec2 sigma() const { return sigma_; }
  Mat2 covariance() const { return sigma_.cwiseAbs2().asDiagonal(); }

 private:
  void estimate();
  std::size_t window_;
  Vec2 z_[5];
  double t_last_ = 0, dt_last_ = 0;
  std::size_t run_ = 0;
  std::vector<double> d_[2];
  std::size_t next_ = 0, added_ = 0;
  Vec2 sigma_ = Vec2::Zero();
  bool ready_ = false;
};

}  // namespace tsp
