#pragma once
// A run's rows checked as they are made: finite, and every covariance
// symmetric positive definite (issue 11, item 6).

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "pipeline/filter_run.hpp"

namespace tsp::testing {

// What is wrong with a covariance, or "" when it is symmetric positive definite.
inline std::string covariance_fault(const Mat2& P) {
  if (!P.allFinite()) return "not finite";
  if (P(0, 1) != P(1, 0)) return "not symmetric";
  if (!(P(0, 0) > 0) || !(P(1, 1) > 0)) return "a variance not positive";
  // det > 0 with the diagonal positive is positive definite; relative to the
  // diagonal, so that a tiny but well-formed P passes.
  if (!(P(0, 0) * P(1, 1) - P(0, 1) * P(1, 0) > 1e-12 * P(0, 0) * P(1, 1)))
    return "not positive definite";
  return "";
}

/// Checks every row as the run makes it; keeps the filtered estimates.
class CheckedRows : public RunRows {
 public:
  void track(const TrackPoint<double>& p) override {
    ++tracks;
    if (p.status == TrackStatus::Lost) return;
    const std::string fault = covariance_fault(p.belief.P);
    if (!p.belief.x.allFinite()) note("track position not finite", p.t);
    if (!fault.empty()) note("track covariance " + fault, p.t);
    if (p.status == TrackStatus::Updated && !std::isfinite(p.nis)) note("NIS not finite", p.t);
    estimates.push_back(p.belief.x);
    times.push_back(p.t);
  }
  void prediction(const Prediction& p) override {
    ++predictions;
    if (!p.x.allFinite()) note("prediction not finite", p.t);
    const std::string fault = covariance_fault(p.P);
    if (!fault.empty()) note("prediction covariance " + fault, p.t);
  }
  std::size_t tracks = 0, predictions = 0;
  std::vector<std::string> faults;  // the first few
  std::vector<Vec2> estimates;
  std::vector<double> times;

 private:
  void note(const std::string& what, double t) {
    if (faults.size() < 5) {
      std::ostringstream os;
      os << what << " at t = " << t;
      faults.push_back(os.str());
    }
  }
};

// Filtered RMSE against truth over rows [from, to).
inline double rmse(const CheckedRows& rows, const PositionLog& log, std::size_t from,
                   std::size_t to) {
  double se = 0;
  std::size_t n = 0;
  for (std::size_t i = 0, j = 0; i < rows.times.size(); ++i) {
    while (j < log.rows.size() && log.rows[j].t < rows.times[i])
      ++j;
    if (j < from || j >= to || j >= log.rows.size()) continue;
    se += (rows.estimates[i] - log.truth[j]).squaredNorm();
    ++n;
  }
  return n ? std::sqrt(se / n) : NAN;
}

}  // namespace tsp::testing
