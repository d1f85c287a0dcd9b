#include "prediction/local_predictors.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace tsp {

namespace {

bool observed(TrackStatus s) {
  return s == TrackStatus::Updated || s == TrackStatus::Reset;
}

Vec2 unit_or_x(const Vec2& v) {
  const double n = v.norm();
  return n > 1e-9 ? Vec2(v / n) : Vec2(Vec2::UnitX());
}

}  // namespace

// ------------------------------------------------------------------ paper

void PaperPredictor::observe(const TrackSample& s) {
  ready_ = fit_.follow(s.status, s.t, s.x, u_);
  if (observed(s.status)) P_ = s.P;
}

bool PaperPredictor::predict(double horizon, ModelPrediction& m) const {
  m.x = fit_.predict(u_, horizon);
  m.P = P_ + s_.Q * horizon;
  m.source = PredictorKind::Paper;
  m.heading = u_.heading;
  return true;
}

// ------------------------------------------------------------------ window fit

void WindowFit::observe(const TrackSample& s) {
  if (s.status == TrackStatus::Reset) pts_.clear();
  if (!observed(s.status)) {
    ready_ = false;
    return;
  }
  pts_.push_back({s.t, s.x});
  while (pts_.front().t < s.t - window_)
    pts_.pop_front();
  fit();
}

void WindowFit::fit() {
  ready_ = false;
  const std::size_t n = pts_.size();
  const int p = degree_ + 1;
  // A line needs a few points, a quadratic more, and both a span of time.
  if (n < static_cast<std::size_t>(2 * p) || pts_.back().t - pts_.front().t < 0.25 * window_)
    return;
  const double now = pts_.back().t;
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Matrix<double, 3, 2> rhs = Eigen::Matrix<double, 3, 2>::Zero();
  for (const Stamped& q : pts_) {
    const double tau = q.t - now;
    const Eigen::Vector3d row(1, tau, tau * tau);
    for (int i = 0; i < p; ++i) {
      for (int j = 0; j < p; ++j)
        A(i, j) += row(i) * row(j);
      rhs.row(i) += row(i) * q.x.transpose();
    }
  }
  if (p == 2) A(2, 2) = 1;  // the unused quadratic term: an identity block
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(A);
  if (ldlt.info() != Eigen::Success) return;
  const Eigen::Matrix<double, 3, 2> b = ldlt.solve(rhs);
  for (int i = 0; i < 3; ++i)
    b_[i] = i < p ? Vec2(b.row(i).transpose()) : Vec2(Vec2::Zero());
  double rss = 0;
  for (const Stamped& q : pts_) {
    const double tau = q.t - now;
    rss += (q.x - (b_[0] + tau * b_[1] + tau * tau * b_[2])).squaredNorm();
  }
  const double sigma2 = rss / (2.0 * static_cast<double>(n - static_cast<std::size_t>(p)));
  cov_ = sigma2 * ldlt.solve(Eigen::Matrix3d::Identity());
  if (p == 2) cov_.row(2).setZero(), cov_.col(2).setZero();
  ready_ = b.allFinite();
}

double WindowFit::variance_at(double h) const {
  const Eigen::Vector3d g(1, h, h * h);
  return g.dot(cov_ * g);
}

// ------------------------------------------------------------------ cv

void ConstantVelocityPredictor::observe(const TrackSample& s) {
  fit_.observe(s);
  ready_ = fit_.ready();
}

bool ConstantVelocityPredictor::predict(double horizon, ModelPrediction& m) const {
  m.x = fit_.position() + horizon * fit_.velocity();
  m.P = Mat2::Identity() * fit_.variance_at(horizon) + s_.Q * horizon;
  m.source = PredictorKind::ConstantVelocity;
  m.heading = unit_or_x(fit_.velocity());
  return true;
}

// ------------------------------------------------------------------ ct

void ConstantTurnPredictor::observe(const TrackSample& s) {
  fit_.observe(s);
  ready_ = fit_.ready();
}

bool ConstantTurnPredictor::predict(double horizon, ModelPrediction& m) const {
  const Vec2 v = fit_.velocity(), a = fit_.acceleration();
  const double speed = v.norm();
  m.heading = unit_or_x(v);
  if (speed > 1e-6) {
    // A quadratic's turn rate is noisy where the target barely moves:
    // bounded by what a target turning at 1 g could do.
    const double w = std::clamp((v.x() * a.y() - v.y() * a.x()) / (speed * speed),
                                -9.81 / std::max(speed, 1.0), 9.81 / std::max(speed, 1.0));
    m.x = propagate_turn(fit_.position(), m.heading, speed, w, horizon);
  } else {
    m.x = fit_.position();
  }
  m.P = Mat2::Identity() * fit_.variance_at(horizon) + s_.Q * horizon;
  m.source = PredictorKind::ConstantTurn;
  return true;
}

}  // namespace tsp
