#pragma once
// The model bank as state models of the Tracker (tracker.hpp), and the one
// place that picks the model a run's settings name (`--model`):
//   circle  the paper's filter (circle_model.hpp), the default;
//   cv      constant velocity, linear KF on [pe, pn, ve, vn] (models/cv.hpp);
//   ctrv    constant turn rate and velocity, EKF on [pe, pn, v, psi, omega]
//           (models/ctrv.hpp);
//   imm     the IMM over CV and the coordinated turn (models/imm.hpp).
// Each bank model starts a track at its fix (at rest, flying straight; the
// CTRV sets speed and heading from its second fix), propagates in closed
// form over each row's dt, and takes a fix through the same screen (NIS
// gate, at the Tracker's threshold) as the paper's EKF; the Tracker's policy (gaps, gating,
// restarts) is the same for all. Generic over the scalar: tsp-tune runs them on Jets.
//
//   with_tracker(resolve(settings, log), NoiseModel<double>::from(settings),
//                [&](auto& tracker) {
//                  for (const Measurement& m : log.rows) use(tracker.step(m));
//                });

#include "filter/models/ctrv.hpp"
#include "filter/models/cv.hpp"
#include "filter/models/imm.hpp"
#include "filter/smoother.hpp"
#include "filter/tracker.hpp"

namespace tsp {

/// The CV model's pieces for SingleModel.
template <typename T>
struct CvMotion {
  static constexpr FilterModel kModel = FilterModel::Cv;
  using State = GaussianBelief<T, 4>;
  static State start(const Vec2T<T>& z, const Mat2T<T>& P) { return cv_start(z, P); }
  static void predict(State& b, const T& dt, const NoiseModel<T>& n) {
    cv_predict(b, dt, n.q_accel);
  }
  /// Phi of cv_predict, for the smoother.
  static MatT<T, 4> transition(const State&, const T& dt) {
    MatT<T, 4> F = MatT<T, 4>::Identity();
    F(0, 2) = F(1, 3) = dt;
    return F;
  }
  /// The second fix of a track is an update like any other.
  static void second_fix(State& b, const Innovation<T>& in, const Vec2T<T>&, const Mat2T<T>& R,
                         const Mat2T<T>&, const T&) {
    update(b, in, R);
  }
  static void describe(const State& b, double min_turn_rate, MotionInput<T>& u) {
    describe_motion(Vec2T<T>(b.x.template head<2>()), Vec2T<T>(b.x.template tail<2>()), T(0),
                    min_turn_rate, u);
  }
  static void count(TrackStats& s) { ++s.cv; }
};

/// The CTRV model's pieces for SingleModel.
template <typename T>
struct CtrvMotion {
  static constexpr FilterModel kModel = FilterModel::Ctrv;
  using State = GaussianBelief<T, 5>;
  static State start(const Vec2T<T>& z, const Mat2T<T>& P) { return ctrv_start(z, P); }
  static void predict(State& b, const T& dt, const NoiseModel<T>& n) {
    ctrv_predict(b, dt, n.q_accel, n.q_turn);
  }
  /// The Jacobian of ctrv_predict's step at b, for the smoother.
  static MatT<T, 5> transition(const State& b, const T& dt) { return ctrv_flow(b.x, dt).F; }
  /// Speed and heading from the track's first two fixes (ctrv_two_point).
  static void second_fix(State& b, const Innovation<T>& in, const Vec2T<T>& z, const Mat2T<T>& R,
                         const Mat2T<T>& P_first, const T& elapsed) {
    ctrv_two_point(b, in, z, R, P_first, elapsed);
  }
  static void describe(const State& b, double min_turn_rate, MotionInput<T>& u) {
    using std::cos;
    using std::sin;
    const Vec2T<T> velocity(b.x(2) * cos(b.x(3)), b.x(2) * sin(b.x(3)));
    describe_motion(Vec2T<T>(b.x.template head<2>()), velocity, b.x(4), min_turn_rate, u);
  }
  static void count(TrackStats& s) { ++s.ctrv; }
};

/// A state model of one filter (CV or CTRV) for the Tracker: predict over
/// the row's dt, screen the fix, update (the track's second fix through
/// Motion::second_fix).
template <typename T, typename Motion>
class SingleModel {
 public:
  static constexpr FilterModel kModel = Motion::kModel;

