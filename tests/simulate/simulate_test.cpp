// Tests of lib/simulate. Each expectation is computed here independently of
// the library (curve equations, other quadratures, counts). The tool itself
// is tested end to end in tests/apps/tsp_simulate_test.cpp.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/position_log_reader.hpp"
#include "simulate/scenario.hpp"

using tsp::Vec2;
using tsp::sim::Sample;
using tsp::sim::Scenario;
using tsp::sim::Shape;

namespace {

constexpr double kPi = 3.14159265358979323846;
// The lemniscate constant: the Bernoulli lemniscate of half-width a is 2*varpi*a long.
constexpr double kVarpi = 2.62205755429211981046483958989111941;

const std::vector<Shape> kShapes = {Shape::Gerono, Shape::Bernoulli, Shape::Circle,
                                    Shape::StraightTurnStraight};

Scenario scenario(Shape shape) {
  Scenario s;
  s.shape = shape;
  return s;
}

// Trapezoid rule over one period: exponentially accurate for a smooth
// periodic integrand, and a different method from the library's table.
double periodic_length(const std::function<double(double)>& speed, int n = 20000) {
  double sum = 0.0;
  for (int i = 0; i < n; ++i)
    sum += speed(2.0 * kPi * i / n);
  return sum * 2.0 * kPi / n;
}

double gerono_length(double a) {
  return periodic_length([a](double u) { return a * std::hypot(std::sin(u), std::cos(2.0 * u)); });
}

// Curve residuals, scaled to be dimensionless.
double gerono_residual(const Vec2& p, double a) {  // x^4 = a^2 (x^2 - y^2)
  const double x = p.x(), y = p.y();
  return (std::pow(x, 4) - a * a * (x * x - y * y)) / std::pow(a, 4);
}
double bernoulli_residual(const Vec2& p, double a) {  // (x^2 + y^2)^2 = a^2 (x^2 - y^2)
  const double x = p.x(), y = p.y();
  return (std::pow(x * x + y * y, 2) - a * a * (x * x - y * y)) / std::pow(a, 4);
}

struct Stats {
  double mean = 0.0, std = 0.0;
};
Stats stats(const std::vector<double>& v) {
  Stats st;
  for (double x : v)
    st.mean += x;
  st.mean /= static_cast<double>(v.size());
  for (double x : v)
    st.std += (x - st.mean) * (x - st.mean);
  st.std = std::sqrt(st.std / static_cast<double>(v.size() - 1));
  return st;
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(text);
  while (std::getline(in, field, sep))
    out.push_back(field);
  if (!text.empty() && text.back() == sep) out.emplace_back();
  return out;
}

// ---------------------------------------------------------------- speed

TEST(Path, MovesAtTheSetSpeedEverywhere) {
  for (Shape shape : kShapes) {
    for (bool clockwise : {false, true}) {
      Scenario s = scenario(shape);
      s.clockwise = clockwise;
      s.speed = 4.5;
      s.turn_deg = 135.0;
      const double h = 1e-4;  // chord vs arc differs by (kappa*v*h)^2/24 < 1e-11
      for (int i = 0; i < 4000; ++i) {
        const double t = 0.0173 * i;  // well past one lap of every closed path
        const Vec2 p0 = tsp::sim::path_position(s, s.speed * t);
        const Vec2 p1 = tsp::sim::path_position(s, s.speed * (t + h));
        const double v = (p1 - p0).norm() / h;
        ASSERT_NEAR(v / s.speed, 1.0, 1e-6)
            << tsp::sim::shape_name(shape) << " clockwise=" << clockwise << " t=" << t;
      }
    }
  }
}

TEST(Path, SampledTruthMovesAtTheSetSpeed) {
  for (Shape shape : kShapes) {
    Scenario s = scenario(shape);
    s.rate = 1000.0;
    s.duration = 40.0;
    s.jitter = 0.0;
    s.speed = 7.0;
    const std::vector<Sample> x = tsp::sim::simulate(s);
    ASSERT_EQ(x.size(), 40000u);
    for (std::size_t k = 1; k < x.size(); ++k) {
      const double v = (x[k].truth - x[k - 1].truth).norm() / (x[k].t - x[k - 1].t);
      ASSERT_NEAR(v / s.speed, 1.0, 1e-6) << tsp::sim::shape_name(shape) << " k=" << k;
    }
  }
}

TEST(Path, TruthIsEvaluatedAtTheJitteredTime) {
  Scenario s = scenario(Shape::Bernoulli);
  s.jitter = 0.01;
  for (const Sample& x : tsp::sim::simulate(s)) {
    const Vec2 expected = tsp::sim::path_position(s, s.speed * x.t);
    ASSERT_EQ(x.truth, expected) << x.t;
  }
}

// ---------------------------------------------------------------- shape

TEST(Path, GeronoPointsLieOnTheCurve) {
  for (bool clockwise : {false, true}) {
    Scenario s = scenario(Shape::Gerono);
    s.size = 20.0;
    s.clockwise = clockwise;
    for (int i = 0; i < 5000; ++i) {
      const Vec2 p = tsp::sim::path_position(s, 0.037 * i);
      ASSERT_NEAR(gerono_residual(p, s.size), 0.0, 1e-12) << i;
      ASSERT_LE(std::abs(p.x()), s.size + 1e-12);
    }
  }
}

TEST(Path, BernoulliPointsLieOnTheCurve) {
  for (bool clockwise : {false, true}) {
    Scenario s = scenario(Shape::Bernoulli);
    s.size = 35.0;
    s.clockwise = clockwise;
    for (int i = 0; i < 5000; ++i) {
      const Vec2 p = tsp::sim::path_position(s, 0.041 * i);
      ASSERT_NEAR(bernoulli_residual(p, s.size), 0.0, 1e-12) << i;
    }
  }
}

TEST(Path, CirclePointsLieOnTheCircleCounterClockwise) {
  Scenario s = scenario(Shape::Circle);
  s.size = 12.0;
  for (int i = 0; i < 2000; ++i) {
    const double arc = 0.05 * i;
    const Vec2 p = tsp::sim::path_position(s, arc);
    ASSERT_NEAR(p.norm(), s.size, 1e-12);
    ASSERT_NEAR(std::atan2(p.y(), p.x()), std::remainder(arc / s.size, 2.0 * kPi), 1e-12);
  }
  EXPECT_NEAR((tsp::sim::path_position(s, 0.0) - Vec2(12.0, 0.0)).norm(), 0.0, 1e-12);
  s.clockwise = true;  // a quarter lap clockwise from (a, 0) is (0, -a)
  EXPECT_NEAR((tsp::sim::path_position(s, 0.5 * kPi * 12.0) - Vec2(0.0, -12.0)).norm(), 0.0, 1e-12);
}

TEST(Path, StraightTurnStraightPiecesLieOnTheirLinesAndArc) {
  for (double turn_deg : {30.0, 90.0, 180.0, 270.0}) {
    for (bool clockwise : {false, true}) {
      Scenario s = scenario(Shape::StraightTurnStraight);
      s.size = 15.0;
      s.leg = 40.0;
      s.turn_deg = turn_deg;
      s.clockwise = clockwise;
      const double turn = turn_deg * kPi / 180.0, a = s.size, side = clockwise ? -1.0 : 1.0;
      const double arc_end = s.leg + a * turn;
      const Vec2 centre(s.leg, side * a);
      const Vec2 end(s.leg + a * std::sin(turn), side * a * (1.0 - std::cos(turn)));
      const Vec2 heading(std::cos(turn), side * std::sin(turn));
      EXPECT_NEAR(tsp::sim::path_length(s), 2.0 * s.leg + a * turn, 1e-12);
      for (int i = 0; i <= 3000; ++i) {
        const double arc = 0.05 * i;
        const Vec2 p = tsp::sim::path_position(s, arc);
        if (arc <= s.leg) {  // first leg: east along y = 0 from the origin
          ASSERT_NEAR((p - Vec2(arc, 0.0)).norm(), 0.0, 1e-12) << arc;
        } else if (arc <= arc_end) {  // the turn: on the circle about (leg, +-a)
          ASSERT_NEAR((p - centre).norm(), a, 1e-9) << arc;
        } else {  // second leg, and straight on past its end
          const Vec2 d = p - end;
          ASSERT_NEAR(d.x() * heading.y() - d.y() * heading.x(), 0.0, 1e-9) << arc;
          ASSERT_NEAR(d.dot(heading), arc - arc_end, 1e-9) << arc;
        }
      }
    }
  }
}

// ---------------------------------------------------------------- period

TEST(Path, GeronoLapLengthMatchesAnIndependentQuadrature) {
  Scenario s = scenario(Shape::Gerono);
  s.size = 20.0;
  const double lap = gerono_length(s.size);
  EXPECT_NEAR(tsp::sim::path_length(s) / lap, 1.0, 1e-12);
  // By symmetry: u = pi/2 (centre) after a quarter, u = pi (far end) after half.
  const auto at = [&](double arc) { return tsp::sim::path_position(s, arc); };
  EXPECT_NEAR((at(0.25 * lap) - Vec2(0, 0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((at(0.5 * lap) - Vec2(-20, 0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((at(0.75 * lap) - Vec2(0, 0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((at(lap) - Vec2(20, 0)).norm(), 0.0, 1e-9);
  for (double arc : {0.3, 11.0, 40.0, 97.5})
    EXPECT_NEAR((at(arc + 3.0 * lap) - at(arc)).norm(), 0.0, 1e-9) << arc;
  EXPECT_GT((at(0.99 * lap) - at(0.0)).norm(), 0.1);
}

TEST(Path, BernoulliLapLengthIsTwiceTheLemniscateConstant) {
  Scenario s = scenario(Shape::Bernoulli);
  s.size = 25.0;
  const double lap = 2.0 * kVarpi * s.size;
  EXPECT_NEAR(tsp::sim::path_length(s) / lap, 1.0, 1e-12);
  const auto at = [&](double arc) { return tsp::sim::path_position(s, arc); };
  EXPECT_NEAR((at(0.25 * lap) - Vec2(0, 0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((at(0.5 * lap) - Vec2(-25, 0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((at(lap) - Vec2(25, 0)).norm(), 0.0, 1e-9);
  for (double arc : {0.3, 11.0, 40.0, 97.5})
    EXPECT_NEAR((at(arc + 5.0 * lap) - at(arc)).norm(), 0.0, 1e-9) << arc;
}

TEST(Path, SimulatedTruthReturnsToTheStartAfterOneLap) {
  Scenario s = scenario(Shape::Gerono);
  s.size = 20.0;
  s.speed = gerono_length(s.size) / 10.0;  // one lap every 10 s exactly
  s.rate = 20.0;
  s.duration = 30.0;
  const std::vector<Sample> x = tsp::sim::simulate(s);
  for (std::size_t k : {200u, 400u})  // t = 10 s, 20 s
    EXPECT_NEAR((x[k].truth - Vec2(20, 0)).norm(), 0.0, 1e-9) << k;
  EXPECT_NEAR((x[100].truth - Vec2(-20, 0)).norm(), 0.0, 1e-9);  // half a lap
}

// ---------------------------------------------------------------- sampling

TEST(Sampling, CountAndTimesOnTheGrid) {
  Scenario s;
  s.rate = 20.0;
  s.duration = 60.0;
  const std::vector<Sample> x = tsp::sim::simulate(s);
  ASSERT_EQ(x.size(), 1200u);
  for (std::size_t k = 0; k < x.size(); ++k)
    ASSERT_DOUBLE_EQ(x[k].t, k / 20.0);
  s.rate = 10.0;
  s.duration = 0.3;  // 0.3 * 10 is 3.0000000000000004: still 3 samples
  EXPECT_EQ(tsp::sim::sample_count(s), 3u);
  s.duration = 0.35;
  EXPECT_EQ(tsp::sim::sample_count(s), 4u);
  s.duration = 1e-12;  // t = 0 is inside any duration
  EXPECT_EQ(tsp::sim::sample_count(s), 1u);
}

TEST(Sampling, JitteredTimesStayStrictlyIncreasingAndNearTheGrid) {
  Scenario s;
  s.rate = 50.0;
  s.duration = 2000.0;
  s.jitter = 1.0;  // far above 0.45/rate: the clamp is what keeps the order
  std::vector<Sample> x = tsp::sim::simulate(s);
  ASSERT_EQ(x.size(), 100000u);
  EXPECT_GE(x[0].t, 0.0);
  for (std::size_t k = 1; k < x.size(); ++k) {
    ASSERT_GT(x[k].t, x[k - 1].t) << k;
    ASSERT_LE(std::abs(x[k].t - k / s.rate), 0.45 / s.rate + 1e-12) << k;
  }
  // Small jitter: rarely clamped, so its std dev is the setting.
  s.jitter = 0.1 / s.rate;
  x = tsp::sim::simulate(s);
  std::vector<double> offsets;
  for (std::size_t k = 1; k < x.size(); ++k)
    offsets.push_back(x[k].t - k / s.rate);
  const Stats st = stats(offsets);
  EXPECT_NEAR(st.std / s.jitter, 1.0, 0.02);
  EXPECT_NEAR(st.mean, 0.0, 5.0 * s.jitter / std::sqrt(offsets.size()));
}

TEST(Sampling, WrittenTimesStayStrictlyIncreasingAtTheHighestRate) {
  Scenario s;
  s.rate = 10000.0;
  s.duration = 5.0;
  s.jitter = 1.0;
  const std::string csv = tsp::sim::to_csv(s, tsp::sim::simulate(s), "");
  const tsp::PositionLog log = tsp::parse_position_log(csv, "high-rate");
  EXPECT_EQ(log.rows.size(), 50000u);
}

// ---------------------------------------------------------------- corruption

TEST(Corruption, NoiseHasTheSetStdDevPerAxis) {
  Scenario s = scenario(Shape::Circle);
  s.rate = 100.0;
  s.duration = 2000.0;
  s.sigma = 0.5;
  const std::vector<Sample> x = tsp::sim::simulate(s);
  std::vector<double> ex, ey;
  double cross = 0.0;
  for (const Sample& m : x) {
    ASSERT_TRUE(m.detected);
    ex.push_back(m.z.x() - m.truth.x());
    ey.push_back(m.z.y() - m.truth.y());
    cross += ex.back() * ey.back();
  }
  const double n = static_cast<double>(ex.size());
  for (const auto& e : {ex, ey}) {
    const Stats st = stats(e);
    EXPECT_NEAR(st.std / s.sigma, 1.0, 0.02);
    EXPECT_NEAR(st.mean, 0.0, 5.0 * s.sigma / std::sqrt(n));
  }
  EXPECT_NEAR(cross / n / (s.sigma * s.sigma), 0.0, 0.02);  // axes independent
  // Gaussian tails: |e| > 3 sigma for about 0.27% of samples.
  double beyond = 0;
  for (double e : ex)
    beyond += std::abs(e) > 3.0 * s.sigma;
  EXPECT_NEAR(beyond / n, 0.0027, 0.0008);
}

TEST(Corruption, DropoutFractionMatchesTheProbability) {
  Scenario s;
  s.rate = 100.0;
  s.duration = 2000.0;
  s.dropout = 0.1;
  const std::vector<Sample> x = tsp::sim::simulate(s);
  double missing = 0;
  for (const Sample& m : x) {
    missing += !m.detected;
    if (!m.detected) {
      ASSERT_FALSE(m.outlier);
    }
  }
  EXPECT_NEAR(missing / x.size(), 0.1, 0.005);  // 7 std errors
  EXPECT_EQ(tsp::sim::summarize(x).gaps, static_cast<std::size_t>(missing));
}

TEST(Corruption, BurstsMissRunsOfTheSetLength) {
  Scenario s;
  s.rate = 20.0;
  s.duration = 20000.0;
  s.burst_rate = 0.05;
  s.burst_length = 2.0;
  const std::vector<Sample> x = tsp::sim::simulate(s);
  double missing = 0;
  std::vector<double> runs;  // lengths of the runs of missing samples [s]
  std::size_t run = 0;
  for (const Sample& m : x) {
    missing += !m.detected;
    if (!m.detected) {
      ++run;
    } else if (run > 0) {
      runs.push_back(run / s.rate);
      run = 0;
    }
  }
  // A sample is covered when a burst started in the last burst_length seconds.
  EXPECT_NEAR(missing / x.size(), 1.0 - std::exp(-s.burst_rate * s.burst_length), 0.015);
  // Isolated bursts miss exactly burst_length * rate samples; overlapping ones merge.
  std::size_t exact = 0;
  for (double r : runs) {
    ASSERT_GE(r, s.burst_length - 1e-9);
    exact += std::abs(r - s.burst_length) < 1e-9;
  }
  EXPECT_GT(exact, runs.size() * 8 / 10);
  EXPECT_NEAR(static_cast<double>(runs.size()) / s.duration, s.burst_rate * std::exp(-0.1), 0.006);
}

TEST(Corruption, OutliersHaveTheSetRateAndSpread) {
  Scenario s;
  s.rate = 100.0;
  s.duration = 2000.0;
  s.dropout = 0.2;
  s.outliers = 0.05;
  s.outlier_sigma = 10.0;
  const std::vector<Sample> x = tsp::sim::simulate(s);
  double detected = 0, outliers = 0;
  std::vector<double> e;
  for (const Sample& m : x) {
    detected += m.detected;
    outliers += m.outlier;
    if (m.outlier) e.push_back(m.z.x() - m.truth.x());
  }
  const double expected = 0.05 * detected;
  EXPECT_NEAR(outliers, expected, 5.0 * std::sqrt(expected * 0.95));
  EXPECT_NEAR(stats(e).std / s.outlier_sigma, 1.0, 0.03);
  EXPECT_EQ(tsp::sim::summarize(x).outliers, static_cast<std::size_t>(outliers));
}

// ---------------------------------------------------------------- determinism

TEST(Determinism, SameSeedSameBytesOtherSeedOtherBytes) {
  Scenario s;
  s.dropout = 0.05;
  s.jitter = 0.002;
  s.burst_rate = 0.05;
  s.outliers = 0.01;
  const std::string a = tsp::sim::to_csv(s, tsp::sim::simulate(s), "cmd");
  const std::string b = tsp::sim::to_csv(s, tsp::sim::simulate(s), "cmd");
  EXPECT_EQ(a, b);
  s.seed = 2;
  const std::string c = tsp::sim::to_csv(s, tsp::sim::simulate(s), "cmd");
  EXPECT_NE(a, c);
}

TEST(Determinism, FirstSamplesOfSeedOneArePinned) {
  // Pins the generator (mt19937_64 + splitmix64 + polar method): if this
  // changes, the sample logs in data/ no longer come out the same.
  Scenario s;
  const std::vector<Sample> x = tsp::sim::simulate(s);
  const std::string csv = tsp::sim::to_csv(s, x, "");
  const std::vector<std::string> lines = split(csv, '\n');
  ASSERT_GT(lines.size(), 4u);
  EXPECT_EQ(lines[2], "t,pe,pn,truth_pe,truth_pn");
  EXPECT_EQ(lines[3], "0.000000,20.7762,-0.1109,20.0000,0.0000");
}

// The noise of the samples detected in both runs, which must agree.
void expect_same_noise_where_detected(const std::vector<Sample>& a, const std::vector<Sample>& b,
                                      bool skip_outliers) {
  ASSERT_EQ(a.size(), b.size());
  std::size_t compared = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (!a[k].detected || !b[k].detected) continue;
    if (skip_outliers && (a[k].outlier || b[k].outlier)) continue;
    // Equal up to the rounding of z = truth + noise (the truth moves with jitter).
    ASSERT_NEAR(((a[k].z - a[k].truth) - (b[k].z - b[k].truth)).norm(), 0.0, 1e-12) << k;
    ++compared;
  }
  EXPECT_GT(compared, a.size() / 2);
}

TEST(Determinism, EnablingAnEffectLeavesTheOtherSamplesAlone) {
  Scenario base;
  base.rate = 50.0;
  base.duration = 200.0;
  const std::vector<Sample> clean = tsp::sim::simulate(base);

  Scenario s = base;
  s.dropout = 0.3;
  expect_same_noise_where_detected(clean, tsp::sim::simulate(s), false);
  s.burst_rate = 0.2;
  expect_same_noise_where_detected(clean, tsp::sim::simulate(s), false);
  s.outliers = 0.1;
  expect_same_noise_where_detected(clean, tsp::sim::simulate(s), true);
  s.jitter = 0.003;  // moves the times, not the noise
  expect_same_noise_where_detected(clean, tsp::sim::simulate(s), true);

  // The dropouts themselves do not depend on the bursts or outliers.
  Scenario d = base;
  d.dropout = 0.3;
  const std::vector<Sample> only_dropouts = tsp::sim::simulate(d);
  d.outliers = 0.2;
  const std::vector<Sample> with_outliers = tsp::sim::simulate(d);
  for (std::size_t k = 0; k < clean.size(); ++k)
    ASSERT_EQ(only_dropouts[k].detected, with_outliers[k].detected) << k;
}

// ---------------------------------------------------------------- validate

TEST(Validate, AcceptsTheDefaultsAndTheEdges) {
  EXPECT_NO_THROW(tsp::sim::validate(Scenario{}));
  Scenario s;
  s.speed = 0.0;
  s.dropout = 1.0;
  s.outliers = 1.0;
  s.turn_deg = 360.0;
  s.leg = 0.0;
  s.sigma = 0.0;
  s.rate = 10000.0;
  s.duration = 10000.0;  // exactly 1e8 samples
  EXPECT_NO_THROW(tsp::sim::validate(s));
}

TEST(Validate, RejectsEachBadSettingNamingItsFlag) {
  const double nan = std::nan(""), inf = INFINITY;
  struct Case {
    const char* flag;
    std::function<void(Scenario&)> set;
  };
  const std::vector<Case> cases = {
      {"--speed", [](Scenario& s) { s.speed = -1.0; }},
      {"--speed", [&](Scenario& s) { s.speed = nan; }},
      {"--size", [](Scenario& s) { s.size = 0.0; }},
      {"--size", [&](Scenario& s) { s.size = inf; }},
      {"--leg", [](Scenario& s) { s.leg = -5.0; }},
      {"--turn-deg", [](Scenario& s) { s.turn_deg = -10.0; }},
      {"--turn-deg", [](Scenario& s) { s.turn_deg = 361.0; }},
      {"--rate", [](Scenario& s) { s.rate = -3.0; }},
      {"--rate", [](Scenario& s) { s.rate = 0.0; }},
      {"--rate", [](Scenario& s) { s.rate = 20000.0; }},
      {"--rate", [&](Scenario& s) { s.rate = nan; }},
      {"--duration", [](Scenario& s) { s.duration = 0.0; }},
      {"--duration", [&](Scenario& s) { s.duration = -inf; }},
      {"--duration * --rate", [](Scenario& s) { s.duration = 1e7; }},
      {"--sigma", [](Scenario& s) { s.sigma = -0.1; }},
      {"--jitter", [](Scenario& s) { s.jitter = -1e-3; }},
      {"--dropout", [](Scenario& s) { s.dropout = -0.01; }},
      {"--dropout", [](Scenario& s) { s.dropout = 1.5; }},
      {"--burst-rate", [](Scenario& s) { s.burst_rate = -1.0; }},
      {"--burst-length", [](Scenario& s) { s.burst_length = 0.0; }},
      {"--burst-rate * --duration", [](Scenario& s) { s.burst_rate = 1e7; }},
      {"--outliers", [](Scenario& s) { s.outliers = 2.0; }},
      {"--outlier-sigma", [](Scenario& s) { s.outlier_sigma = -1.0; }},
  };
  for (const Case& c : cases) {
    Scenario s;
    c.set(s);
    try {
      tsp::sim::validate(s);
      ADD_FAILURE() << c.flag << ": accepted";
    } catch (const tsp::ConfigError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(std::string(c.flag) + " must be", 0), 0u) << what;
      EXPECT_NE(what.find(", got "), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
    EXPECT_THROW(tsp::sim::simulate(s), tsp::ConfigError) << c.flag;
  }
  Scenario s;
  s.rate = -3.0;
  EXPECT_THROW(
      {
        try {
          tsp::sim::validate(s);
        } catch (const tsp::ConfigError& e) {
          EXPECT_STREQ(e.what(), "--rate must be > 0, got -3");
          throw;
        }
      },
      tsp::ConfigError);
}

TEST(Validate, ShapeAndSeedNamesAreChecked) {
  for (Shape shape : kShapes)
    EXPECT_EQ(tsp::sim::parse_shape(tsp::sim::shape_name(shape)), shape);
  for (const char* bad : {"", "Gerono", "square"}) {
    try {
      tsp::sim::parse_shape(bad);
      ADD_FAILURE() << bad;
    } catch (const tsp::ConfigError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("--shape", 0), 0u);
    }
  }
  EXPECT_EQ(tsp::sim::parse_seed("0"), 0u);
  EXPECT_EQ(tsp::sim::parse_seed("18446744073709551615"), 18446744073709551615ull);
  for (const char* bad : {"", "-1", "1.5", "18446744073709551616", " 5", "0x10", "7a"})
    EXPECT_THROW(tsp::sim::parse_seed(bad), tsp::ConfigError) << bad;
}

// ---------------------------------------------------------------- CSV

TEST(Csv, CommentsHeaderAndRowFormat) {
  Scenario s;
  s.duration = 5.0;
  s.dropout = 0.3;
  const std::vector<Sample> x = tsp::sim::simulate(s);
  const std::vector<std::string> lines =
      split(tsp::sim::to_csv(s, x, "tsp-simulate -o a.csv"), '\n');
  ASSERT_EQ(lines.size(), 4 + x.size() + 1);  // + the empty piece after the last '\n'
  EXPECT_EQ(lines[0], "# tsp-simulate: tsp-simulate -o a.csv");
  EXPECT_EQ(lines[1].rfind("# shape=gerono speed=4.5 size=20 ", 0), 0u) << lines[1];
  EXPECT_NE(lines[1].find(" dropout=0.3 "), std::string::npos) << lines[1];
  EXPECT_NE(lines[1].find(" seed=1"), std::string::npos) << lines[1];
  EXPECT_EQ(lines[2], "# units: s, m, local ENU");
  EXPECT_EQ(lines[3], "t,pe,pn,truth_pe,truth_pn");
  EXPECT_EQ(lines.back(), "");
  std::size_t gaps = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const std::vector<std::string> f = split(lines[4 + k], ',');
    ASSERT_EQ(f.size(), 5u) << lines[4 + k];
    ASSERT_EQ(f[0].size() - f[0].find('.'), 7u) << f[0];  // 6 decimals
    ASSERT_NEAR(std::stod(f[0]), x[k].t, 5e-7);
    ASSERT_NEAR(std::stod(f[3]), x[k].truth.x(), 5e-5);
    ASSERT_EQ(f[4].size() - f[4].find('.'), 5u) << f[4];  // 4 decimals
    if (x[k].detected) {
      ASSERT_NEAR(std::stod(f[1]), x[k].z.x(), 5e-5);
      ASSERT_NEAR(std::stod(f[2]), x[k].z.y(), 5e-5);
    } else {
      ASSERT_EQ(f[1], "");  // a gap row keeps t and the truth
      ASSERT_EQ(f[2], "");
      ++gaps;
    }
  }
  EXPECT_GT(gaps, 0u);
}

TEST(Csv, SigmaColumnAndOmittedGaps) {
  Scenario s;
  s.duration = 5.0;
  s.dropout = 0.3;
  s.sigma = 0.75;
  s.write_sigma = true;
  const std::vector<Sample> x = tsp::sim::simulate(s);
  const tsp::sim::Summary sum = tsp::sim::summarize(x);
  std::vector<std::string> lines = split(tsp::sim::to_csv(s, x, ""), '\n');
  EXPECT_EQ(lines[0].rfind("# shape=", 0), 0u);  // no command: no command line
  EXPECT_EQ(lines[2], "t,pe,pn,sigma,truth_pe,truth_pn");
  for (std::size_t k = 0; k < x.size(); ++k) {
    const std::vector<std::string> f = split(lines[3 + k], ',');
    ASSERT_EQ(f.size(), 6u);
    ASSERT_EQ(f[3], x[k].detected ? "0.7500" : "");
  }
  s.omit_missing = true;
  lines = split(tsp::sim::to_csv(s, x, ""), '\n');
  EXPECT_EQ(lines.size(), 3 + x.size() - sum.gaps + 1);
  for (std::size_t i = 3; i + 1 < lines.size(); ++i)
    ASSERT_EQ(lines[i].find(",,"), std::string::npos);
}

TEST(Csv, NoNegativeZeroAndOneCommentLineForAnyCommand) {
  Scenario s = scenario(Shape::Circle);
  s.clockwise = true;
  s.sigma = 0.0;
  s.duration = 1.0;
  const std::string csv = tsp::sim::to_csv(s, tsp::sim::simulate(s), "a\nb");
  EXPECT_EQ(csv.find("-0.0000"), std::string::npos);
  EXPECT_EQ(csv.rfind("# tsp-simulate: a b\n", 0), 0u);
}

TEST(Csv, TheLogReaderReadsItBack) {
  Scenario s;
  s.dropout = 0.1;
  s.write_sigma = true;
  const std::vector<Sample> x = tsp::sim::simulate(s);
  const tsp::PositionLog log = tsp::parse_position_log(tsp::sim::to_csv(s, x, "t"), "sim.csv");
  ASSERT_EQ(log.rows.size(), x.size());
  ASSERT_TRUE(log.has_truth());
  EXPECT_TRUE(log.has_noise);
  for (std::size_t k = 0; k < x.size(); ++k) {
    ASSERT_EQ(log.rows[k].has_position, x[k].detected) << k;
    ASSERT_NEAR((log.truth[k] - x[k].truth).norm(), 0.0, 1e-4) << k;
    if (x[k].detected) {
      ASSERT_NEAR((log.rows[k].z - x[k].z).norm(), 0.0, 1e-4) << k;
      ASSERT_NEAR(log.rows[k].R(0, 0), s.sigma * s.sigma, 1e-9) << k;
    }
  }
}

}  // namespace
