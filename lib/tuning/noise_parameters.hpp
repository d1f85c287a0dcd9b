#pragma once
// The noise the tuner estimates, as an unconstrained parameter vector that
// keeps Q and R positive definite for every value a solver may try.
//
// Each of Q and R is M = L L^T with the lower Cholesky factor
//   L = [exp(a) 0; c exp(b)],  so  M = [e^2a, c e^a; c e^a, c^2 + e^2b].
// Diagonal M has c = 0: a and b are the logs of the standard deviations,
// M = diag(e^2a, e^2b). Slots a solver does not move keep the value of the
// starting settings.
//
// An isotropic Q (the tuner's default) is q I, as the defaults' match gives:
// one slot, q_ee, also stands for q_nn (c = 0). A per-axis Q fitted to a
// log whose first half flies mostly east learns "no process noise north"
// (measured on data/straight_turn_straight: q_ee 0.83, q_nn 0.024, q_nn
// flat), which a turn north then pays for.
//
// The model bank (cv, ctrv, imm) has scalar PSDs instead of Q: q-accel and
// q-turn, each q = exp(2 a) (a the log of its square root, as for the
// diagonal of Q), and the same R.
//
// P0 (tsp-tune --tune-p0) is diagonal, P0 = diag(e^2a, e^2b); its slots
// start from R's diagonal where the settings' P0 is zero (the first fix's R).

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "filter/settings.hpp"
#include "filter/tracker.hpp"

namespace tsp::tuning {

/// The slots of the parameter vector, in this order.
enum NoiseSlot : int {
  kQee = 0,
  kQnn,
  kQen,
  kRee,
  kRnn,
  kRen,
  kQaccel,
  kQturn,
  kP0ee,
  kP0nn,
  kSlots
};

/// The slot's name as the table and the warnings give it ("q_ee", "r_nn", "p0_ee").
inline const char* slot_name(int slot) {
  static const char* const names[kSlots] = {"q_ee", "q_nn",    "q_en",   "r_ee",  "r_nn",
                                            "r_en", "q_accel", "q_turn", "p0_ee", "p0_nn"};
  return names[slot];
}
/// A slot that is the log of a standard deviation (variance e^2a), not a
/// Cholesky factor's off-diagonal.
inline bool is_log_sd(int slot) {
  return slot != kQen && slot != kRen;
}
/// The slots of the process noise: Q, or the model bank's PSDs.
inline bool is_process_noise(int slot) {
  return slot == kQee || slot == kQnn || slot == kQen || slot == kQaccel || slot == kQturn;
}

/// Which slots are tuned; the others stay at the starting values.
struct NoiseParameters {
  std::array<bool, kSlots> free{true, true, false, true, true, false, false, false, false, false};
  /// Q = q I: q_nn (and q_en) follow q_ee's slot instead of their own.
  bool isotropic_q = false;

