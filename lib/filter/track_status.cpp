#include "filter/track_status.hpp"

namespace tsp {

namespace {
constexpr TrackStatus kStatuses[] = {TrackStatus::Updated, TrackStatus::Predicted,
                                     TrackStatus::Gated, TrackStatus::Reset, TrackStatus::Lost};
constexpr ResetCause kCauses[] = {ResetCause::None, ResetCause::FirstFix, ResetCause::Gap,
                                  ResetCause::Gated, ResetCause::Numerical};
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

const char* track_status_names() {
  return "updated, predicted, gated, reset, lost";
}

const char* reset_cause_names() {
  return "first-fix, gap, gated, numerical";
}

}  // namespace tsp