  SingleModel(const ResolvedSettings& rs, const NoiseModel<T>& noise)
      : noise_(noise), min_turn_rate_(rs.settings.min_turn_rate) {}

  void start(const Measurement& m, const Mat2T<T>& R, TrackPoint<T>& p) {
    P_first_ = noise_.P0.isZero() ? R : noise_.P0;
    b_ = Motion::start(Vec2T<T>(m.z.cast<T>()), P_first_);
    t_first_ = m.t;
    awaiting_second_fix_ = true;
    report(p);
  }

  StepOutcome<T> step(const Measurement& m, const Mat2T<T>& R, double dt, double gate,
                      TrackPoint<T>& p, TrackStats& stats) {
    if (record_) recorded_.F = Motion::transition(b_, T(dt));
    Motion::predict(b_, T(dt), noise_);
    if (record_) {
      recorded_.x_prior = b_.x;
      recorded_.P_prior = b_.P;
    }
    Motion::count(stats);
    StepOutcome<T> o;
    if (m.has_position) {
      const Vec2T<T> z = m.z.cast<T>();
      o = screen(b_, z, R, gate);
      last_ = o.innovation;
      if (o.result == StepResult::Updated) {
        if (awaiting_second_fix_)
          Motion::second_fix(b_, o.innovation, z, R, P_first_, T(m.t - t_first_));
        else
          update(b_, o.innovation, R);
      }
    }
    report(p);
    return o;
  }

  void accepted(const Measurement&, TrackPoint<T>&) { awaiting_second_fix_ = false; }

  /// 1/2 (v' S^-1 v + log det S) of the last fix.
  T nll() const { return neg_log_likelihood(last_); }
  const typename Motion::State& belief() const { return b_; }

  /// For the smoother (smoother.hpp): each step's prior and Jacobian, the
  /// whole state.
  static constexpr int kStateSize = decltype(Motion::State::x)::RowsAtCompileTime;
  void record_steps(bool on) { record_ = on; }
  const RecordedStep<T, kStateSize>& recorded() const { return recorded_; }
  const typename Motion::State& state(const TrackPoint<T>&) const { return b_; }

 private:
  void report(TrackPoint<T>& p) const {
    p.belief = b_.position();
    Motion::describe(b_, min_turn_rate_, p.model);
  }

  NoiseModel<T> noise_;
  double min_turn_rate_;
  typename Motion::State b_;
  Mat2T<T> P_first_ = Mat2T<T>::Zero();  // the first fix's position covariance
  double t_first_ = 0;
  bool awaiting_second_fix_ = false;
  Innovation<T> last_;
  bool record_ = false;
  RecordedStep<T, kStateSize> recorded_;
};

template <typename T>
using CvModel = SingleModel<T, CvMotion<T>>;
template <typename T>
using CtrvModel = SingleModel<T, CtrvMotion<T>>;

/// Calls f(tracker) with a Tracker<T, M> of the model `rs.settings.model`
/// names, and returns what f returns (the same type for every model).
template <typename T, typename F>
decltype(auto) with_tracker(const ResolvedSettings& rs, const NoiseModel<T>& noise, F&& f) {
  switch (rs.settings.model) {
    case FilterModel::Cv: {
      Tracker<T, CvModel<T>> tracker(rs, noise);
      return f(tracker);
    }
    case FilterModel::Ctrv: {
      Tracker<T, CtrvModel<T>> tracker(rs, noise);
      return f(tracker);
    }
    case FilterModel::Imm: {
      Tracker<T, ImmModel<T>> tracker(rs, noise);
      return f(tracker);
    }
    case FilterModel::Circle:
      break;
  }
  Tracker<T> tracker(rs, noise);
  return f(tracker);
}

extern template class Tracker<double, CvModel<double>>;
extern template class Tracker<double, CtrvModel<double>>;
extern template class Tracker<double, ImmModel<double>>;

}  // namespace tsp
