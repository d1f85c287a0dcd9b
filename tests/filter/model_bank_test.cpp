// The model bank in the Tracker: noiseless motion tracked exactly, the
// paper's filter's decisions row for row, and the IMM's modes on a
// straight-turn-straight flight and across a gap. (The policy's own tests,
// gaps, gating, restarts and Jets, run with every model in tracker_test.cpp.)
#include "filter/model_bank.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "state_models.hpp"
#include "test_logs.hpp"

namespace tsp {
namespace {

using testing::circle_log;
using testing::line_log;
using testing::simulated_log;
using testing::TrackerOf;

template <typename Tag>
class BankTracker : public ::testing::Test {
 protected:
  static TrackerOf<Tag> make(const PositionLog& log, const FilterSettings& s) {
    return testing::make_tracker<Tag>(log, s);
  }
};
using Models = ::testing::Types<testing::Cv, testing::Ctrv, testing::Imm>;
TYPED_TEST_SUITE(BankTracker, Models);

// The filter tests' eight with jitter and dropouts.
sim::Scenario noisy_eight() {
  sim::Scenario sc = testing::noisy_eight();
  sc.jitter = 0.008;
  sc.dropout = 0.1;
  return sc;
}

TYPED_TEST(BankTracker, NoiselessStraightLineIsTrackedExactly) {
  const PositionLog log = line_log(Vec2(-20, 7), Vec2(3.5, -2.0), 20, 40);
  FilterSettings s;
  auto tracker = TestFixture::make(log, s);
  double worst = 0;
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    const TrackPoint<double>& p = tracker.step(log.rows[i]);
    if (log.rows[i].t > 20) {
      worst = std::max(worst, (p.belief.x - log.truth[i]).norm());
      EXPECT_NEAR(p.model.speed, std::hypot(3.5, 2.0), 1e-6) << i;
    }
  }
  EXPECT_LT(worst, 1e-6);
}

// The models that turn fly a noiseless circle exactly; CV cannot.
TYPED_TEST(BankTracker, NoiselessConstantTurnIsTrackedExactlyByTheTurningModels) {
  for (double w : {0.3, -0.3}) {
    const PositionLog log = circle_log(Vec2(40, -30), 15.0, w, 20, 60);
    FilterSettings s;
    auto tracker = TestFixture::make(log, s);
    double worst = 0;
    for (std::size_t i = 0; i < log.rows.size(); ++i) {
      const TrackPoint<double>& p = tracker.step(log.rows[i]);
      if (log.rows[i].t > 40) worst = std::max(worst, (p.belief.x - log.truth[i]).norm());
    }
    if (TypeParam::kExactOnCircles) {
      EXPECT_LT(worst, 1e-6) << w;
      EXPECT_NEAR(tracker.last().model.turn_rate, w, 1e-6);
      EXPECT_LT((tracker.last().model.centre - Vec2(40, -30)).norm(), 1e-4);
    } else {
      // CV lags the turn; the IMM's mixture carries a little of its CV mode.
      EXPECT_LT(worst, 0.5) << w;
    }
  }
}

TYPED_TEST(BankTracker, NoisyFigureOfEightWithDropoutsIsFilteredWellBelowRaw) {
  const PositionLog log = simulated_log(noisy_eight());
  FilterSettings s;
  auto tracker = TestFixture::make(log, s);
  double se = 0, sr = 0;
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    const TrackPoint<double>& p = tracker.step(log.rows[i]);
    if (log.rows[i].t < 5 || !log.rows[i].has_position) continue;
    se += (p.belief.x - log.truth[i]).squaredNorm();
    sr += (log.rows[i].z - log.truth[i]).squaredNorm();
  }
  EXPECT_LT(std::sqrt(se / sr), 0.7);
}

// Without a gate the decisions are the policy's alone: every model gives
// the paper's filter's statuses and resets, row for row.
TYPED_TEST(BankTracker, StatusesAreThePapersFiltersWithoutAGate) {
  sim::Scenario sc = noisy_eight();
  sc.burst_rate = 0.03;
  sc.burst_length = 4.0;  // > max-gap: lost, then restarted
  const PositionLog log = simulated_log(sc);
  FilterSettings s;
  s.gate = GateSettings::off();
  auto tracker = TestFixture::make(log, s);
  Tracker<double> paper(resolve(s, log), NoiseModel<double>::from(s));
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    const TrackPoint<double>& p = tracker.step(log.rows[i]);
    const TrackPoint<double>& q = paper.step(log.rows[i]);
    ASSERT_EQ(p.status, q.status) << i;
    ASSERT_EQ(p.reset, q.reset) << i;
  }
  EXPECT_GT(tracker.stats().resets_gap, 0u);
  EXPECT_EQ(tracker.stats().lost, paper.stats().lost);
}

