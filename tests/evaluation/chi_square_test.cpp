// Chi-square quantiles against published table values and closed forms.
#include "evaluation/chi_square.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tsp::eval {
namespace {

struct TableValue {
  double dof, p, x;
};

// Published quantiles (e.g. NIST/SEMATECH e-Handbook table 1.3.6.7.4, R qchisq).
TEST(ChiSquare, QuantilesMatchTableValues) {
  const TableValue table[] = {
      {1, 0.95, 3.841459},    {2, 0.025, 0.050636},   {2, 0.975, 7.377759},
      {3, 0.5, 2.365974},     {10, 0.05, 3.940299},   {10, 0.95, 18.307038},
      {100, 0.025, 74.22193}, {100, 0.975, 129.5612}, {200, 0.025, 162.7280},
      {200, 0.975, 241.0579},
  };
  for (const TableValue& v : table)
    EXPECT_NEAR(chi_square_quantile(v.p, v.dof), v.x, 2e-6 * std::max(1.0, v.x))
        << "dof " << v.dof << " p " << v.p;
}

// With 2 dof the CDF is 1 - exp(-x/2), so the quantile is -2 ln(1 - p).
TEST(ChiSquare, TwoDofHasAClosedForm) {
  for (double p : {1e-6, 0.001, 0.025, 0.3, 0.5, 0.9, 0.975, 0.999999}) {
    EXPECT_NEAR(chi_square_quantile(p, 2), -2 * std::log1p(-p), 1e-10 * (1 - 2 * std::log1p(-p)));
    EXPECT_NEAR(chi_square_cdf(-2 * std::log1p(-p), 2), p, 1e-13);
  }
}

// With 1 dof, X = Z^2: P(X <= x) = erf(sqrt(x / 2)).
TEST(ChiSquare, OneDofIsASquaredNormal) {
  for (double x : {0.01, 0.5, 1.0, 3.841459, 10.0})
    EXPECT_NEAR(chi_square_cdf(x, 1), std::erf(std::sqrt(x / 2)), 1e-13);
}

// The run-averaged NEES of a long run needs thousands of dof.
TEST(ChiSquare, QuantileInvertsTheCdfUpToThousandsOfDof) {
  for (double dof : {1.0, 2.0, 7.0, 40.0, 400.0, 2400.0, 20000.0})
    for (double p : {0.001, 0.025, 0.5, 0.975, 0.999}) {
      const double x = chi_square_quantile(p, dof);
      EXPECT_NEAR(chi_square_cdf(x, dof), p, 1e-10) << "dof " << dof << " p " << p;
    }
}

TEST(ChiSquare, RegularizedGammaOfOneIsTheExponentialCdf) {
  for (double x : {0.0, 0.1, 1.0, 5.0, 30.0})
    EXPECT_NEAR(regularized_gamma_p(1.0, x), 1 - std::exp(-x), 1e-14);
}

}  // namespace
}  // namespace tsp::eval
