// The model bank in the Tracker: the policy (gaps, gating, restarts) as the
// paper's filter has it, noiseless motion tracked exactly, derivatives on
// Jets, and the IMM's modes on a straight-turn-straight flight.
#include "filter/model_bank.hpp"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>

#include "test_logs.hpp"

namespace tsp {
namespace {

using testing::circle_log;
using testing::simulated_log;

struct Cv {
  template <typename T>
  using Model = CvModel<T>;
};
struct Ctrv {
  template <typename T>
  using Model = CtrvModel<T>;
};
struct Imm {
  template <typename T>
  using Model = ImmModel<T>;
};

template <typename Tag, typename T = double>
using TrackerOf = Tracker<T, typename Tag::template Model<T>>;

template <typename Tag>
class BankTracker : public ::testing::Test {
 protected:
  static TrackerOf<Tag> make(const PositionLog& log, const FilterSettings& s) {
    return TrackerOf<Tag>(resolve(s, log), NoiseModel<double>::from(s));
  }
};
using Models = ::testing::Types<Cv, Ctrv, Imm>;
TYPED_TEST_SUITE(BankTracker, Models);

// A noiseless straight line at constant velocity, at `rate` Hz.
PositionLog line_log(Vec2 p0, Vec2 v, double rate, double duration) {
  PositionLog log;
  log.path = "line";
  for (int k = 0; k <= static_cast<int>(duration * rate); ++k) {
    Measurement m;
    m.t = k / rate;
    m.z = p0 + v * m.t;
    log.rows.push_back(m);
    log.truth.push_back(m.z);
    log.line.push_back(log.rows.size());
  }
  return log;
}

sim::Scenario noisy_eight() {
  sim::Scenario sc;
  sc.shape = sim::Shape::Gerono;
  sc.rate = 20;
  sc.sigma = 0.5;
  sc.duration = 120;
  sc.seed = 5;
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
    if (std::is_same_v<TypeParam, Ctrv>) {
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

TYPED_TEST(BankTracker, GapRowsArePredictedOnlyAndCovarianceGrows) {
  PositionLog log = circle_log(Vec2(0, 0), 20.0, 0.2, 20, 20);
  for (std::size_t i = 200; i < 210; ++i)
    log.rows[i].has_position = false;  // 0.5 s gap
  FilterSettings s;
  auto tracker = TestFixture::make(log, s);
  // CTRV's model is exact on the circle; CV and the IMM's mixture lag it.
  const double tol = std::is_same_v<TypeParam, Ctrv> ? 1e-6 : 0.5;
  double last_p = 0;
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    const TrackPoint<double> p = tracker.step(log.rows[i]);
    if (i >= 200 && i < 210) {
      EXPECT_EQ(p.status, TrackStatus::Predicted) << i;
      EXPECT_GT(p.belief.P.trace(), last_p) << "uncertainty grows across a gap";
      EXPECT_LT((p.belief.x - log.truth[i]).norm(), tol) << i;
    } else if (i > 0) {
      EXPECT_EQ(p.status, TrackStatus::Updated) << i;
    }
    last_p = p.belief.P.trace();
  }
  EXPECT_EQ(tracker.stats().predicted, 10u);
  EXPECT_EQ(tracker.stats().resets_first, 1u);
}

TYPED_TEST(BankTracker, LongGapLosesTheTrackAndTheNextFixRestartsIt) {
  PositionLog log = circle_log(Vec2(0, 0), 20.0, 0.2, 10, 30);
  for (std::size_t i = 100; i < 150; ++i)
    log.rows[i].has_position = false;  // 5 s; max gap 3 s
  FilterSettings s;
  s.max_gap = 3.0;
  auto tracker = TestFixture::make(log, s);
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    const TrackPoint<double> p = tracker.step(log.rows[i]);
    const double since_fix = log.rows[i].t - log.rows[99].t;
    if (i >= 100 && i < 150) {
      EXPECT_EQ(p.status, since_fix > 3.0 + 1e-9 ? TrackStatus::Lost : TrackStatus::Predicted) << i;
      if (p.status == TrackStatus::Lost) {
        EXPECT_TRUE(std::isnan(p.belief.x.x()));
      }
    }
    if (i == 150) {
      EXPECT_EQ(p.status, TrackStatus::Reset);
      EXPECT_EQ(p.reset, ResetCause::Gap);
      EXPECT_EQ(p.belief.x, log.rows[i].z);
      EXPECT_EQ(p.model.kind, MotionKind::Still) << "a restarted track is at rest";
    }
  }
  EXPECT_EQ(tracker.stats().resets_gap, 1u);
  EXPECT_EQ(tracker.stats().lost, 20u);
}

TYPED_TEST(BankTracker, GateRejectsAnOutlierAndRestartsAfterTooManyInARow) {
  PositionLog log = circle_log(Vec2(0, 0), 20.0, 0.2, 20, 20);
  log.rows[200].z += Vec2(30, 0);  // one outlier
  for (std::size_t i = 300; i < log.rows.size(); ++i)
    log.rows[i].z += Vec2(0, 40);  // a jump that stays
  FilterSettings s;
  s.gate = 13.8;
  s.max_gated = 1.0;
  auto tracker = TestFixture::make(log, s);
  Vec2 before_outlier = Vec2::Zero();
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    const TrackPoint<double> p = tracker.step(log.rows[i]);
    if (i == 199) before_outlier = p.belief.x;
    if (i == 200) {
      EXPECT_EQ(p.status, TrackStatus::Gated);
      EXPECT_GT(p.nis, 13.8);
      EXPECT_LT((p.belief.x - log.truth[i]).norm(), 0.1) << "the outlier did not pull the state";
      EXPECT_LT((p.belief.x - before_outlier).norm(), 0.3) << "one step of motion, no more";
    }
    if (i == 320) {
      EXPECT_EQ(p.status, TrackStatus::Reset);
      EXPECT_EQ(p.reset, ResetCause::Gated);
    }
  }
  EXPECT_EQ(tracker.stats().resets_gated, 1u);
  EXPECT_EQ(tracker.stats().gated, 1u + 20u);
}

TYPED_TEST(BankTracker, OverflowingMeasurementsRestartInsteadOfPropagatingInfinity) {
  PositionLog log = circle_log(Vec2(0, 0), 20.0, 0.2, 20, 5);
  log.rows[50].z = Vec2(1e300, -1e300);
  FilterSettings s;
  auto tracker = TestFixture::make(log, s);
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    const TrackPoint<double>& p = tracker.step(log.rows[i]);
    ASSERT_TRUE(p.belief.x.allFinite()) << i;
    ASSERT_TRUE(p.belief.P.allFinite()) << i;
    if (p.status == TrackStatus::Updated) {
      ASSERT_TRUE(std::isfinite(p.nis)) << i;
    }
  }
  EXPECT_GE(tracker.stats().resets_numerical, 1u);
}

