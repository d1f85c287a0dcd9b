#include "filter/measurement_noise.hpp"

#include <algorithm>
#include <cmath>

namespace tsp {

namespace {
constexpr std::size_t kMinDifferences = 32;
constexpr std::size_t kEvery = 512;  // re-estimate after this many new differences
}  // namespace

void RunningNoise::add(double t, const Vec2& z) {
  const double dt = t - t_last_;
  if (run_ > 0 && run_ >= 2 && dt > 2 * dt_last_) run_ = 0;  // a gap: a new run
  if (run_ > 0) dt_last_ = dt;
  t_last_ = t;
  for (int i = 4; i > 0; --i)
    z_[i] = z_[i - 1];
  z_[0] = z;
  if (++run_ < 5) return;
  const Vec2 d4 = z_[0] - 4 * z_[1] + 6 * z_[2] - 4 * z_[3] + z_[4];
  for (int a = 0; a < 2; ++a) {
    if (d_[a].size() < window_)
      d_[a].push_back(std::abs(d4(a)));
    else
      d_[a][next_] = std::abs(d4(a));
  }
  next_ = (next_ + 1) % window_;
  // Often at first (to be ready soon), then every kEvery.
  if (d_[0].size() >= kMinDifferences &&
      (++added_ % kEvery == 0 || (!ready_ && added_ % kMinDifferences == 0)))
    estimate();
}

void RunningNoise::estimate() {
  for (int a = 0; a < 2; ++a) {
    std::vector<double> v = d_[a];
    const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    sigma_(a) = 1.4826 * *mid / std::sqrt(70.0);
  }
  ready_ = true;
}

}  // namespace tsp
