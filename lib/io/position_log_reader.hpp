#pragma once
// Reads a position log of the data contract (README, "Data contract"):
// CSV, a header row, comma separated (or tab, semicolon, whitespace), '#'
// comment lines; seconds, metres, local east-north-up.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/measurement.hpp"
#include "io/geodetic.hpp"

namespace tsp {

/// Which header names feed which field. An empty name means "use the
/// contract's name and its aliases" (t: time, timestamp; pe: x, east;
/// pn: y, north). A non-empty name replaces the defaults for that field.
/// lat, lon[, alt] (degrees, metres above the WGS84 ellipsoid) stand in for
/// pe, pn[, pu]: the rows are turned into local east-north-up metres around
/// `origin`, or the first fix without one (lib/io/geodetic.hpp).
struct ColumnMap {
  std::string t{}, pe{}, pn{}, pu{}, speed{}, sigma{}, r_ee{}, r_en{}, r_nn{}, truth_pe{},
      truth_pn{}, lat{}, lon{}, alt{};
  /// The local frame's origin for lat, lon columns (and a ULog's); none:
  /// the first fix. Unused by a log in metres.
  std::optional<GeodeticOrigin> origin{};
  /// Header names to skip without complaint.
  std::vector<std::string> ignore{};
  /// Skip every column that is not part of the contract instead of failing.
  bool ignore_unknown = false;
};

/// Parses `text` (the content of the file called `name`, used in messages).
/// Throws InputError "name:line:col: ..." on anything outside the contract:
/// a missing required column, an unknown or duplicated column, a row with the
/// wrong number of fields, a malformed number, NaN or infinity, a negative
/// sigma or a covariance that is not positive definite, an empty file, a
/// header with no rows, timestamps that go backwards or repeat.
/// A row whose pe and pn are both empty is a gap row (has_position = false).
/// Fields are separated by `delimiter` (',', '\t', ';', or ' ' for runs of
/// spaces and tabs; 0: detect_delimiter); a header name in double quotes
/// ("t") is read without them. Times are as written (log_times.hpp scales
/// them); `time_column`, when given, is set to the time's 1-based column.
/// With lat, lon columns: a latitude outside [-90, 90], a longitude outside
/// [-180, 360], or pe/pn/pu columns as well, are errors too.
PositionLog parse_position_log(std::string_view text, const std::string& name,
                               const ColumnMap& map = {}, char delimiter = ',',
                               std::size_t* time_column = nullptr);

/// Reads and parses the file at `path` (InputError if missing/unreadable).
PositionLog read_position_log(const std::string& path, const ColumnMap& map = {});

}  // namespace tsp
