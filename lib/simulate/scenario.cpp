#include "simulate/scenario.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <random>

#include "core/error.hpp"
#include "io/csv_writer.hpp"

namespace tsp::sim {

namespace {

constexpr double kPi = 3.14159265358979323846264338327950288;
constexpr double kTwoPi = 2.0 * kPi;
constexpr double kMaxSamples = 1e8;       // ~5 GB of CSV; more is a typo, not a scenario
constexpr double kMaxRate = 10000.0;      // keeps 6-decimal timestamps strictly increasing
constexpr double kMaxJitterSteps = 0.45;  // |jitter| <= 0.45/rate keeps the order

// ---------------------------------------------------------------- numbers

std::string shortest(double v) {
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

// A value that would print as "-0.0000" prints as "0.0000" (CsvWriter keeps
// printf's sign of a negative value rounded to zero).
double no_negative_zero(double v, double half_unit) {
  return std::fabs(v) < half_unit ? 0.0 : v;
}

// ------------------------------------------------------ arc-length tables

// Gauss-Legendre rule on [-1, 1]; nodes by Newton on the Legendre polynomial.
template <int N>
struct GaussLegendre {
  std::array<double, N> x{}, w{};
  GaussLegendre() {
    for (int i = 0; i < N; ++i) {
      double z = std::cos(kPi * (i + 0.75) / (N + 0.5));
      double dp = 1.0;
      for (int iter = 0; iter < 100; ++iter) {
        double p0 = 1.0, p1 = z;
        for (int j = 2; j <= N; ++j) {
          const double p2 = ((2.0 * j - 1.0) * z * p1 - (j - 1.0) * p0) / j;
          p0 = p1;
          p1 = p2;
        }
        dp = N * (z * p1 - p0) / (z * z - 1.0);
        const double step = p1 / dp;
        z -= step;
        if (std::fabs(step) < 1e-16) break;
      }
      x[static_cast<std::size_t>(i)] = z;
      w[static_cast<std::size_t>(i)] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
  }
};

// |dr/du| of the unit-size curves (a = 1).
// Gerono: r = (cos u, sin u cos u), r' = (-sin u, cos 2u).
double gerono_speed(double u) {
  const double s = std::sin(u), c2 = std::cos(2.0 * u);
  return std::sqrt(s * s + c2 * c2);
}
// Bernoulli: r = (cos u, sin u cos u) / (1 + sin^2 u), |r'| = 1 / sqrt(1 + sin^2 u).
double bernoulli_speed(double u) {
  const double s = std::sin(u);
  return 1.0 / std::sqrt(1.0 + s * s);
}

// Arc length s(u) of a closed unit curve over one period u in [0, 2 pi], and
// its inverse u(s): a dense table of s at equally spaced u (Gauss-Legendre per
// interval), inverted by linear interpolation and refined by Newton on
// s(u) - target = 0, so that the truth moves at the set speed to ~1e-15.
class ArcTable {
 public:
  explicit ArcTable(double (*speed)(double)) : speed_(speed), s_(kIntervals + 1) {
    s_[0] = 0.0;
    for (std::size_t i = 0; i < kIntervals; ++i)
      s_[i + 1] = s_[i] + integrate(u_at(i), u_at(i + 1));
  }

  double length() const { return s_.back(); }

  /// The parameter u at arc length s, 0 <= s < length().
  double param_at(double s) const {
    auto it = std::upper_bound(s_.begin(), s_.end(), s);
    std::size_t i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - s_.begin() - 1, 0));
    i = std::min(i, kIntervals - 1);
    const double u0 = u_at(i);
    double u = u0 + (s - s_[i]) / (s_[i + 1] - s_[i]) * (u_at(i + 1) - u0);
    for (int iter = 0; iter < 10; ++iter) {
      const double step = (s_[i] + integrate(u0, u) - s) / speed_(u);
      u -= step;
      if (std::fabs(step) < 1e-15) break;
    }
    return u;
  }

 private:
  static constexpr std::size_t kIntervals = 4096;
  static double u_at(std::size_t i) { return kTwoPi * static_cast<double>(i) / kIntervals; }

  double integrate(double u0, double u1) const {
    static const GaussLegendre<12> gl;
    const double mid = 0.5 * (u0 + u1), half = 0.5 * (u1 - u0);
    double sum = 0.0;
    for (std::size_t k = 0; k < gl.x.size(); ++k)
      sum += gl.w[k] * speed_(mid + half * gl.x[k]);
    return sum * half;
  }

  double (*speed_)(double);
  std::vector<double> s_;
};

const ArcTable& gerono_table() {
  static const ArcTable table(gerono_speed);
  return table;
}
const ArcTable& bernoulli_table() {
  static const ArcTable table(bernoulli_speed);
  return table;
}

// Arc along a closed unit curve, wrapped into one lap [0, length).
double wrap(double s, double length) {
  double m = std::fmod(s, length);
  if (m < 0.0) m += length;
  if (m >= length) m = 0.0;
  return m;
}

// Position of straight-turn-straight before mirroring: leg east from the
// origin, left turn of radius a about (leg, a), second leg on the new heading.
Vec2 straight_turn_straight(const Scenario& s, double arc) {
  const double a = s.size, leg = s.leg, turn = s.turn_deg * kPi / 180.0;
  if (arc < leg) return {arc, 0.0};
  if (arc < leg + a * turn) {
    const double phi = (arc - leg) / a;
    const double h = std::sin(0.5 * phi);
    return {leg + a * std::sin(phi), 2.0 * a * h * h};  // a (1 - cos phi), without cancellation
  }
  const double h = std::sin(0.5 * turn);
  const Vec2 end(leg + a * std::sin(turn), 2.0 * a * h * h);
  return end + (arc - leg - a * turn) * Vec2(std::cos(turn), std::sin(turn));
}

// ------------------------------------------------------------ randomness

// splitmix64 (Steele, Lea, Flood 2014): a fixed mixing from the user's seed
// to one independent mt19937_64 seed per effect.
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// One stream per effect, so that turning one on leaves the others unchanged.
enum class Stream : std::uint64_t { Jitter = 1, Noise, Dropout, Burst, Outlier, OutlierNoise };

std::mt19937_64 make_stream(std::uint64_t seed, Stream id) {
  return std::mt19937_64(splitmix64(splitmix64(seed) + static_cast<std::uint64_t>(id)));
}

// Uniform in [0, 1) from the top 53 bits of one raw output.
double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// Two independent standard normals (Marsaglia polar method).
Vec2 gaussian_pair(std::mt19937_64& rng) {
  for (;;) {
    const double u = 2.0 * uniform01(rng) - 1.0, v = 2.0 * uniform01(rng) - 1.0;
    const double q = u * u + v * v;
    if (q > 0.0 && q < 1.0) {
      const double f = std::sqrt(-2.0 * std::log(q) / q);
      return {u * f, v * f};
    }
  }
}

// Waiting time of a Poisson process with `rate` events per second.
double exponential(std::mt19937_64& rng, double rate) {
  return -std::log1p(-uniform01(rng)) / rate;
}

// ------------------------------------------------------------ validation

void require_finite(const char* flag, double v) {
  if (!std::isfinite(v))
    throw ConfigError(std::string(flag) + " must be a finite number, got " + shortest(v));
}
void require(bool ok, const char* flag, const char* rule, double v) {
  if (!ok) throw ConfigError(std::string(flag) + " must be " + rule + ", got " + shortest(v));
}

}  // namespace

// ---------------------------------------------------------------- shapes

bool is_closed(Shape shape) {
  return shape != Shape::StraightTurnStraight;
}

std::string_view shape_name(Shape shape) {
  switch (shape) {
    case Shape::Gerono:
      return "gerono";
    case Shape::Bernoulli:
      return "bernoulli";
    case Shape::Circle:
      return "circle";
    case Shape::StraightTurnStraight:
      return "straight-turn-straight";
  }
  return "?";
}

Shape parse_shape(std::string_view name) {
  for (Shape shape : {Shape::Gerono, Shape::Bernoulli, Shape::Circle, Shape::StraightTurnStraight})
    if (name == shape_name(shape)) return shape;
  throw ConfigError(
      "--shape must be one of gerono, bernoulli, circle, straight-turn-straight, got " +
      std::string(name));
}

std::uint64_t parse_seed(std::string_view text) {
  std::uint64_t seed = 0;
  const char* end = text.data() + text.size();
  auto res = std::from_chars(text.data(), end, seed);
  if (text.empty() || res.ec != std::errc() || res.ptr != end)
    throw ConfigError("--seed must be an integer in [0, 18446744073709551615], got " +
                      std::string(text));
  return seed;
}

double arc_at(const Scenario& s, double t) {
  if (s.speed_wobble == 0.0) return s.speed * t;

  return s.speed * (t + s.speed_wobble * s.wobble_period / kTwoPi *
                            (1.0 - std::cos(kTwoPi * t / s.wobble_period)));
}

// ------------------------------------------------------------ validation

void validate(const Scenario& s) {
  require_finite("--speed", s.speed);
  require(s.speed >= 0.0, "--speed", ">= 0", s.speed);
  require_finite("--speed-wobble", s.speed_wobble);
  require(s.speed_wobble >= 0.0 && s.speed_wobble < 1.0, "--speed-wobble", "in [0, 1)",
          s.speed_wobble);
  require_finite("--wobble-period", s.wobble_period);
  require(s.wobble_period > 0.0, "--wobble-period", "> 0", s.wobble_period);
  require_finite("--size", s.size);
  require(s.size > 0.0, "--size", "> 0", s.size);
  require_finite("--leg", s.leg);
  require(s.leg >= 0.0, "--leg", ">= 0", s.leg);
  require_finite("--turn-deg", s.turn_deg);
  require(s.turn_deg >= 0.0 && s.turn_deg <= 360.0, "--turn-deg", "in [0, 360]", s.turn_deg);
  require_finite("--rate", s.rate);
  require(s.rate > 0.0, "--rate", "> 0", s.rate);
  require(s.rate <= kMaxRate, "--rate", "<= 10000 (timestamps have 6 decimals)", s.rate);
  require_finite("--duration", s.duration);
  require(s.duration > 0.0, "--duration", "> 0", s.duration);
  require(s.duration * s.rate <= kMaxSamples, "--duration * --rate", "at most 1e8 samples",
          s.duration * s.rate);
  require_finite("--sigma", s.sigma);
  require(s.sigma >= 0.0, "--sigma", ">= 0", s.sigma);
  require_finite("--jitter", s.jitter);
  require(s.jitter >= 0.0, "--jitter", ">= 0", s.jitter);
  require_finite("--dropout", s.dropout);
  require(s.dropout >= 0.0 && s.dropout <= 1.0, "--dropout", "in [0, 1]", s.dropout);
  require_finite("--burst-rate", s.burst_rate);
  require(s.burst_rate >= 0.0, "--burst-rate", ">= 0", s.burst_rate);
  require_finite("--burst-length", s.burst_length);
  require(s.burst_length > 0.0, "--burst-length", "> 0", s.burst_length);
  require(s.burst_rate * s.duration <= kMaxSamples, "--burst-rate * --duration",
          "at most 1e8 bursts", s.burst_rate * s.duration);
  require_finite("--outliers", s.outliers);
  require(s.outliers >= 0.0 && s.outliers <= 1.0, "--outliers", "in [0, 1]", s.outliers);
  require_finite("--outlier-sigma", s.outlier_sigma);
  require(s.outlier_sigma >= 0.0, "--outlier-sigma", ">= 0", s.outlier_sigma);
}

// ---------------------------------------------------------------- path

double path_length(const Scenario& s) {
  switch (s.shape) {
    case Shape::Gerono:
      return s.size * gerono_table().length();
    case Shape::Bernoulli:
      return s.size * bernoulli_table().length();
    case Shape::Circle:
      return kTwoPi * s.size;
    case Shape::StraightTurnStraight:
      return 2.0 * s.leg + s.size * s.turn_deg * kPi / 180.0;
  }
  return 0.0;
}

Vec2 path_position(const Scenario& s, double arc) {
  const double a = s.size;
  Vec2 p;
  switch (s.shape) {
    case Shape::Gerono: {
      const ArcTable& table = gerono_table();
      const double u = table.param_at(wrap(arc / a, table.length()));
      p = a * Vec2(std::cos(u), std::sin(u) * std::cos(u));
      break;
    }
    case Shape::Bernoulli: {
      const ArcTable& table = bernoulli_table();
      const double u = table.param_at(wrap(arc / a, table.length()));
      const double su = std::sin(u), d = 1.0 + su * su;
      p = a * Vec2(std::cos(u) / d, su * std::cos(u) / d);
      break;
    }
    case Shape::Circle: {
      const double phi = wrap(arc / a, kTwoPi);
      p = a * Vec2(std::cos(phi), std::sin(phi));
      break;
    }
    case Shape::StraightTurnStraight:
      p = straight_turn_straight(s, arc);
      break;
  }
  if (s.clockwise) p.y() = -p.y();  // the mirror image flies the other way round
  return p;
}

// ---------------------------------------------------------------- samples

std::size_t sample_count(const Scenario& s) {
  // One sample per 1/rate in [0, duration): 60 s at 20 Hz is 1200 samples,
  // even when duration * rate is off an integer by rounding.
  const double n = s.duration * s.rate;
  const double nearest = std::round(n);
  // Never none: t = 0 is always inside a duration > 0.
  if (std::fabs(n - nearest) <= 1e-9 * std::max(1.0, n))
    return std::max<std::size_t>(1, static_cast<std::size_t>(nearest));
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(n)));
}

