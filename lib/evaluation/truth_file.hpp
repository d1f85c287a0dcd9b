#pragma once
// The truth tsp-report scores a run against, from a file of its own: any
// log format (lib/io/log_formats.hpp: the CSV contract in any delimiter, TUM,
// EuRoC ground truth, ULog), with the same time units.

#include <optional>
#include <string>

#include "evaluation/association.hpp"
#include "io/log_formats.hpp"

namespace tsp::eval {

/// Truth positions from a file: a CSV of the log contract, whose
/// truth_pe,truth_pn columns are the truth when present and pe,pn
/// otherwise, a TUM trajectory (recognised by its eight numbers a line), a
/// EuRoC ground truth (its #timestamp header; times in ns) or any other
/// format `reading` names, read with its delimiter and time scale (a
/// doubtful unit is refused with a hint, as for a log). Rows without truth
/// are left out (gaps). A '#' comment above the data that states other
/// units or another frame ("# units: s, ft", "# frame: local NED") is
/// refused. A file in latitude and longitude is placed around
/// `reading.columns.origin` (the run's log's; none: its own first fix, and
/// the path says `geodetic`). Throws InputError (ConfigError for a
/// contradicting scale).
TimedPath read_truth_file(const std::string& path, const LogReadOptions& reading = {});

}  // namespace tsp::eval
