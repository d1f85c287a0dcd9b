#include "evaluation/metrics.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "evaluation/chi_square.hpp"

namespace tsp::eval {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void require_values(std::size_t n, const char* what) {
  if (n == 0) throw std::invalid_argument(std::string(what) + ": no values");
}

void require_same_size(std::size_t a, std::size_t b, const char* what) {
  if (a != b) throw std::invalid_argument(std::string(what) + ": inputs differ in length");
}

// Percentile q of `values` as a sort would give it, but by selection (the
// order of `values` is changed): the rank below by nth_element, the one above
// as the least of what lies past it. Linear, where a sort of a million
// errors for each statistic was the larger part of tsp-report's time.
double select_percentile(std::vector<double>& values, double q) {
  const double rank = q / 100.0 * static_cast<double>(values.size() - 1);
  const std::size_t below = static_cast<std::size_t>(std::floor(rank));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  const auto at = values.begin() + static_cast<std::ptrdiff_t>(below);
  std::nth_element(values.begin(), at, values.end());
  const double low = *at;
  const double high = above == below ? low : *std::min_element(at + 1, values.end());
  const double f = rank - static_cast<double>(below);
  return low + f * (high - low);
}

}  // namespace

double percentile(std::vector<double> values, double q) {
  require_values(values.size(), "percentile");
  return select_percentile(values, q);
}

ErrorStats error_stats(const std::vector<double>& magnitudes) {
  require_values(magnitudes.size(), "error_stats");
  ErrorStats s;
  s.count = magnitudes.size();
  double sum = 0, sum_sq = 0;
  for (double v : magnitudes) {
    sum += v;
    sum_sq += v * v;
    s.max = std::max(s.max, v);
  }
  const double n = static_cast<double>(s.count);
  s.mean = sum / n;
  s.rmse = std::sqrt(sum_sq / n);
  // One copy for the three percentiles, each a selection in it.
  std::vector<double> scratch = magnitudes;
  s.median = select_percentile(scratch, 50);
  s.p5 = select_percentile(scratch, 5);
  s.p95 = select_percentile(scratch, 95);
  return s;
}

PositionErrors position_errors(const std::vector<Vec2>& estimate, const std::vector<Vec2>& truth) {
  require_same_size(estimate.size(), truth.size(), "position_errors");
  require_values(estimate.size(), "position_errors");
  std::vector<double> east, north, norm;
  east.reserve(estimate.size());
  north.reserve(estimate.size());
  norm.reserve(estimate.size());
  PositionErrors e;
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    const Vec2 d = estimate[i] - truth[i];
    east.push_back(std::abs(d.x()));
    north.push_back(std::abs(d.y()));
    norm.push_back(d.norm());
    e.bias += d;
  }
  e.bias /= static_cast<double>(estimate.size());
  e.east = error_stats(east);
  e.north = error_stats(north);
  e.norm = error_stats(norm);
  return e;
}

TrackErrors track_errors(const PositionErrors& filtered, const PositionErrors& raw) {
  TrackErrors t{filtered, raw, 0.0};
  t.ratio = raw.norm.rmse > 0 ? filtered.norm.rmse / raw.norm.rmse : kNaN;
  return t;
}

HorizonErrors horizon_errors(double horizon, const std::vector<Vec2>& predicted,
                             const std::vector<Vec2>& truth, const std::vector<Vec2>& direction) {
  require_same_size(predicted.size(), truth.size(), "horizon_errors");
  require_same_size(predicted.size(), direction.size(), "horizon_errors");
  require_values(predicted.size(), "horizon_errors");
  HorizonErrors h;
  h.horizon = horizon;
  std::vector<double> norm, along, cross;
  norm.reserve(predicted.size());
  along.reserve(predicted.size());
  cross.reserve(predicted.size());
  double along_sum = 0;
  for (std::size_t i = 0; i < predicted.size(); ++i) {
    const Vec2 e = predicted[i] - truth[i];
    norm.push_back(e.norm());
    const Vec2& d = direction[i];
    if (d.isZero()) continue;  // a target standing still has no track direction
    const double a = e.dot(d), c = d.x() * e.y() - d.y() * e.x();  // d x e: + to the left
    along.push_back(std::abs(a));
    cross.push_back(std::abs(c));
    along_sum += a;
  }
  h.norm = error_stats(norm);
  if (!along.empty()) {
    h.along = error_stats(along);
    h.cross = error_stats(cross);
    h.along_bias = along_sum / static_cast<double>(along.size());
  }
  return h;
}

