#pragma once
// track.csv of a tsp-filter run folder, written and read in one place: one
// row per log row, `t,pe,pn,p_ee,p_en,p_nn,status,reset,innov_e,innov_n,
// nis,model,speed,heading_e,heading_n,turn_rate,centre_e,centre_n,radius`
// (README, "tsp-filter").
//
//   CsvWriter w;
//   w.header(kTrackColumns);
//   write_track_row(w, tracker.step(m));                 // per log row
//   const std::vector<TrackRow> rows = parse_track_csv(w.str(), "track.csv");
//
// Positions, innovations and the model's quantities have 6 decimals (1 um:
// far below any position noise); the covariance is written exactly (shortest
// round-trip form), as NEES needs it. A lost row has empty cells.

#include <string>
#include <string_view>
#include <vector>

#include "core/types.hpp"
#include "filter/track_status.hpp"
#include "filter/tracker.hpp"
#include "io/csv_writer.hpp"

namespace tsp {

/// The header of track.csv, comma separated.
extern const char* const kTrackColumns;

/// Appends the row of `p` to `w`.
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
  bool has_estimate() const { return status != TrackStatus::Lost && x.allFinite(); }
};

/// Parses the text of track.csv (`name` for messages). Needs the columns
/// t,pe,pn,p_ee,p_en,p_nn,status (reset, innov_e, innov_n, nis optional),
/// times strictly increasing, known status and reset names, numbers in the
/// one grammar of CsvReader. Throws InputError "name:line:col: ...".
std::vector<TrackRow> parse_track_csv(std::string_view text, const std::string& name);

}  // namespace tsp
