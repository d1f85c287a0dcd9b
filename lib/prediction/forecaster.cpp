#include "prediction/forecaster.hpp"

#include <stdexcept>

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
  if (s.predictor == PredictorKind::Auto) {
    for (PredictorKind k :
         {PredictorKind::Paper, PredictorKind::ConstantVelocity, PredictorKind::ConstantTurn})
      members_.push_back(make_predictor(k, s.predictors));
    // Inside auto the lap predictor has no fallback: the local ones are there.
    members_.push_back(std::make_unique<LapPredictor>(s.predictors, nullptr));
  } else {
    members_.push_back(make_predictor(s.predictor, s.predictors));
  }
}

void Forecaster::observe(const TrackSample& s, const Vec2* z, const Mat2& R) {
  for (auto& m : members_)
    m->observe(s);
  if (z) ledger_.measure(s.t, *z, R);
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
    for (const auto& m : members_) {
      ModelPrediction p;
      if (m->ready() && m->predict(horizons_[k], p)) {
        ledger_.record(p.source, k, t, p);
        candidates_.push_back(p);
      }
    }
    if (candidates_.empty()) continue;
    // Auto: the least recent mean squared error among those with a record;
    // before any has one, the first (paper, then cv, ct, lap).
    const ModelPrediction* best = &candidates_.front();
    double best_mse = 0;
    bool scored = false;
    for (const ModelPrediction& c : candidates_) {
      if (ledger_.weight(c.source, k) < s_.min_record) continue;
      const double e = ledger_.mse(c.source, k);
      if (!scored || e < best_mse) best = &c, best_mse = e, scored = true;
    }
    Prediction p;
    p.t = t;
    p.horizon = horizons_[k];
    p.x = best->x;
    p.P = ledger_.calibrated(best->source, k, *best);
    p.source = best->source;
    out.push_back(p);
    ++made_[k][static_cast<std::size_t>(best->source)];
    ++n;
  }
  return n;
}

}  // namespace tsp
