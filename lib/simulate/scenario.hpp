#pragma once
// Synthetic position logs with truth, for demos and tests (tsp-simulate).

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/measurement.hpp"

namespace tsp::sim {

/// The path the target flies, at constant speed along it.
enum class Shape {
  Gerono,                ///< figure of eight x = a cos u, y = a sin u cos u
  Bernoulli,             ///< figure of eight x = a cos u / (1 + sin^2 u), y = x sin u
  Circle,                ///< radius a
  StraightTurnStraight,  ///< a straight leg, a turn of radius a, a straight leg
};

struct Scenario {
  Shape shape = Shape::Gerono;
  double speed = 4.5;  ///< along the path [m/s], the mean with a wobble
  /// The speed swings by this fraction, v (1 + w sin(2 pi t / period)), so
  /// that laps take longer and shorter in turn (0: constant speed).
  double speed_wobble = 0.0;
  double wobble_period = 60.0;  ///< [s]
  double size = 20.0;           ///< a: lemniscate half-width, circle or turn radius [m]
  double leg = 40.0;            ///< straight-turn-straight: length of each straight leg [m]
  double turn_deg = 180.0;      ///< straight-turn-straight: angle turned [deg]
  bool clockwise = false;       ///< fly the path the other way round
  double rate = 20.0;           ///< sample rate [Hz]
  double duration = 60.0;       ///< [s]
  double sigma = 0.5;           ///< measurement noise, std dev per axis [m]
  double jitter = 0.0;          ///< timestamp jitter, std dev [s] (order kept, no repeats)
  double dropout = 0.0;         ///< probability that one sample is missing
  double burst_rate = 0.0;      ///< bursts of consecutive missing samples per second
  double burst_length = 1.0;    ///< length of each burst [s]
  double outliers = 0.0;        ///< probability that a sample is an outlier
  double outlier_sigma = 10.0;  ///< std dev per axis of an outlier's error [m]
  std::uint64_t seed = 1;
  bool omit_missing = false;  ///< drop missing samples instead of writing gap rows
  bool write_sigma = false;   ///< write a per-row sigma column
};

/// One sample of a simulated log.
struct Sample {
  double t = 0.0;
  Vec2 truth = Vec2::Zero();  ///< true position [m]
  Vec2 z = Vec2::Zero();      ///< measured position (only if detected; NaN in a gap)
  bool detected = true;       ///< false: dropped (a gap)
  bool outlier = false;
};

/// Checks a scenario; throws ConfigError naming the setting when it is out of range.
void validate(const Scenario& s);

/// True position after travelling `arc` metres along the path (arc >= 0;
/// closed paths wrap around). Every path starts at its own start point:
/// the lemniscates and the circle at (a, 0) heading north (counter-clockwise),
/// straight-turn-straight at the origin heading east and turning left.
/// `clockwise` mirrors the path in the east axis (y -> -y), which flies it the
/// other way round. Past the end of its second leg, straight-turn-straight
/// continues straight on; a negative arc extends the first leg backwards.
Vec2 path_position(const Scenario& s, double arc);

/// How far along the path the target is at time t [m]: speed * t, or with
/// a wobble its integral, v (t + w T / (2 pi) (1 - cos(2 pi t / T))).
double arc_at(const Scenario& s, double t);

/// Length of one lap of a closed path [m]; for straight-turn-straight, the
/// length of leg + turn + leg.
double path_length(const Scenario& s);

/// True for the paths that wrap around (all but straight-turn-straight).
bool is_closed(Shape shape);

/// The name used on the command line: "gerono", "bernoulli", "circle",
/// "straight-turn-straight".
std::string_view shape_name(Shape shape);

/// The inverse of shape_name; throws ConfigError naming --shape otherwise.
Shape parse_shape(std::string_view name);

/// Reads a --seed value: a decimal unsigned 64-bit integer, nothing else
/// (no sign, no wrap-around); throws ConfigError naming --seed otherwise.
std::uint64_t parse_seed(std::string_view text);

/// Number of samples: one per 1/rate seconds in [0, duration).
std::size_t sample_count(const Scenario& s);

/// All samples of the scenario: same scenario (and seed), same samples, on
/// every platform (own Gaussian from std::mt19937_64, no std distributions).
/// Sample k is taken at t = k/rate + jitter, the jitter clamped to 0.45/rate
/// (and t to >= 0), and its truth is path_position(arc_at(t)). Each effect
/// (jitter, noise, dropouts, bursts, outliers, outlier errors) draws from its
/// own stream, for every sample, so turning one on leaves the others as
/// they were. Bursts start as a Poisson process (burst_rate per second) and
/// miss every sample in [start, start + burst_length). Validates first.
std::vector<Sample> simulate(const Scenario& s);

/// The log as CSV text of the data contract: `t,pe,pn[,sigma],truth_pe,truth_pn`,
/// with comment lines naming the scenario and `command` (how it was made).
std::string to_csv(const Scenario& s, const std::vector<Sample>& samples, std::string_view command);

/// The settings as one line "shape=gerono speed=4.5 ..." (a CSV comment).
std::string describe(const Scenario& s);

/// What a run produced, for the one-line summary of the tool.
struct Summary {
  std::size_t samples = 0;   ///< time steps, detected or not
  std::size_t gaps = 0;      ///< samples missing (dropouts and bursts)
  std::size_t outliers = 0;  ///< detected samples with an outlier's error
};
Summary summarize(const std::vector<Sample>& samples);

}  // namespace tsp::sim
