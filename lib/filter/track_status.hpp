#pragma once
// What the tracker did at one log row, and why it restarted: the enums and
// their names in track.csv's status, reset and gate columns, in one place, for
// the writer and every reader of the run folder.

#include <optional>
#include <string_view>

namespace tsp {

/// What happened at one log row.
enum class TrackStatus : unsigned char {
  Updated,    ///< propagated and corrected by the measurement
  Predicted,  ///< no measurement at this row: propagated only
  Gated,      ///< the measurement failed the NIS gate: propagated only
  Reset,      ///< (re)started from this measurement: first fix, after a gap,
              ///< after too long gated, or after numerical trouble
  Lost,       ///< no fix for longer than max_gap: no estimate
};

enum class ResetCause : unsigned char { None, FirstFix, Gap, Gated, Numerical };

/// Which gate rejected the row's fix (filter/gate.hpp).
enum class GateKind : unsigned char {
  None,   ///< none did (or the row had no fix)
  Nis,    ///< the NIS gate
  Speed,  ///< farther than max-speed allows from the last accepted state
  Fence,  ///< outside the geofence
};

/// "updated", "predicted", "gated", "reset", "lost".
const char* to_string(TrackStatus s);
/// "" (None), "first-fix", "gap", "gated", "numerical".
const char* to_string(ResetCause c);
/// "" (None), "nis", "speed", "fence".
const char* to_string(GateKind g);

/// The inverse of to_string; nothing for any other text.
std::optional<TrackStatus> parse_track_status(std::string_view name);
std::optional<ResetCause> parse_reset_cause(std::string_view name);
std::optional<GateKind> parse_gate_kind(std::string_view name);

/// The names in order, for messages ("updated, predicted, gated, reset, lost").
const char* track_status_names();
const char* reset_cause_names();
const char* gate_kind_names();

}  // namespace tsp