// ------------------------------------------------------------------ IMM

// Straight, a 180-degree turn, straight (tsp-simulate's scenario): the CV
// mode is the more probable on the legs, the CT mode in the turn.
TEST(Imm, ModesSwitchOnAStraightTurnStraightFlight) {
  sim::Scenario sc;
  sc.shape = sim::Shape::StraightTurnStraight;
  sc.leg = 60;
  sc.size = 20;
  sc.turn_deg = 180;
  sc.speed = 5;
  sc.rate = 20;
  sc.sigma = 0.2;
  sc.duration = (2 * sc.leg + M_PI * sc.size) / sc.speed;
  const PositionLog log = simulated_log(sc);
  FilterSettings s;
  s.model = FilterModel::Imm;
  s.q_accel = 0.05;
  const double turn_start = sc.leg / sc.speed, turn_end = turn_start + M_PI * sc.size / sc.speed;
  TrackerOf<testing::Imm> tracker(resolve(s, log), NoiseModel<double>::from(s));
  double cv_legs = 0, ct_turn = 0;
  int legs = 0, turn = 0;
  for (const Measurement& m : log.rows) {
    const TrackPoint<double>& p = tracker.step(m);
    ASSERT_NEAR(p.modes.sum(), 1.0, 1e-12);
    ASSERT_EQ(p.modes, Vec2(tracker.model().modes()[0], tracker.model().modes()[1]));
    // Away from the start and from the switches by 3 s.
    if ((m.t > 3 && m.t < turn_start - 1) || m.t > turn_end + 3) {
      cv_legs += p.modes.x();
      ++legs;
    } else if (m.t > turn_start + 3 && m.t < turn_end - 1) {
      ct_turn += p.modes.y();
      ++turn;
    }
  }
  ASSERT_GT(legs, 100);
  ASSERT_GT(turn, 100);
  EXPECT_GT(cv_legs / legs, 0.8);
  EXPECT_GT(ct_turn / turn, 0.8);
  EXPECT_GT(tracker.stats().ct, 200u);
  EXPECT_GT(tracker.stats().cv, 200u);
}

// The switching is per second, whatever the rate: across a gap (predicted
// rows, no fix to move them) the mode probabilities relax to 1/2 as the
// symmetric two-state chain in continuous time does,
//   mu(t) - 1/2 = (mu(t0) - 1/2) (2p - 1)^(t - t0),   p = imm-stay.
TEST(Imm, ModeProbabilitiesRelaxAcrossAGapAsAChainInContinuousTime) {
  for (double rate : {10.0, 50.0}) {
    PositionLog log = line_log(Vec2(0, 0), Vec2(4, 1), rate, 12.5);  // gap < max-gap
    std::size_t gap_start = 0;
    for (std::size_t i = 0; i < log.rows.size(); ++i)
      if (log.rows[i].t > 10) {
        if (gap_start == 0) gap_start = i;
        log.rows[i].has_position = false;
      }
    FilterSettings s;
    s.model = FilterModel::Imm;
    s.imm_stay = 0.9;
    TrackerOf<testing::Imm> tracker(resolve(s, log), NoiseModel<double>::from(s));
    double mu0 = 0, t0 = 0;
    for (std::size_t i = 0; i < log.rows.size(); ++i) {
      const TrackPoint<double>& p = tracker.step(log.rows[i]);
      if (i + 1 == gap_start) {
        mu0 = p.modes.x();
        t0 = p.t;
        ASSERT_GT(mu0, 0.6) << "the line is more CV's than CT's";
      }
      if (i >= gap_start) {
        ASSERT_EQ(p.status, TrackStatus::Predicted);
        const double expected = 0.5 + (mu0 - 0.5) * std::pow(0.8, p.t - t0);
        EXPECT_NEAR(p.modes.x(), expected, 1e-12) << rate << " Hz, " << p.t - t0 << " s";
      }
    }
  }
}

}  // namespace
}  // namespace tsp
