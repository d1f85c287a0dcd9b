#include "filter/track_status.hpp"

namespace tsp {

namespace {
constexpr TrackStatus kStatuses[] = {TrackStatus::Updated, TrackStatus::Predicted,
                                     TrackStatus::Gated, TrackStatus::Reset, TrackStatus::Lost};
constexpr ResetCause kCauses[] = {ResetCause::None, ResetCause::FirstFix, ResetCause::Gap,
                                  ResetCause::Gated, ResetCause::Numerical};
constexpr GateKind kGates[] = {GateKind::None, GateKind::Nis, GateKind::Speed, GateKind::Fence};
}  // namespace

const char* to_string(TrackStatus s) {
  switch (s) {
    case TrackStatus::Updated:
      return "updated";
    case TrackStatus::Predicted:
      return "predicted";
    case TrackStatus::Gated:
      return "gated";
    case TrackStatus::Reset:
      return "reset";
    case TrackStatus::Lost:
      return "lost";
  }
  return "?";
}

const char* to_string(ResetCause c) {
  switch (c) {
    case ResetCause::None:
      return "";
    case ResetCause::FirstFix:
      return "first-fix";
    case ResetCause::Gap:
      return "gap";
    case ResetCause::Gated:
      return "gated";
    case ResetCause::Numerical:
      return "numerical";
  }
  return "?";
}

const char* to_string(GateKind g) {
  switch (g) {
    case GateKind::None:
      return "";
    case GateKind::Nis:
      return "nis";
    case GateKind::Speed:
      return "speed";
    case GateKind::Fence:
      return "fence";
  }
  return "?";
}

std::optional<TrackStatus> parse_track_status(std::string_view name) {
  for (TrackStatus s : kStatuses)
    if (name == to_string(s)) return s;
  return std::nullopt;
}

std::optional<ResetCause> parse_reset_cause(std::string_view name) {
  for (ResetCause c : kCauses)
    if (name == to_string(c)) return c;
  return std::nullopt;
}

std::optional<GateKind> parse_gate_kind(std::string_view name) {
  for (GateKind g : kGates)
    if (name == to_string(g)) return g;
  return std::nullopt;
}

const char* track_status_names() {
  return "updated, predicted, gated, reset, lost";
}

const char* reset_cause_names() {
  return "first-fix, gap, gated, numerical";
}

const char* gate_kind_names() {
  return "nis, speed, fence";
}

}  // namespace tsp