std::vector<Sample> simulate(const Scenario& s) {
  validate(s);
  const std::size_t n = sample_count(s);
  std::mt19937_64 jitter_rng = make_stream(s.seed, Stream::Jitter);
  std::mt19937_64 noise_rng = make_stream(s.seed, Stream::Noise);
  std::mt19937_64 dropout_rng = make_stream(s.seed, Stream::Dropout);
  std::mt19937_64 burst_rng = make_stream(s.seed, Stream::Burst);
  std::mt19937_64 outlier_rng = make_stream(s.seed, Stream::Outlier);
  std::mt19937_64 outlier_noise_rng = make_stream(s.seed, Stream::OutlierNoise);

  const double max_jitter = kMaxJitterSteps / s.rate;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const bool bursts = s.burst_rate > 0.0;
  double burst_start = bursts ? exponential(burst_rng, s.burst_rate) : 0.0;

  std::vector<Sample> samples(n);
  for (std::size_t k = 0; k < n; ++k) {
    Sample& x = samples[k];
    // Every stream is drawn for every sample, used or not, so that each
    // effect's draws for sample k do not depend on the other settings.
    const double jitter =
        std::clamp(s.jitter * gaussian_pair(jitter_rng).x(), -max_jitter, max_jitter);
    const Vec2 noise = gaussian_pair(noise_rng);
    const bool dropped = uniform01(dropout_rng) < s.dropout;
    const bool outlier = uniform01(outlier_rng) < s.outliers;
    const Vec2 outlier_noise = gaussian_pair(outlier_noise_rng);

    // Strictly increasing: consecutive times differ by at least 0.1/rate.
    x.t = std::max(0.0, static_cast<double>(k) / s.rate + jitter);
    x.truth = path_position(s, arc_at(s, x.t));

    // The first burst that has not ended by t covers t if it has started.
    bool in_burst = false;
    if (bursts) {
      while (burst_start + s.burst_length <= x.t)
        burst_start += exponential(burst_rng, s.burst_rate);
      in_burst = burst_start <= x.t;
    }

    x.detected = !dropped && !in_burst;
    x.outlier = x.detected && outlier;
    if (!x.detected)
      x.z = Vec2(nan, nan);
    else if (x.outlier)
      x.z = x.truth + s.outlier_sigma * outlier_noise;
    else
      x.z = x.truth + s.sigma * noise;
  }
  return samples;
}

