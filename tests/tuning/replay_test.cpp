// The replay against the Tracker it stands in for: the same innovations, the
// same likelihood and the same derivatives, computed here from TrackPoints.

#include "tuning/replay.hpp"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>
#include <stdexcept>

#include "../filter/test_logs.hpp"

namespace tsp::tuning {
namespace {

using testing::simulated_log;

// A figure of eight with everything that changes the Tracker's decisions:
// jitter, dropouts, bursts longer than max-gap (lost, then restarted), a
// speed column.
PositionLog eventful_log() {
  sim::Scenario sc;
  sc.duration = 60;
  sc.jitter = 0.005;
  sc.dropout = 0.05;
  sc.burst_rate = 0.05;
  sc.burst_length = 4.0;  // > max-gap 3 s
  sc.seed = 7;
  PositionLog log = simulated_log(sc);
  log.has_speed = true;
  for (std::size_t i = 0; i < log.rows.size(); i += 3)
    log.rows[i].speed = sc.speed;
  return log;
}

// The reference: 1/2 sum(nis + log det S) over updated rows, and the squared
// error against truth over rows with an estimate, from Tracker<T> itself.
template <typename T>
RunScores<T> from_tracker(const PositionLog& data, const ResolvedSettings& rs,
                          const NoiseModel<T>& noise) {
  using std::log;
  RunScores<T> s;
  Tracker<T> tracker(rs, noise);
  for (std::size_t i = 0; i < data.rows.size(); ++i) {
    const TrackPoint<T>& p = tracker.step(data.rows[i]);
    if (p.status == TrackStatus::Updated) {
      s.nll += T(0.5) * (p.nis + log(p.S.determinant()));
      ++s.updated;
    }
    if (p.status != TrackStatus::Lost) {
      s.squared_error += (p.belief.x - data.truth[i].cast<T>()).squaredNorm();
      ++s.compared;
    }
  }
  return s;
}

TEST(Replay, MatchesTheTrackerOnAnEventfulLog) {
  const PositionLog log = eventful_log();
  FilterSettings s;
  s.gate = GateSettings::off();  // as tsp-tune runs
  s.Q = Mat2{{0.4, 0.05}, {0.05, 0.7}};
  s.R = Mat2{{0.3, -0.02}, {-0.02, 0.2}};
  s.P0 = Mat2{{2.0, 0.0}, {0.0, 3.0}};
  const ResolvedSettings rs = resolve(s, log);
  ASSERT_TRUE(rs.speed_from_column);
  // Recorded at other noise than replayed: the decisions do not depend on it.
  FilterSettings recorded = s;
  recorded.Q = Mat2::Identity() * 5;
  const MotionTrace trace = record_motion(log, resolve(recorded, log));

  const RunScores<double> ref = from_tracker(log, rs, NoiseModel<double>::from(s));
  const RunScores<double> got = replay(log, trace, NoiseModel<double>::from(s), true);
  Tracker<double> tracker(rs, NoiseModel<double>::from(s));
  for (const Measurement& m : log.rows)
    tracker.step(m);
  ASSERT_GT(tracker.stats().resets_gap, 0u) << "the log should lose and restart the track";
  ASSERT_GT(tracker.stats().circle, 100u);
  EXPECT_TRUE(got.ok);
  EXPECT_EQ(got.updated, ref.updated);
  EXPECT_EQ(got.compared, ref.compared);
  EXPECT_NEAR(got.nll, ref.nll, 1e-9 * std::abs(ref.nll));
  EXPECT_NEAR(got.squared_error, ref.squared_error, 1e-9 * ref.squared_error);
}

TEST(Replay, DerivativesMatchTheTrackerOnJets) {
  using Jet = ceres::Jet<double, 2>;
  const PositionLog log = eventful_log();
  FilterSettings s;
  s.gate = GateSettings::off();
  const ResolvedSettings rs = resolve(s, log);
  const MotionTrace trace = record_motion(log, rs);
  NoiseModel<Jet> noise = NoiseModel<Jet>::from(s);
  noise.Q = Mat2T<Jet>::Identity() * Jet(0.6, 0);  // d/dq
  noise.R = Mat2T<Jet>::Identity() * Jet(0.3, 1);  // d/dr
  const RunScores<Jet> ref = from_tracker(log, rs, noise);
  const RunScores<Jet> got = replay(log, trace, noise, true);
  for (int k = 0; k < 2; ++k) {
    EXPECT_NE(ref.nll.v[k], 0.0);
    EXPECT_NEAR(got.nll.v[k], ref.nll.v[k], 1e-8 * std::abs(ref.nll.v[k]));
    EXPECT_NEAR(got.squared_error.v[k], ref.squared_error.v[k],
                1e-8 * std::abs(ref.squared_error.v[k]));
  }
}

TEST(Replay, RefusesAFitOnFilteredStates) {
  const PositionLog log = simulated_log(sim::Scenario{});
  FilterSettings s;
  EXPECT_NO_THROW(record_motion(log, resolve(s, log)));  // the default gate: decisions recorded
  s.fit_source = FitSource::Filtered;
  EXPECT_THROW(record_motion(log, resolve(s, log)), std::invalid_argument);
}

// With the gate on (tsp-filter's default), the replay at the recording
// noise is the gated Tracker's run: outliers gated in the trace are not
// updates there either, and the fit never took them.
TEST(Replay, MatchesTheGatedTrackerAtTheRecordingNoise) {
  PositionLog log = eventful_log();
  for (std::size_t i = 50; i < log.rows.size(); i += 97)
    if (log.rows[i].has_position) log.rows[i].z += Vec2(12.0, -9.0);  // well past the gate
  FilterSettings s;                                                   // the default gate, 0.9999
  s.Q = Mat2::Identity() * 0.5;
  s.R = Mat2::Identity() * 0.25;
  const ResolvedSettings rs = resolve(s, log);
  ASSERT_TRUE(rs.settings.gate.any());
  const MotionTrace trace = record_motion(log, rs);
  std::size_t gated = 0;
  for (TrackStatus st : trace.status)
    gated += st == TrackStatus::Gated;
  ASSERT_GT(gated, 5u) << "the outliers should be gated";

  const RunScores<double> ref = from_tracker(log, rs, NoiseModel<double>::from(s));
  const RunScores<double> got = replay(log, trace, NoiseModel<double>::from(s), true);
  EXPECT_TRUE(got.ok);
  EXPECT_EQ(got.updated, ref.updated);
  EXPECT_EQ(got.compared, ref.compared);
  EXPECT_NEAR(got.nll, ref.nll, 1e-9 * std::abs(ref.nll));
  EXPECT_NEAR(got.squared_error, ref.squared_error, 1e-9 * ref.squared_error);

  // Without the gate the same log's trace updates on the outliers: another run.
  s.gate = GateSettings::off();
  const MotionTrace open = record_motion(log, resolve(s, log));
  const RunScores<double> ungated = replay(log, open, NoiseModel<double>::from(s), true);
  EXPECT_EQ(ungated.updated, got.updated + gated);
  EXPECT_GT(ungated.squared_error, 1.5 * got.squared_error);
}

}  // namespace
}  // namespace tsp::tuning
