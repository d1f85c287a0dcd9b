#pragma once
// smoothed.csv of a tsp-filter run folder (tsp-filter --smooth), written
// and read in one place: one row per log row, `t,pe,pn,p_ee,p_en,p_nn`, the
// RTS-smoothed position and its covariance (pipeline/smooth_run.hpp), in
// track.csv's number forms (6 decimals, the covariance exact). A lost row
// has empty cells.
//
//   CsvWriter w;
//   w.header(kSmoothedColumns);
//   for (const SmoothedPoint& p : smooth_track(log, settings)) write_smoothed_row(w, p);
//   const std::vector<SmoothedPoint> rows = parse_smoothed_csv(w.str(), "smoothed.csv");

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "io/csv_writer.hpp"
#include "pipeline/smooth_run.hpp"

namespace tsp {

extern const char* const kSmoothedColumns;

/// The whole file.
std::string smoothed_csv(const std::vector<SmoothedPoint>& points);

/// Parses the text of smoothed.csv (`name` for messages): the columns of
/// kSmoothedColumns, times strictly increasing. Throws InputError
/// "name:line:col: ...".
std::vector<SmoothedPoint> parse_smoothed_csv(std::string_view text, const std::string& name);
/// The same, read from `file` a chunk at a time (its text never held whole).
std::vector<SmoothedPoint> read_smoothed_csv(const std::filesystem::path& file);

}  // namespace tsp
