#pragma once
// The measurements' own noise estimated from the measurements: for a whole
// log (what tsp-filter uses as R by default, `--sigma auto`), and causally
// (RunningNoise, what the predictors' record of errors uses).
//
// Whole log: fourth divided differences of five consecutive positions on
// their own times (so that an irregular logger's steps do not leave its
// motion in them), each scaled to unit variance under white noise; then a
// robust covariance of those (medians of absolute values, 1.4826 each,
// then once reweighted: the RMS of those within 3 sigma, cut-corrected).
//
//   const NoiseEstimate n = estimate_noise(log);
//   if (n.ok) settings.R = n.R;             // else: too few runs of five fixes
//
// RunningNoise, causally:
// fourth differences of consecutive positions cancel any cubic motion, so
// slow motion drops out, and of white noise of deviation sigma they have
// variance 70 sigma^2. Robust: sigma = 1.4826 median |d4| / sqrt(70) over
// the last `window` differences, so a few jumps (outliers) do not count.
//
//   RunningNoise noise;
//   noise.add(t, z);                       // each measurement, in time order
//   if (noise.ready()) R = noise.covariance();

#include <cstddef>
#include <vector>

#include "core/measurement.hpp"
#include "core/types.hpp"

namespace tsp {

/// What a log's positions say of their own noise.
struct NoiseEstimate {
  bool ok = false;              ///< enough differences (kMinNoiseDifferences)
  Mat2 R = Mat2::Zero();        ///< [m^2], east-north
  Vec2 sigma = Vec2::Zero();    ///< per axis [m]
  std::size_t differences = 0;  ///< fourth differences it rests on
};
/// Fewer than this and estimate_noise() says it cannot tell.
inline constexpr std::size_t kMinNoiseDifferences = 32;

/// The white noise on the log's positions, from every run of five rows with
/// positions and no gap among them (no step over 3x the median interval);
/// robust to a few outliers (each spoils the five differences it is in).
/// Never below 0.1 mm. Motion that is cubic over four steps cancels exactly; what is left of a
/// manoeuvre is a fourth derivative times dt^4 (a 10 m/s turn of 3 m radius
/// at 10 Hz: 0.04 m against 2.5 m of 0.3 m noise).
NoiseEstimate estimate_noise(const PositionLog& log);

class RunningNoise {
 public:
  explicit RunningNoise(std::size_t window = 2048) : window_(window) {}
  /// The next measurement; a gap longer than twice the last interval starts
  /// a new run of consecutive positions.
  void add(double t, const Vec2& z);
  /// Enough differences for an estimate (32).
  bool ready() const { return ready_; }
  /// Per axis [m].
  Vec2 sigma() const { return sigma_; }
  Mat2 covariance() const { return sigma_.cwiseAbs2().asDiagonal(); }

 private:
  void estimate();
  std::size_t window_;
  Vec2 z_[5];
  double t_last_ = 0, dt_last_ = 0;
  std::size_t run_ = 0;
  std::vector<double> d_[2];
  std::size_t next_ = 0, added_ = 0;
  Vec2 sigma_ = Vec2::Zero();
  bool ready_ = false;
};

}  // namespace tsp
