#pragma once
// The local predictors: each fits the last stretch of the filtered track and
// carries the fit forward, knowing nothing of earlier laps.
// - paper: the rotation of successive differences (eq. 4-8) over the
//   observation window, propagated at constant speed and turn rate (eq. 19-21).
// - cv: a straight line through the window by least squares, x(H) = x0 + v H.
// - ct: a quadratic through the window by least squares; its velocity v and
//   acceleration a at now give the speed |v| and the turn rate
//   w = (v x a) / |v|^2, propagated as a constant turn (CTRV).
// The model covariance is the fit's own extrapolation variance (from its
// residuals) plus the filter's process noise over the horizon, P + Q H.

#include <deque>

#include "prediction/centered_fit.hpp"
#include "prediction/predictor.hpp"
#include "prediction/track_predictor.hpp"

namespace tsp {

class PaperPredictor : public TrackPredictor {
 public:
  explicit PaperPredictor(const PredictorSettings& s) : s_(s), fit_(s.observer) {}
  PredictorKind kind() const override { return PredictorKind::Paper; }
  void observe(const TrackSample& s) override;
  bool ready() const override { return ready_; }
  bool predict(double horizon, ModelPrediction& m) const override;

 private:
  PredictorSettings s_;
  Predictor<double> fit_;
  MotionInput<double> u_;
  Mat2 P_ = Mat2::Zero();
  bool ready_ = false;
};

/// A least-squares polynomial in time through the window of filtered
/// positions ending now, of degree 1 (cv) or 2 (ct), in running sums.
class WindowFit {
 public:
  WindowFit(int degree, double window) : degree_(degree), window_(window) {}
  void observe(const TrackSample& s);
  /// Enough positions over enough time for a fit.
  bool ready() const { return ready_; }
  /// The fit at the latest row, solved on first use after each row (a row
  /// not predicted from costs no solve); false when it cannot be solved.
  bool solve() const;
  Vec2 position() const { return fit_.b[0]; }          ///< at now [m]
  Vec2 velocity() const { return fit_.b[1]; }          ///< [m/s]
  Vec2 acceleration() const { return 2 * fit_.b[2]; }  ///< [m/s^2], degree 2
  /// Variance per axis of the fit extrapolated `h` seconds ahead [m^2].
  double variance_at(double h) const;

 private:
  struct Stamped {
    double t;
    Vec2 x;
  };
  void resum();
  int degree_;
  double window_;
  std::deque<Stamped> pts_;
  QuadraticSums sums_;
  std::size_t since_resum_ = 0;
  mutable QuadraticFit fit_;
  mutable double sigma2_ = 0;  ///< residual variance per axis [m^2]
  mutable bool solved_ = false, solvable_ = false;
  double t_ = 0;  ///< of the latest row
  bool ready_ = false;
};

/// What cv and ct share: the window's least-squares fit, followed row by row.
class WindowFitPredictor : public TrackPredictor {
 public:
  WindowFitPredictor(const PredictorSettings& s, int degree) : s_(s), fit_(degree, s.window) {}
  void observe(const TrackSample& s) override { fit_.observe(s); }
  bool ready() const override { return fit_.ready(); }

 protected:
  PredictorSettings s_;
  WindowFit fit_;
};

class ConstantVelocityPredictor : public WindowFitPredictor {
 public:
  explicit ConstantVelocityPredictor(const PredictorSettings& s) : WindowFitPredictor(s, 1) {}
  PredictorKind kind() const override { return PredictorKind::ConstantVelocity; }
  bool predict(double horizon, ModelPrediction& m) const override;
};

class ConstantTurnPredictor : public WindowFitPredictor {
 public:
  explicit ConstantTurnPredictor(const PredictorSettings& s) : WindowFitPredictor(s, 2) {}
  PredictorKind kind() const override { return PredictorKind::ConstantTurn; }
  bool predict(double horizon, ModelPrediction& m) const override;
};

}  // namespace tsp