  /// Diagonal Q and R (the default), or full 2x2 ones.
  static NoiseParameters for_matrices(bool tune_q, bool tune_r, bool full) {
    NoiseParameters p;
    p.free = {tune_q,         tune_q, tune_q && full, tune_r, tune_r,
              tune_r && full, false,  false,          false,  false};
    return p;
  }
  /// The noise of `model`: Q (for_matrices) for circle; q-accel, and q-turn
  /// for ctrv and imm, in Q's place for the model bank.
  static NoiseParameters for_model(FilterModel model, bool tune_q, bool tune_r, bool full) {
    if (model == FilterModel::Circle) return for_matrices(tune_q, tune_r, full);
    NoiseParameters p = for_matrices(false, tune_r, full);
    p.free[kQaccel] = tune_q;
    p.free[kQturn] = tune_q && (model == FilterModel::Ctrv || model == FilterModel::Imm);
    return p;
  }
  /// The same with Q = q I: one slot, q_ee, for both axes (circle only; the
  /// model bank's q-accel is a scalar already).
  NoiseParameters with_isotropic_q() const {
    NoiseParameters p = *this;
    if (!p.free[kQee]) return p;
    p.isotropic_q = true;
    p.free[kQnn] = p.free[kQen] = false;
    return p;
  }
  /// The same with P0's diagonal free too (tsp-tune --tune-p0).
  NoiseParameters with_p0() const {
    NoiseParameters p = *this;
    p.free[kP0ee] = p.free[kP0nn] = true;
    return p;
  }
  bool tunes_p0() const { return free[kP0ee] || free[kP0nn]; }
  int count() const {
    int n = 0;
    for (bool f : free)
      n += f;
    return n;
  }
};

/// Cholesky slots [a, b, c] of a symmetric PSD M; variances below `floor`
/// are raised to it, so that a zero starting Q still has a finite log.
inline std::array<double, 3> cholesky_slots(const Mat2& M, double floor = 1e-8) {
  const double l00 = std::sqrt(std::max(M(0, 0), floor));
  const double c = M(0, 1) / l00;
  const double l11 = std::sqrt(std::max(M(1, 1) - c * c, floor));
  return {std::log(l00), std::log(l11), c};
}

/// M = L L^T from the slots [a, b, c].
template <typename T>
Mat2T<T> from_cholesky(const T& a, const T& b, const T& c) {
  using std::exp;
  const T l00 = exp(a), l11 = exp(b);
  Mat2T<T> M;
  M(0, 0) = l00 * l00;
  M(0, 1) = M(1, 0) = c * l00;
  M(1, 1) = c * c + l11 * l11;
  return M;
}

/// All slots of the starting settings.
inline std::array<double, kSlots> all_slots(const FilterSettings& s, double floor = 1e-8) {
  const auto q = cholesky_slots(s.Q), r = cholesky_slots(s.R);
  const auto log_sd = [&](double psd) { return 0.5 * std::log(std::max(psd, floor)); };
  const Mat2& P0 = s.P0.isZero() ? s.R : s.P0;  // zero: the first fix's R
  return {q[0],
          q[1],
          q[2],
          r[0],
          r[1],
          r[2],
          log_sd(s.q_accel),
          log_sd(s.q_turn),
          log_sd(P0(0, 0)),
          log_sd(P0(1, 1))};
}

/// The free slots of `s`, in slot order: the solver's starting point.
inline std::vector<double> initial_parameters(const NoiseParameters& p, const FilterSettings& s) {
  const auto all = all_slots(s);
  std::vector<double> theta;
  for (int i = 0; i < kSlots; ++i)
    if (p.free[i]) theta.push_back(all[i]);
  return theta;
}

/// The noise model for the free parameters `theta` (p.count() of them),
/// the other slots taken from `fixed` (all of them); P0 zero (the first
/// fix's R) unless its slots are free.
template <typename T>
NoiseModel<T> noise_model(const NoiseParameters& p, const std::array<double, kSlots>& fixed,
                          const T* theta) {
  using std::exp;
  std::array<T, kSlots> v;
  for (int i = 0, k = 0; i < kSlots; ++i)
    v[i] = p.free[i] ? theta[k++] : T(fixed[i]);
  if (p.isotropic_q) v[kQnn] = v[kQee], v[kQen] = T(0);
  NoiseModel<T> n;
  n.Q = from_cholesky(v[kQee], v[kQnn], v[kQen]);
  n.R = from_cholesky(v[kRee], v[kRnn], v[kRen]);
  n.P0.setZero();
  if (p.tunes_p0()) {
    n.P0(0, 0) = exp(T(2) * v[kP0ee]);
    n.P0(1, 1) = exp(T(2) * v[kP0nn]);
  }
  n.q_accel = exp(T(2) * v[kQaccel]);
  n.q_turn = exp(T(2) * v[kQturn]);
  return n;
}

/// `s` with Q, R (and q-accel, q-turn) set from the free parameters
/// `theta`; a matrix or PSD without a free slot stays exactly as it was
/// (exp(log(x)) need not be x).
inline FilterSettings with_noise(const NoiseParameters& p, const FilterSettings& s,
                                 const std::vector<double>& theta) {
  const NoiseModel<double> n = noise_model(p, all_slots(s), theta.data());
  FilterSettings out = s;
  if (p.free[kQee] || p.free[kQnn] || p.free[kQen]) out.Q = n.Q;
  if (p.free[kRee] || p.free[kRnn] || p.free[kRen]) out.R = n.R;
  if (p.free[kQaccel]) out.q_accel = n.q_accel;
  if (p.free[kQturn]) out.q_turn = n.q_turn;
  if (p.tunes_p0()) out.P0 = n.P0;
  return out;
}

}  // namespace tsp::tuning
