#pragma once
// The Tracker's state models as test parameters: the paper's and the model
// bank's, with what a test of the shared policy needs to know of each.

#include "filter/model_bank.hpp"

namespace tsp::testing {

struct Circle {
  template <typename T>
  using Model = CircleModel<T>;
  static constexpr bool kExactOnCircles = true;  ///< its model flies a circle exactly
  /// Scales the model's process noise to q.
  template <typename T>
  static void set_process_noise(NoiseModel<T>& n, const T& q) {
    n.Q = Mat2T<T>::Identity() * q;
  }
};

template <typename Tag, bool exact>
struct Bank {
  static constexpr bool kExactOnCircles = exact;
  template <typename T>
  static void set_process_noise(NoiseModel<T>& n, const T& q) {
    n.q_accel = q;
    n.q_turn = q * T(0.1);
  }
};

struct Cv : Bank<Cv, false> {
  template <typename T>
  using Model = CvModel<T>;
};
struct Ctrv : Bank<Ctrv, true> {
  template <typename T>
  using Model = CtrvModel<T>;
};
struct Imm : Bank<Imm, false> {  // its mixture keeps a little of the CV mode
  template <typename T>
  using Model = ImmModel<T>;
};

template <typename Tag, typename T = double>
using TrackerOf = Tracker<T, typename Tag::template Model<T>>;

template <typename Tag>
TrackerOf<Tag> make_tracker(const PositionLog& log, const FilterSettings& s) {
  return TrackerOf<Tag>(resolve(s, log), NoiseModel<double>::from(s));
}

}  // namespace tsp::testing
