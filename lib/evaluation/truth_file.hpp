#pragma once
// The truth tsp-report scores a run against, from a file of its own: any
// log format (lib/io/log_formats.hpp: the CSV contract, TUM).

#include <optional>
#include <string>

#include "evaluation/association.hpp"
#include "io/geodetic.hpp"

namespace tsp::eval {

/// Truth positions from a file: a CSV of the log contract, whose
/// truth_pe,truth_pn columns are the truth when present and pe,pn
/// otherwise, or a TUM trajectory (recognised by its eight numbers a line).
/// Rows without truth are left out (gaps). A '#' comment above the data
/// that states other units or another frame ("# units: s, ft", "# frame:
/// local NED") is refused. A file in latitude and longitude is placed
/// around `origin` (the run's log's; none: its own first fix, and the path
/// says `geodetic`). Throws InputError.
TimedPath read_truth_file(const std::string& path,
                          const std::optional<GeodeticOrigin>& origin = std::nullopt);

}  // namespace tsp::eval
