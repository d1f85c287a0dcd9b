#include "prediction/prediction.hpp"

namespace tsp {

namespace {
constexpr PredictorKind kNames[] = {PredictorKind::Paper, PredictorKind::ConstantVelocity,
                                    PredictorKind::ConstantTurn, PredictorKind::Lap,
                                    PredictorKind::Auto};
}  // namespace

const char* to_string(PredictorKind k) {
  switch (k) {
    case PredictorKind::Paper:
      return "paper";
    case PredictorKind::ConstantVelocity:
      return "cv";
    case PredictorKind::ConstantTurn:
      return "ct";
    case PredictorKind::Lap:
      return "lap";
    case PredictorKind::Auto:
      return "auto";
  }
  return "?";
}

std::optional<PredictorKind> parse_predictor(std::string_view name) {
  for (PredictorKind k : kNames)
    if (name == to_string(k)) return k;
  return std::nullopt;
}

}  // namespace tsp
