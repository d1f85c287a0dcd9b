#pragma once
// The process noise matched to the log by its own innovations
// (`--q auto`, process-noise = "auto", the default).
//
// On real flights no one Q suits every log: the racing laps (10 m/s) filter
// best at q = 1 m^2/s, EuRoC's slow room flight at 0.1, a simulated circle
// seen through 0.8 m of noise at 3 (README, "Process noise from the log").
// At each log's best q the filter's innovations are what the filter says
// they are: their NIS is chi-square with 2 degrees of freedom. That is
// covariance matching (Mehra 1972; Mohamed & Schwarz 1999) with one scalar,
// made robust to outliers by matching the median rather than the mean:
// q is the root of median(NIS(q)) = 2 ln 2, the chi-square(2) median.
// The median NIS falls as q grows (S = P + R grows with q), so the root is
// bracketed in log q and found by the Illinois method in a few filter passes.
//
//   const ProcessNoiseMatch m = match_process_noise(log, rs);  // rs: resolved, R set
//   if (m.ok) settings.Q = Mat2::Identity() * m.q;             // circle; bank: q_accel
//
// What it scales: the circle model's Q = q I [m^2/s]; the model bank's
// acceleration PSD q-accel [m^2/s^3] (q-turn stays as given).

#include <cstddef>

#include "filter/gate.hpp"

namespace tsp {

struct FilterSettings;
struct PositionLog;
struct ResolvedSettings;  // track_point.hpp, which holds a ProcessNoiseMatch

/// What the log's innovations say of the process noise.
struct ProcessNoiseMatch {
  bool ok = false;              ///< enough innovations (kMinMatchInnovations)
  double q = 0;                 ///< the matched value: Q = q I, or q-accel for the model bank
  double median_nis = 0;        ///< at q (2 ln 2 = 1.386 when matched)
  std::size_t innovations = 0;  ///< the NIS values the median is over
  int passes = 0;               ///< filter passes the search took
  /// -1: no q as low as kMinMatchedQ is small enough (the model alone
  /// explains the motion); +1: none as high as kMaxMatchedQ is large enough
  /// (R too small for these positions); 0: matched.
  int at_bound = 0;
};

/// Fewer updates than this and match_process_noise() says it cannot tell.
inline constexpr std::size_t kMinMatchInnovations = 32;
/// The search range of q, in the unit of what it scales.
inline constexpr double kMinMatchedQ = 1e-4, kMaxMatchedQ = 1e4;
/// Logs longer than this are matched on kMatchBlocks evenly spaced blocks of
/// their rows (kMatchRows in all): the median is settled long before, and a
/// pass then costs the same on any log.
inline constexpr std::size_t kMatchRows = 40000, kMatchBlocks = 8;

/// The q at which the filter `rs` describes (its model, fit, R and gates;
/// its Q or q-accel replaced) has median NIS 2 ln 2 on `log`, over the
/// updated and the gated rows. The gates stay on: an outlier let into the
/// circle's motion fit spoils the next second of inputs, and the match then
/// paid for it with q (1% of 20 m outliers on the eight: q 2.45 instead of
/// 0.24); the NIS gate widens by the NIS's own scale (gate.hpp), so a q far
/// too small in the search does not make it reject the fixes.
ProcessNoiseMatch match_process_noise(const PositionLog& log, const ResolvedSettings& rs);

/// `s` with the matched value in place: Q = q I for the circle model,
/// q-accel for the model bank.
void apply_process_noise(FilterSettings& s, double q);

}  // namespace tsp
