#include "evaluation/chi_square.hpp"

#include <cassert>
#include <cmath>
#include <limits>

namespace tsp::eval {

namespace {

constexpr int kMaxIterations = 100000;
constexpr double kEps = 1e-16;

// Series gamma(a, x) / Gamma(a) = x^a e^-x / Gamma(a + 1) * sum x^n / ((a+1)...(a+n)).
double gamma_p_series(double a, double x) {
  double term = 1.0 / a, sum = term;
  for (int n = 1; n < kMaxIterations; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::abs(term) < std::abs(sum) * kEps) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

// Q(a, x) = 1 - P(a, x) by the continued fraction (modified Lentz).
double gamma_q_fraction(double a, double x) {
  constexpr double tiny = std::numeric_limits<double>::min() / kEps;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < kMaxIterations; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < kEps) break;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

// Standard normal quantile, Abramowitz & Stegun 26.2.23 (|error| < 4.5e-4):
// only the start of the Newton iteration, so this accuracy is plenty.
double normal_quantile_approx(double p) {
  const double q = p < 0.5 ? p : 1.0 - p;
  const double t = std::sqrt(-2.0 * std::log(q));
  const double z = t - (2.515517 + 0.802853 * t + 0.010328 * t * t) /
                           (1.0 + 1.432788 * t + 0.189269 * t * t + 0.001308 * t * t * t);
  return p < 0.5 ? -z : z;
}

double chi_square_pdf(double x, double dof) {
  if (x <= 0) return 0.0;
  const double k = dof / 2.0;
  return std::exp((k - 1.0) * std::log(x / 2.0) - x / 2.0 - std::lgamma(k)) / 2.0;
}

}  // namespace

double regularized_gamma_p(double a, double x) {
  assert(a > 0 && x >= 0);
  if (x <= 0) return 0.0;
  if (x < a + 1.0) return gamma_p_series(a, x);
  return 1.0 - gamma_q_fraction(a, x);
}

double chi_square_cdf(double x, double dof) {
  return x <= 0 ? 0.0 : regularized_gamma_p(dof / 2.0, x / 2.0);
}

double chi_square_quantile(double p, double dof) {
  assert(p > 0 && p < 1 && dof > 0);
  // Wilson-Hilferty: (X/k)^(1/3) is nearly normal with mean 1 - 2/(9k).
  const double v = 2.0 / (9.0 * dof);
  double x = dof * std::pow(1.0 - v + normal_quantile_approx(p) * std::sqrt(v), 3);
  // Bracket the root: the CDF is increasing, so lo below, hi above.
  double lo = 0.0, hi = std::max(dof, 1.0);
  while (chi_square_cdf(hi, dof) < p)
    hi *= 2.0;
  if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
  for (int i = 0; i < 200; ++i) {
    const double f = chi_square_cdf(x, dof) - p;
    if (f < 0)
      lo = x;
    else
      hi = x;
    const double slope = chi_square_pdf(x, dof);
    double next = slope > 0 ? x - f / slope : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - x) <= 1e-14 * x || hi - lo <= 1e-15 * hi) return next;
    x = next;
  }
  return x;
}

}  // namespace tsp::eval