Summary summarize(const std::vector<Sample>& samples) {
  Summary sum;
  sum.samples = samples.size();
  for (const Sample& x : samples) {
    if (!x.detected) ++sum.gaps;
    if (x.outlier) ++sum.outliers;
  }
  return sum;
}

// ---------------------------------------------------------------- output

std::string describe(const Scenario& s) {
  std::string d = "shape=" + std::string(shape_name(s.shape));
  d += " speed=" + shortest(s.speed) + " size=" + shortest(s.size);
  if (s.speed_wobble != 0.0)
    d +=
        " speed_wobble=" + shortest(s.speed_wobble) + " wobble_period=" + shortest(s.wobble_period);
  if (s.shape == Shape::StraightTurnStraight)
    d += " leg=" + shortest(s.leg) + " turn_deg=" + shortest(s.turn_deg);
  d += std::string(" clockwise=") + (s.clockwise ? "true" : "false");
  d += " rate=" + shortest(s.rate) + " duration=" + shortest(s.duration);
  d += " sigma=" + shortest(s.sigma) + " jitter=" + shortest(s.jitter);
  d += " dropout=" + shortest(s.dropout) + " burst_rate=" + shortest(s.burst_rate) +
       " burst_length=" + shortest(s.burst_length);
  d += " outliers=" + shortest(s.outliers) + " outlier_sigma=" + shortest(s.outlier_sigma);
  d += " seed=" + std::to_string(s.seed);
  return d;
}

std::string to_csv(const Scenario& s, const std::vector<Sample>& samples,
                   std::string_view command) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CsvWriter w(512 + samples.size() * (s.write_sigma ? 56 : 48));
  if (!command.empty()) {
    std::string line(command);  // one comment line, whatever the arguments held
    std::replace_if(
        line.begin(), line.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
    w.comment("tsp-simulate: " + line);
  }
  w.comment(describe(s));
  w.comment("units: s, m, local ENU");
  w.header(s.write_sigma ? "t,pe,pn,sigma,truth_pe,truth_pn" : "t,pe,pn,truth_pe,truth_pn");
  const auto position = [&w](double v) { w.fixed(no_negative_zero(v, 0.5e-4), 4); };
  for (const Sample& x : samples) {
    if (!x.detected && s.omit_missing) continue;
    w.fixed(x.t, 6);
    position(x.detected ? x.z.x() : nan);  // empty pe,pn: a gap row
    position(x.detected ? x.z.y() : nan);
    if (s.write_sigma) w.fixed(x.detected ? s.sigma : nan, 4);
    position(x.truth.x());
    position(x.truth.y());
    w.end_row();
  }
  return std::move(w.str());
}

}  // namespace tsp::sim
