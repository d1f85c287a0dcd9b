#pragma once
// The interacting multiple model (IMM) filter over two modes, as a state
// model of the Tracker (tracker.hpp): constant velocity (cv.hpp) and the
// coordinated turn (ct.hpp), both on x = [pe, pn, ve, vn, omega], the CV
// mode with omega pinned to 0 (value and variance), which makes its step
// exactly cv.hpp's on the first four components (Blom and Bar-Shalom 1988;
// Bar-Shalom, Li and Kirubarajan, "Estimation with Applications to Tracking
// and Navigation", sec. 11.6).
//
// Mode switching is a Markov chain in continuous time whose probability of
// staying in a mode over one second is p (imm-stay, default 0.95); over a
// step of dt it switches with probability
//   pi_s(dt) = (1 - (2p - 1)^dt) / 2,   pi = [1 - pi_s, pi_s; pi_s, 1 - pi_s].
// Per step, with mode probabilities mu:
//   1. mixing:  c_j = sum_i pi_ij mu_i,  w_ij = pi_ij mu_i / c_j,
//               x0_j = sum_i w_ij x_i,  P0_j = sum_i w_ij (P_i + (x_i - x0_j)(...)^T);
//   2. each mode predicts from (x0_j, P0_j) over dt; mu = c;
//   3. a fix z: each mode's innovation v_j, S_j and update; the likelihoods
//      L_j = N(v_j; 0, S_j) give mu_j = c_j L_j / sum_k c_k L_k (in logs);
//   4. the output: the mixture of the modes, x = sum_j mu_j x_j,
//      P = sum_j mu_j (P_j + (x_j - x)(x_j - x)^T) (gaussian.hpp's mixture).
// The gate screens the fix against the mixture of the predictions, whose
// innovation track.csv records; the run's likelihood (tsp-tune) is that of
// the mixture, -log sum_j c_j L_j, without the constant log 2 pi.
//
//   Tracker<double, ImmModel<double>> tracker(rs, noise);   // or model_bank.hpp's with_tracker
//   tracker.step(m).modes;                                  // [mu_cv, mu_ct] after the row
//
// Common mistake: a switching matrix per step, not per second: at 100 Hz a
// per-step 0.95 leaves a mode within a tenth of a second.

#include <array>
#include <cmath>

#include "filter/models/ct.hpp"
#include "filter/models/cv.hpp"
#include "filter/track_point.hpp"

namespace tsp {

template <typename T>
class ImmModel {
 public:
  static constexpr FilterModel kModel = FilterModel::Imm;
  enum Mode : int { kCv = 0, kCt = 1 };

  ImmModel(const ResolvedSettings& rs, const NoiseModel<T>& noise)
      : noise_(noise),
        log_persistence_(std::log(2 * rs.settings.imm_stay - 1)),
        min_turn_rate_(rs.settings.min_turn_rate) {}

  /// Both modes at the fix (at rest, flying straight), equally probable.
  void start(const Measurement& m, const Mat2T<T>& R, TrackPoint<T>& p) {
    mode_[kCt] = ct_start(Vec2T<T>(m.z.cast<T>()), noise_.P0.isZero() ? R : noise_.P0);
    mode_[kCv] = mode_[kCt];
    pin_straight(mode_[kCv]);
    mu_ = {T(0.5), T(0.5)};
    report(p);
  }

  StepOutcome<T> step(const Measurement& m, const Mat2T<T>& R, double dt, double gate,
                      TrackPoint<T>& p, TrackStats& stats) {
    mix(dt);
    pin_straight(mode_[kCv]);
    cv_predict(mode_[kCv], T(dt), noise_.q_accel);
    ct_predict(mode_[kCt], T(dt), noise_.q_accel, noise_.q_turn);
    StepOutcome<T> o;
    if (m.has_position) o = correct(Vec2T<T>(m.z.cast<T>()), R, gate);
    report(p);
    ++(mu_[kCt] > mu_[kCv] ? stats.ct : stats.cv);
    return o;
  }

  void accepted(const Measurement&, TrackPoint<T>&) {}

  /// -log sum_j c_j N(v_j; 0, S_j) of the last update (without log 2 pi).
  T nll() const { return nll_; }
  /// The mode probabilities [mu_cv, mu_ct].
  const std::array<T, 2>& modes() const { return mu_; }
  const GaussianBelief<T, 5>& mode(Mode j) const { return mode_[j]; }

 private:
  static void pin_straight(GaussianBelief<T, 5>& b) {
    b.x(4) = T(0);
    b.P.row(4).setZero();
    b.P.col(4).setZero();
  }

  // Step 1, and mu = c. c_j >= pi_s > 0 for dt > 0, so the weights exist.
  void mix(double dt) {
    const double s = -0.5 * std::expm1(dt * log_persistence_), stay = 1 - s;
    const T c_cv = T(stay) * mu_[kCv] + T(s) * mu_[kCt];
    const T c_ct = T(s) * mu_[kCv] + T(stay) * mu_[kCt];
    const GaussianBelief<T, 5> cv = mode_[kCv], ct = mode_[kCt];
    mode_[kCv] = mixture(cv, T(stay) * mu_[kCv] / c_cv, ct, T(s) * mu_[kCt] / c_cv);
    mode_[kCt] = mixture(cv, T(s) * mu_[kCv] / c_ct, ct, T(stay) * mu_[kCt] / c_ct);
    mu_ = {c_cv, c_ct};
  }

  // Step 3; on Gated and Failed the modes keep their predictions.
  StepOutcome<T> correct(const Vec2T<T>& z, const Mat2T<T>& R, double gate) {
    using std::exp;
    using std::isfinite;
    using std::log;
    StepOutcome<T> o = screen(estimate(), z, R, gate);
    if (o.result != StepResult::Updated) return o;
    std::array<Innovation<T>, 2> in;
    std::array<T, 2> l;  // log c_j L_j
    for (int j = 0; j < 2; ++j) {
      in[j] = innovation(mode_[j], z, R);
      if (!in[j].ok || !isfinite(in[j].nis)) {
        o.result = StepResult::Failed;
        return o;
      }
      l[j] = log(mu_[j]) - neg_log_likelihood(in[j]);
    }
    const T top = l[0] > l[1] ? l[0] : l[1];
    const T log_sum = top + log(exp(l[0] - top) + exp(l[1] - top));
    nll_ = -log_sum;
    for (int j = 0; j < 2; ++j) {
      mu_[j] = exp(l[j] - log_sum);
      update(mode_[j], in[j], R);
    }
    return o;
  }

  GaussianBelief<T, 5> estimate() const {
    return mixture(mode_[kCv], mu_[kCv], mode_[kCt], mu_[kCt]);
  }

  void report(TrackPoint<T>& p) const {
    const GaussianBelief<T, 5> e = estimate();
    p.belief = e.position();
    describe_motion(Vec2T<T>(e.x.template head<2>()), Vec2T<T>(e.x.template segment<2>(2)), e.x(4),
                    min_turn_rate_, p.model);
    p.modes = Vec2T<T>(mu_[kCv], mu_[kCt]);
  }

  NoiseModel<T> noise_;
  double log_persistence_;  // log(2p - 1): the chain's decay rate per second
  double min_turn_rate_;
  std::array<GaussianBelief<T, 5>, 2> mode_;
  std::array<T, 2> mu_{T(0.5), T(0.5)};
  T nll_ = T(0);
};

}  // namespace tsp
