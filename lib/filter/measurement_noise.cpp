#include "filter/measurement_noise.hpp"

#include <algorithm>
#include <cmath>

namespace tsp {

namespace {
constexpr std::size_t kMinDifferences = 32;
constexpr double kMadToSigma = 1.482602218505602;  // 1 / Phi^-1(3/4)

// E[x^2 | |x| < 3] of a standard normal: 1 - 6 phi(3) / (2 Phi(3) - 1).
constexpr double kTruncated3Variance = 0.9733369246625415;

// sigma of a zero-mean sample: from the median of its absolute values, then
// once reweighted, the root mean square of those within 3 sigma of it
// corrected for the cut (Huber's one-step estimator). The median alone
// moves with contamination: 1% outliers of 20 m spoil 5% of the fourth
// differences and raised it 5-10%, enough that the R they gave the filter
// cost 9% of its RMSE against the run without them; the cut ones cost
// nothing, being far beyond 3 sigma.
double robust_scale(std::vector<double>& v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end(),
                   [](double a, double b) { return std::fabs(a) < std::fabs(b); });
  const double s0 = kMadToSigma * std::fabs(*mid);
  double sum = 0;
  std::size_t n = 0;
  for (double x : v)
    if (std::fabs(x) < 3 * s0) sum += x * x, ++n;
  return n > 0 ? std::sqrt(sum / static_cast<double>(n) / kTruncated3Variance) : s0;
}
constexpr std::size_t kEvery = 512;  // re-estimate after this many new differences
}  // namespace

NoiseEstimate estimate_noise(const PositionLog& log) {
  const std::vector<Measurement>& rows = log.rows;
  // The median interval, for what counts as a gap.
  std::vector<double> steps;
  steps.reserve(rows.size());
  for (std::size_t i = 1; i < rows.size(); ++i)
    steps.push_back(rows[i].t - rows[i - 1].t);
  NoiseEstimate out;
  if (steps.empty()) return out;
  const auto mid = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
  std::nth_element(steps.begin(), mid, steps.end());
  const double median_dt = *mid, max_step = 3 * median_dt;

  // Per window of five, the divided difference sum_i w_i z_i with
  // w_i = 1 / prod_{j != i} (t_i - t_j): zero on any cubic, whatever the
  // spacing; divided by sqrt(sum w_i^2) it has the noise's variance.
  std::vector<double> de, dn, plus, minus;
  for (std::size_t k = 0; k + 4 < rows.size(); ++k) {
    bool usable = true;
    for (std::size_t i = k; i <= k + 4 && usable; ++i)
      usable = rows[i].has_position && (i == k || rows[i].t - rows[i - 1].t <= max_step);
    if (!usable) continue;
    double w[5], norm2 = 0;
    for (std::size_t i = 0; i < 5; ++i) {
      // Times in median steps from the middle row: well scaled at any rate.
      double prod = 1;
      for (std::size_t j = 0; j < 5; ++j)
        if (j != i) prod *= (rows[k + i].t - rows[k + j].t) / median_dt;
      w[i] = 1 / prod;
      norm2 += w[i] * w[i];
    }
    Vec2 d = Vec2::Zero();
    for (std::size_t i = 0; i < 5; ++i)
      d += w[i] * rows[k + i].z;
    d /= std::sqrt(norm2);
    if (!d.allFinite()) continue;
    de.push_back(d.x());
    dn.push_back(d.y());
    // Along the diagonals, for the covariance: var(e + n) - var(e - n) = 4 cov.
    plus.push_back((d.x() + d.y()) / std::sqrt(2.0));
    minus.push_back((d.x() - d.y()) / std::sqrt(2.0));
  }
  out.differences = de.size();
  if (out.differences < kMinNoiseDifferences) return out;
  // Never zero (a noiseless log, or positions rounded to the millimetre):
  // a tenth of a millimetre, below any logger's resolution.
  constexpr double kFloor = 1e-4;
  const double se = std::max(robust_scale(de), kFloor), sn = std::max(robust_scale(dn), kFloor);
  const double sp = robust_scale(plus), sm = robust_scale(minus);
  // Kept a covariance: the correlation within +-0.95.
  const double bound = 0.95 * se * sn;
  const double cov = std::clamp(0.5 * (sp * sp - sm * sm), -bound, bound);
  out.sigma = Vec2(se, sn);
  out.R << se * se, cov, cov, sn * sn;
  out.ok = true;
  return out;
}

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
