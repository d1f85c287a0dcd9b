#pragma once
// Chi-square distribution for the consistency tests (NEES, NIS): the CDF from
// the regularised lower incomplete gamma function, and its quantile.

namespace tsp::eval {

/// Regularised lower incomplete gamma P(a, x) = gamma(a, x) / Gamma(a),
/// a > 0, x >= 0 (series below a + 1, Lentz continued fraction above).
double regularized_gamma_p(double a, double x);

/// P(X <= x) for X ~ chi-square with `dof` degrees of freedom (dof > 0).
double chi_square_cdf(double x, double dof);

/// The x with chi_square_cdf(x, dof) = p, 0 < p < 1: a Wilson-Hilferty start,
/// then Newton steps on the CDF kept inside a bracket (bisection when a step
/// leaves it). Relative accuracy about 1e-12, also for thousands of dof (the
/// interval of a NEES averaged over a long run has 2N of them).
double chi_square_quantile(double p, double dof);

}  // namespace tsp::eval