TYPED_TEST(BankTracker, CovarianceStaysSymmetricPositiveDefinite) {
  sim::Scenario sc = noisy_eight();
  sc.outliers = 0.02;
  const PositionLog log = simulated_log(sc);
  FilterSettings s;
  s.q_accel = 1e-6;  // tiny noise drives P towards singular
  s.q_turn = 1e-8;
  auto tracker = TestFixture::make(log, s);
  for (const Measurement& m : log.rows) {
    const Mat2& P = tracker.step(m).belief.P;
    ASSERT_EQ(P(0, 1), P(1, 0));
    ASSERT_GT(P(0, 0), 0);
    ASSERT_GT(P(0, 0) * P(1, 1) - P(0, 1) * P(1, 0), 0);
  }
}

// d(sum NIS)/d(q-accel) through a whole run on ceres::Jet, against central
// differences of double runs.
TYPED_TEST(BankTracker, DifferentiatesThroughAWholeRunWithCeresJet) {
  using Jet = ceres::Jet<double, 1>;
  sim::Scenario sc = noisy_eight();
  sc.duration = 20;
  const PositionLog log = simulated_log(sc);
  FilterSettings s;
  const ResolvedSettings rs = resolve(s, log);
  auto total_nis = [&](auto q) {
    using T = decltype(q);
    NoiseModel<T> noise = NoiseModel<T>::from(s);
    noise.q_accel = q;
    TrackerOf<TypeParam, T> tracker(rs, noise);
    T sum = T(0);
    for (const Measurement& m : log.rows) {
      const TrackPoint<T>& p = tracker.step(m);
      if (p.status == TrackStatus::Updated) sum += p.nis;
    }
    return sum;
  };
  const double q = 0.8, h = 1e-5;
  const Jet j = total_nis(Jet(q, 0));
  const double fd = (total_nis(q + h) - total_nis(q - h)) / (2 * h);
  EXPECT_NEAR(j.a, total_nis(q), 1e-9 * std::abs(j.a));
  EXPECT_NEAR(j.v[0], fd, 1e-5 * std::abs(fd) + 1e-6);
  EXPECT_NE(j.v[0], 0.0);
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
  TrackerOf<Imm> tracker(resolve(s, log), NoiseModel<double>::from(s));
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
    TrackerOf<Imm> tracker(resolve(s, log), NoiseModel<double>::from(s));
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
