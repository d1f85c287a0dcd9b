#include "prediction/local_predictors.hpp"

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

void WindowFit::resum() {
  sums_.rebase(pts_.empty() ? 0.0 : pts_.back().t);
  for (const Stamped& q : pts_)
    sums_.add(q.t, q.x);
  since_resum_ = 0;
}

void WindowFit::observe(const TrackSample& s) {
  if (s.status == TrackStatus::Reset) {
    pts_.clear();
    resum();
  }
  ready_ = false;
  if (!observed(s.status)) return;
  pts_.push_back({s.t, s.x});
  sums_.add(s.t, s.x);
  while (pts_.front().t < s.t - window_) {
    sums_.remove(pts_.front().t, pts_.front().x);
    pts_.pop_front();
  }
  constexpr std::size_t kResum = 64;
  if (++since_resum_ >= kResum) resum();
  // A line needs a few points, a quadratic more, and both a span of time.
  const std::size_t p = static_cast<std::size_t>(degree_ + 1);
  t_ = s.t;
  solved_ = false;
  ready_ = pts_.size() >= 2 * p && pts_.back().t - pts_.front().t >= 0.25 * window_;
}

bool WindowFit::solve() const {
  if (solved_) return solvable_;
  solved_ = true;
  fit_ = sums_.solve(t_, degree_);
  solvable_ = fit_.ok;
  const std::size_t p = static_cast<std::size_t>(degree_ + 1);
  if (solvable_) sigma2_ = fit_.rss / (2.0 * static_cast<double>(pts_.size() - p));
  return solvable_;
}

double WindowFit::variance_at(double h) const {
  const Eigen::Vector3d g(1, h, degree_ == 2 ? h * h : 0.0);
  return sigma2_ * g.dot(fit_.inverse * g);
}

// ------------------------------------------------------------------ cv

bool ConstantVelocityPredictor::predict(double horizon, ModelPrediction& m) const {
  if (!fit_.solve()) return false;
  m.x = fit_.position() + horizon * fit_.velocity();
  m.P = Mat2::Identity() * fit_.variance_at(horizon) + s_.Q * horizon;
  m.source = PredictorKind::ConstantVelocity;
  m.heading = unit_or_x(fit_.velocity());
  return true;
}

// ------------------------------------------------------------------ ct

bool ConstantTurnPredictor::predict(double horizon, ModelPrediction& m) const {
  if (!fit_.solve()) return false;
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
