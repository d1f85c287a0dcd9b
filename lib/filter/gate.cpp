#include "filter/gate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace tsp {

double chi_square_2_quantile(double p) {
  return -2 * std::log1p(-p);  // P(X <= x) = 1 - exp(-x/2)
}

GateSettings GateSettings::off() {
  GateSettings s;
  s.probability = 0;
  s.nis = 0;
  s.max_speed = 0;
  s.fence.on = false;
  return s;
}

double GateSettings::threshold() const {
  if (nis > 0) return nis;
  return probability > 0 ? chi_square_2_quantile(probability) : 0.0;
}

void GateSettings::validate() const {
  if (!(probability >= 0 && probability < 1))
    throw ConfigError("gate-probability must be in [0, 1) (0: no NIS gate)");
  if (!(nis >= 0) || !std::isfinite(nis)) throw ConfigError("gate must be >= 0 (0: no gate)");
  if (window < 0) throw ConfigError("gate-window must be >= 0 (0: the threshold is not widened)");
  if (!(max_speed >= 0) || !std::isfinite(max_speed))
    throw ConfigError("max-speed must be a finite number of m/s >= 0 (0: no speed gate)");
  if (fence.on && !(fence.min.allFinite() && fence.max.allFinite() &&
                    fence.min.x() < fence.max.x() && fence.min.y() < fence.max.y()))
    throw ConfigError(
        "geofence: expected e_min,n_min,e_max,n_max with e_min < e_max and n_min < n_max");
}

RunningMedian::RunningMedian(std::size_t capacity) {
  ring_.reserve(capacity);
  sorted_.reserve(capacity);
}

namespace {
// Elements of a[0, n) below v. A count, not a binary search, of floats:
// the compiler makes it four compares and adds an instruction, without
// branches (a search's branches went wrong half the time on NIS values, and
// on doubles the count stayed one element at a time).
int below(const float* a, int n, float v) {
  int k = 0;
  for (int i = 0; i < n; ++i)
    k += a[i] < v;
  return k;
}
}  // namespace

void RunningMedian::push(double value) {
  const std::size_t capacity = ring_.capacity();
  if (capacity == 0) return;
  const float v = static_cast<float>(value);
  const int n = static_cast<int>(sorted_.size());
  if (sorted_.size() < capacity) {
    ring_.push_back(v);
    sorted_.push_back(v);
    float* a = sorted_.data();
    const int k = below(a, n, v);
    std::copy_backward(a + k, a + n, a + n + 1);
    a[k] = v;
  } else {
    // The oldest value leaves (the first of its equal copies: the same
    // number), and v takes its place; only the values between them move.
    float* a = sorted_.data();
    const float gone = ring_[next_];
    ring_[next_] = v;
    const int i = below(a, n, gone), k = below(a, n, v);
    if (k > i) {
      std::copy(a + i + 1, a + k, a + i);
      a[k - 1] = v;
    } else {
      std::copy_backward(a + k, a + i, a + i + 1);
      a[k] = v;
    }
  }
  next_ = next_ + 1 == capacity ? 0 : next_ + 1;
}

double RunningMedian::median() const {
  const std::size_t n = sorted_.size();
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  return n % 2 ? double(sorted_[n / 2]) : 0.5 * (double(sorted_[n / 2 - 1]) + sorted_[n / 2]);
}

Gate::Gate(const GateSettings& s)
    : base_(s.threshold()),
      max_speed_(s.max_speed),
      fence_(s.fence),
      widens_(s.widens()),
      recent_(widens_ ? static_cast<std::size_t>(s.window) : 0),
      threshold_(base_) {}

bool Gate::too_fast(const Vec2& z, const Mat2& R, double t) const {
  if (!(max_speed_ > 0) || !has_fix_) return false;
  const double reach = max_speed_ * (t - t_fix_);
  const double distance = (z - x_fix_).norm();
  if (distance <= reach) return false;
  // The larger eigenvalue of the symmetric 2x2 R + P_a, in closed form.
  const Mat2 C = R + P_fix_;
  const double mean = 0.5 * (C(0, 0) + C(1, 1)), half = 0.5 * (C(0, 0) - C(1, 1));
  const double lambda_max = mean + std::hypot(half, 0.5 * (C(0, 1) + C(1, 0)));
  const double gamma = threshold_ > 0 ? threshold_ : chi_square_2_quantile(0.999);
  const double excess = distance - reach;
  return excess * excess > gamma * lambda_max;
}

void Gate::observe(double nis, bool rejected) {
  if (!widens_ || !std::isfinite(nis)) return;
  recent_.push(nis);
  scale_ = std::max(1.0, recent_.median() / kChiSquare2Median);
  run_ = rejected ? run_ + 1 : 0;
  threshold_ = base_ * scale_ * (1 + run_);
}

void Gate::accepted(double t, const Vec2& x, const Mat2& P) {
  if (run_ > 0) {  // a restart takes a fix without its NIS
    run_ = 0;
    threshold_ = base_ * scale_;
  }
  has_fix_ = true;
  t_fix_ = t;
  x_fix_ = x;
  P_fix_ = P;
}

}  // namespace tsp
