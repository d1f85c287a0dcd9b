#include "prediction/ledger.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>

#include "core/interpolation.hpp"

namespace tsp {

namespace {

// Columns: along and across the direction of travel `h` (unit).
Mat2 frame(const Vec2& h) {
  Mat2 F;
  F << h.x(), -h.y(), h.y(), h.x();
  return F;
}

// The nearest positive semi-definite matrix, eigenvalues at least `floor`.
Mat2 at_least(const Mat2& M, double floor) {
  const Eigen::SelfAdjointEigenSolver<Mat2> es(0.5 * (M + M.transpose()));
  const Vec2 d = es.eigenvalues().cwiseMax(floor);
  return es.eigenvectors() * d.asDiagonal() * es.eigenvectors().transpose();
}

}  // namespace

PredictionLedger::PredictionLedger(std::vector<double> horizons, double memory)
    : horizons_(std::move(horizons)), decay_(1.0 - 1.0 / std::max(memory, 1.0)) {
  for (std::size_t s = 0; s < kSources; ++s) {
    pending_[s].resize(horizons_.size());
    stats_[s].resize(horizons_.size());
  }
}

void PredictionLedger::record(PredictorKind source, std::size_t k, double t,
                              const ModelPrediction& m) {
  pending_[static_cast<std::size_t>(source)][k].push_back({t + horizons_[k], m.x, m.heading});
}

void PredictionLedger::score(Stats& st, const Pending& p, const Vec2& z, const Mat2& R) {
  const Mat2 F = frame(p.heading);
  const Vec2 e = F.transpose() * (p.x - z);
  st.w = decay_ * st.w + 1;
  st.se = decay_ * st.se + e.squaredNorm();
  st.S = decay_ * st.S + e * e.transpose();
  st.R = decay_ * st.R + F.transpose() * R * F;
}

void PredictionLedger::measure(double t, const Vec2& z, const Mat2& R) {
  for (std::size_t s = 0; s < kSources; ++s)
    for (std::size_t k = 0; k < horizons_.size(); ++k) {
      std::deque<Pending>& q = pending_[s][k];
      while (!q.empty() && q.front().t_target <= t) {
        const Pending& p = q.front();
        if (have_last_ && t_last_ <= p.t_target && t - t_last_ <= max_interval)
          score(stats_[s][k], p, t > t_last_ ? interpolate(t_last_, z_last_, t, z, p.t_target) : z,
                R);
        q.pop_front();
      }
    }
  have_last_ = true;
  t_last_ = t;
  z_last_ = z;
}

double PredictionLedger::mse(PredictorKind source, std::size_t k) const {
  const Stats& st = stats(source, k);
  return st.w > 0 ? st.se / st.w : 0.0;
}

Mat2 PredictionLedger::calibrated(PredictorKind source, std::size_t k,
                                  const ModelPrediction& m) const {
  const Stats& st = stats(source, k);
  if (!(st.w > 0)) return m.P;
  const Mat2 F = frame(m.heading);
  const Mat2 model = F.transpose() * m.P * F;
  // The errors' covariance less the measurements' share; never below a
  // hundredth of the model's (a run of lucky predictions is not certainty).
  const Mat2 errors = at_least((st.S - st.R) / st.w, 1e-2 * model.trace() / 2 + 1e-9);
  const Mat2 blend = (st.w * errors + prior_weight * model) / (st.w + prior_weight);
  return F * blend * F.transpose();
}

}  // namespace tsp
