#pragma once
// The metrics of a run, each a pure function returning a result struct:
// position errors against truth, prediction errors per horizon, the
// chi-square consistency tests (NEES, NIS) and the coverage of predicted
// covariances, innovation whiteness, and the counts of what the filter did
// on each row.
//
//   const Association a = associate(track_times, truth);
//   const PositionErrors e = position_errors(estimates_at(a), a.truth);
//   // e.norm.rmse is the 2-D RMSE [m]; e.east.p95 the 95th percentile of |error east|.
//
// Functions that summarise values throw std::invalid_argument on an empty
// input: an empty match is an error to report, never a table of NaN.

#include <cstddef>
#include <string_view>
#include <vector>

#include "core/types.hpp"
#include "filter/track_status.hpp"

namespace tsp::eval {

/// Summary of non-negative error magnitudes [m].
struct ErrorStats {
  std::size_t count = 0;
  double rmse = 0, mean = 0, median = 0, p5 = 0, p95 = 0, max = 0;
};

/// Percentile q in [0, 100] of `values` by linear interpolation between
/// closest ranks (numpy's default); throws std::invalid_argument when empty.
double percentile(std::vector<double> values, double q);

/// RMSE, mean, median, p5, p95 and max of `magnitudes` (all >= 0).
ErrorStats error_stats(const std::vector<double>& magnitudes);

/// 2-D position error, estimate - truth: per axis (of |error|) and of its norm.
struct PositionErrors {
  ErrorStats east, north, norm;
  Vec2 bias = Vec2::Zero();  ///< mean signed error per axis [m]
};
PositionErrors position_errors(const std::vector<Vec2>& estimate, const std::vector<Vec2>& truth);

/// The filtered track against truth, the raw measurements the same way, and
/// how much the filter helps: filtered / raw 2-D RMSE (below 1 is better).
struct TrackErrors {
  PositionErrors filtered, raw;
  double ratio = 0;
};
TrackErrors track_errors(const PositionErrors& filtered, const PositionErrors& raw);

/// Errors of the predictions made `horizon` seconds ahead, against truth at
/// the predicted time. Along-track is the error along the truth's direction
/// of travel there (+ ahead of the target), cross-track the error to its
/// left (+) or right (-); both only where the truth moves.
struct HorizonErrors {
  double horizon = 0;       ///< [s]
  ErrorStats norm;          ///< of the 2-D error; norm.count = predictions scored
  ErrorStats along, cross;  ///< of |along-track|, |cross-track| error
  double along_bias = 0;    ///< mean signed along-track error (- lags behind) [m]
};
HorizonErrors horizon_errors(double horizon, const std::vector<Vec2>& predicted,
                             const std::vector<Vec2>& truth, const std::vector<Vec2>& direction);

/// Normalised estimation error squared e^T P^-1 e (2 dof when the filter is
/// consistent); NaN when P is not positive definite.
double nees(const Vec2& error, const Mat2& P);

/// Chi-square test of a consistency statistic (NEES or NIS), two-sided at
/// `confidence`. Per step: the fraction of values inside the interval of
/// chi2(dof). Over the run: the mean of N values times N is chi2(N dof), so
/// the mean should lie inside [chi2inv(lo, N dof), chi2inv(hi, N dof)] / N.
struct ChiSquareTest {
  std::size_t count = 0;
  double dof = 2, confidence = 0.95;
  double mean = 0;
  double lower = 0, upper = 0;            ///< per-step interval
  double fraction_inside = 0;             ///< of values inside [lower, upper]
  double mean_lower = 0, mean_upper = 0;  ///< interval for the run's mean
  bool mean_inside = false;
};
ChiSquareTest chi_square_test(const std::vector<double>& values, double dof = 2,
                              double confidence = 0.95);

/// How well predicted covariances describe the prediction errors, from the
/// NEES e^T P^-1 e of each prediction against truth (2 dof): the fraction
/// of truths inside the prediction's `confidence` ellipse (NEES <=
/// chi2inv(confidence, 2); 5.991 at 95%), which should be about
/// `confidence`, and the mean NEES with its two-sided interval for the mean
/// of `count` values (chi_square_test's mean_lower, mean_upper).
struct PredictionCoverage {
  std::size_t count = 0;  ///< predictions scored
  double ellipse = 0;     ///< chi2inv(confidence, 2)
  double inside = 0;      ///< fraction of NEES <= ellipse
  ChiSquareTest nees;     ///< the mean and its interval
};
PredictionCoverage prediction_coverage(const std::vector<double>& nees_values,
                                       double confidence = 0.95);

/// Sample autocorrelation of a sequence at lags 1..max_lag, against the
/// band +-2/sqrt(n) inside which about 95% of lags of white noise fall.
struct Autocorrelation {
  std::size_t n = 0;
  double band = 0;
  std::vector<double> rho;  ///< rho[k-1] at lag k
  std::size_t outside = 0;  ///< lags with |rho| > band
};
Autocorrelation autocorrelation(const std::vector<double>& x, std::size_t max_lag = 10);

/// What the filter did per row (track.csv's status and reset columns).
struct StatusCounts {
  std::size_t rows = 0, updated = 0, predicted = 0, gated = 0, reset = 0, lost = 0;
  std::size_t reset_first_fix = 0, reset_gap = 0, reset_gated = 0, reset_numerical = 0;
};
/// Counts `status` values and, for resets, `reset` causes; same length.
/// Throws std::invalid_argument on a reset without its cause.
StatusCounts count_statuses(const std::vector<TrackStatus>& status,
                            const std::vector<ResetCause>& reset);

}  // namespace tsp::eval
