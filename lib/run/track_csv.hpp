#pragma once
// track.csv of a tsp-filter run folder, written and read in one place: one
// row per log row, `t,pe,pn,p_ee,p_en,p_nn,status,reset,innov_e,innov_n,
// nis,gate_ratio,gate,model,speed,heading_e,heading_n,turn_rate,centre_e,
// centre_n,radius`
// (README, "tsp-filter"); the model bank's runs (cv, ctrv, imm) add
// `mode_cv,mode_ct` at the end, the IMM's mode probabilities (empty for cv
// and ctrv), so that the paper's files stay as they were.
//
//   CsvWriter w;
//   w.header(track_header(settings.model));
//   write_track_row(w, tracker.step(m));                 // per log row
//   const std::vector<TrackRow> rows = parse_track_csv(w.str(), "track.csv");
//
// Positions, innovations and the model's quantities have 6 decimals (1 um:
// far below any position noise); the covariance is written exactly (shortest
// round-trip form), as NEES needs it. A lost row has empty cells.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/types.hpp"
#include "filter/track_status.hpp"
#include "filter/tracker.hpp"
#include "io/csv_writer.hpp"

namespace tsp {

/// The header of track.csv, comma separated: the paper's columns...
extern const char* const kTrackColumns;
/// ... and the model bank's two after them.
extern const char* const kModeColumns;
/// The header of a run with `model`.
std::string track_header(FilterModel model);

/// Appends the row of `p` to `w` (with the mode columns unless p.filter is circle).
void write_track_row(CsvWriter& w, const TrackPoint<double>& p);

/// One row of track.csv read back. Lost rows and the cells a row leaves
/// empty are NaN.
struct TrackRow {
  double t = 0;
  Vec2 x = Vec2::Zero();  ///< filtered position [m]
  Mat2 P = Mat2::Zero();  ///< its covariance [m^2]
  TrackStatus status = TrackStatus::Lost;
  ResetCause reset = ResetCause::None;
  Vec2 innovation = Vec2::Zero();  ///< [m]
  double nis = 0;
  double gate_ratio = 0;           ///< nis / the NIS gate's threshold; NaN where empty or absent
  GateKind gate = GateKind::None;  ///< which gate rejected the fix
  Vec2 modes = Vec2::Zero();       ///< imm: [mode_cv, mode_ct]; NaN where empty or absent
  bool has_estimate() const { return status != TrackStatus::Lost && x.allFinite(); }
};

/// Parses the text of track.csv (`name` for messages). Needs the columns
/// t,pe,pn,p_ee,p_en,p_nn,status (reset, innov_e, innov_n, nis, gate_ratio, gate, mode_cv,
/// mode_ct optional: files from before the gate columns read as they did), times strictly
/// increasing, known status, reset and gate names, numbers in the
/// one grammar of CsvReader. Throws InputError "name:line:col: ...".
std::vector<TrackRow> parse_track_csv(std::string_view text, const std::string& name);
/// The same, read from `file` a chunk at a time (its text never held whole).
std::vector<TrackRow> read_track_csv(const std::filesystem::path& file);

}  // namespace tsp
