#include "prediction/forecaster.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "prediction/lap_predictor.hpp"
#include "prediction/local_predictors.hpp"

namespace tsp {

std::unique_ptr<TrackPredictor> make_predictor(PredictorKind kind, const PredictorSettings& s) {
  switch (kind) {
    case PredictorKind::Paper:
      return std::make_unique<PaperPredictor>(s);
    case PredictorKind::ConstantVelocity:
      return std::make_unique<ConstantVelocityPredictor>(s);
    case PredictorKind::ConstantTurn:
      return std::make_unique<ConstantTurnPredictor>(s);
    case PredictorKind::Lap:
      // Alone, it falls back to the paper's predictor off the known path.
      return std::make_unique<LapPredictor>(s, std::make_unique<PaperPredictor>(s));
    case PredictorKind::Auto:
      break;
  }
  throw std::invalid_argument("make_predictor: auto is a choice among predictors");
}

Forecaster::Forecaster(const ForecastSettings& s, std::vector<double> horizons)
    : s_(s),
      horizons_(std::move(horizons)),
      ledger_(horizons_, s.calibration_memory),
      made_(horizons_.size(), std::array<std::size_t, 5>{}) {
  auto_ = s.predictor == PredictorKind::Auto;
  if (auto_) {
    // Not cv: its record lags the path by the horizon, and on a straight leg
    // it looked best just before each turn (straight-turn-straight, 3 s:
    // 4.85 m with it, 4.24 m without; scripts/bench-predict).
    for (PredictorKind k : {PredictorKind::Paper, PredictorKind::ConstantTurn})
      members_.push_back(make_predictor(k, s.predictors));
    // Inside auto the lap predictor has no fallback: the local ones are there.
    members_.push_back(std::make_unique<LapPredictor>(s.predictors, nullptr));
  } else {
    members_.push_back(make_predictor(s.predictor, s.predictors));
  }
  share_.assign(horizons_.size(), std::vector<double>(members_.size(), 1.0));
}

std::unique_ptr<TrackPredictor> Forecaster::detach_lap() {
  for (auto& m : members_)
    if (m->kind() == PredictorKind::Lap) {
      auto replayed = std::make_unique<ReplayedPredictor>(PredictorKind::Lap, horizons_);
      replayed_ = replayed.get();
      return std::exchange(m, std::move(replayed));
    }
  return nullptr;
}

void Forecaster::replay_lap(bool ready, const ModelPrediction* predictions,
                            const unsigned char* ok) {
  replayed_->replay(ready, predictions, ok);
}

void Forecaster::observe(const TrackSample& s, const Vec2* z, const Mat2& R, bool own_noise) {
  for (auto& m : members_)
    m->observe(s);
  if (z) ledger_.measure(s.t, *z, R, own_noise);
}

bool Forecaster::ready() const {
  for (const auto& m : members_)
    if (m->ready()) return true;
  return false;
}

std::size_t Forecaster::forecast(double t, std::vector<Prediction>& out) {
  std::size_t n = 0;
  for (std::size_t k = 0; k < horizons_.size(); ++k) {
    candidates_.clear();
    member_of_.clear();
    for (std::size_t j = 0; j < members_.size(); ++j) {
      const auto& m = members_[j];
      // A member of auto that weighed nothing last time is asked only when
      // its record is due: another member carries the prediction.
      if (auto_ && share_[k][j] < 1e-4 && !ledger_.due(m->kind(), k, t) &&
          !(m->kind() == PredictorKind::Lap))
        continue;
      ModelPrediction p;
      if (!m->ready() || !m->predict(horizons_[k], p)) continue;
      if (auto_) {
        // A member of auto: its record weighs it; the combination is calibrated.
        ledger_.record(p.source, k, t, p, p.P, false);
      } else {
        const Mat2 P = ledger_.calibrated(p.source, k, p);
        ledger_.record(p.source, k, t, p, P);
        p.P = P;
      }
      candidates_.push_back(p);
      member_of_.push_back(j);
    }
    if (candidates_.empty()) continue;
    Prediction out_k;
    out_k.t = t;
    out_k.horizon = horizons_[k];
    if (!auto_) {
      out_k.x = candidates_.front().x;
      out_k.P = candidates_.front().P;
      out_k.source = candidates_.front().source;
    } else {
      combine(k, t, out_k);
    }
    // P exactly symmetric, as the track's (METHOD.md item 8): the
    // calibration's products round the two off-diagonals apart.
    out_k.P(0, 1) = out_k.P(1, 0) = 0.5 * (out_k.P(0, 1) + out_k.P(1, 0));
    out.push_back(out_k);
    ++made_[k][static_cast<std::size_t>(out_k.source)];
    ++n;
  }
  return n;
}

void Forecaster::combine(std::size_t k, double t, Prediction& out) {
  // Weights 1 / E[e^2]^2: a predictor with a tenth of the others' squared
  // error takes 99% of the weight, two alike share it (and their average
  // beats either where their errors differ).
  double wsum = 0, best_w = -1;
  Vec2 x = Vec2::Zero();
  ModelPrediction combined;
  weights_.clear();
  for (const ModelPrediction& c : candidates_) {
    const double e = std::max(ledger_.expected_mse(c.source, k, c), 1e-12);
    const double w = 1.0 / (e * e);
    weights_.push_back(w);
    x += w * c.x;
    wsum += w;
    if (w > best_w) best_w = w, out.source = c.source, combined.heading = c.heading;
  }
  x /= wsum;
  Mat2 P = Mat2::Zero();
  for (std::size_t i = 0; i < candidates_.size(); ++i) {
    const Vec2 d = candidates_[i].x - x;
    P += (weights_[i] / wsum) * (candidates_[i].P + d * d.transpose());
  }
  for (double& w : share_[k])
    w = 0;
  for (std::size_t i = 0; i < candidates_.size(); ++i)
    share_[k][member_of_[i]] = weights_[i] / wsum;
  combined.x = x;
  combined.P = P;
  combined.source = PredictorKind::Auto;
  // The combination has a record of its own, for its coverage.
  const Mat2 Pc = ledger_.calibrated(PredictorKind::Auto, k, combined);
  ledger_.record(PredictorKind::Auto, k, t, combined, Pc);
  out.x = x;
  out.P = Pc;
}

}  // namespace tsp