double nees(const Vec2& error, const Mat2& P) {
  const Eigen::LLT<Mat2> llt(P);
  if (llt.info() != Eigen::Success || !P.allFinite()) return kNaN;
  return error.dot(llt.solve(error));
}

ChiSquareTest chi_square_test(const std::vector<double>& values, double dof, double confidence) {
  require_values(values.size(), "chi_square_test");
  ChiSquareTest c;
  c.count = values.size();
  c.dof = dof;
  c.confidence = confidence;
  const double tail = (1.0 - confidence) / 2.0;
  c.lower = chi_square_quantile(tail, dof);
  c.upper = chi_square_quantile(1.0 - tail, dof);
  std::size_t inside = 0;
  double sum = 0;
  for (double v : values) {
    sum += v;
    if (v >= c.lower && v <= c.upper) ++inside;
  }
  const double n = static_cast<double>(c.count);
  c.mean = sum / n;
  c.fraction_inside = static_cast<double>(inside) / n;
  c.mean_lower = chi_square_quantile(tail, n * dof) / n;
  c.mean_upper = chi_square_quantile(1.0 - tail, n * dof) / n;
  c.mean_inside = c.mean >= c.mean_lower && c.mean <= c.mean_upper;
  return c;
}

PredictionCoverage prediction_coverage(const std::vector<double>& nees_values, double confidence) {
  require_values(nees_values.size(), "prediction_coverage");
  PredictionCoverage c;
  c.count = nees_values.size();
  c.ellipse = chi_square_quantile(confidence, 2);
  c.inside = static_cast<double>(std::count_if(nees_values.begin(), nees_values.end(),
                                               [&](double v) { return v <= c.ellipse; })) /
             static_cast<double>(c.count);
  c.nees = chi_square_test(nees_values, 2, confidence);
  return c;
}

Autocorrelation autocorrelation(const std::vector<double>& x, std::size_t max_lag) {
  if (x.size() < max_lag + 2)
    throw std::invalid_argument("autocorrelation: fewer values than lags + 2");
  Autocorrelation a;
  a.n = x.size();
  a.band = 2.0 / std::sqrt(static_cast<double>(a.n));
  double mean = 0;
  for (double v : x)
    mean += v;
  mean /= static_cast<double>(a.n);
  double c0 = 0;
  for (double v : x)
    c0 += (v - mean) * (v - mean);
  for (std::size_t k = 1; k <= max_lag; ++k) {
    double ck = 0;
    for (std::size_t t = 0; t + k < a.n; ++t)
      ck += (x[t] - mean) * (x[t + k] - mean);
    // The biased estimator (divide by the lag-0 sum): what the +-2/sqrt(n)
    // band assumes, and never above 1 in magnitude.
    const double rho = c0 > 0 ? ck / c0 : 0.0;
    a.rho.push_back(rho);
    if (std::abs(rho) > a.band) ++a.outside;
  }
  return a;
}

StatusCounts count_statuses(const std::vector<TrackStatus>& status,
                            const std::vector<ResetCause>& reset) {
  require_same_size(status.size(), reset.size(), "count_statuses");
  StatusCounts c;
  c.rows = status.size();
  for (std::size_t i = 0; i < status.size(); ++i) {
    switch (status[i]) {
      case TrackStatus::Updated:
        ++c.updated;
        break;
      case TrackStatus::Predicted:
        ++c.predicted;
        break;
      case TrackStatus::Gated:
        ++c.gated;
        break;
      case TrackStatus::Lost:
        ++c.lost;
        break;
      case TrackStatus::Reset:
        ++c.reset;
        switch (reset[i]) {
          case ResetCause::FirstFix:
            ++c.reset_first_fix;
            break;
          case ResetCause::Gap:
            ++c.reset_gap;
            break;
          case ResetCause::Gated:
            ++c.reset_gated;
            break;
          case ResetCause::Numerical:
            ++c.reset_numerical;
            break;
          case ResetCause::None:
            throw std::invalid_argument("count_statuses: a reset without its cause (row " +
                                        std::to_string(i + 1) + ")");
        }
        break;
    }
  }
  return c;
}

}  // namespace tsp::eval
