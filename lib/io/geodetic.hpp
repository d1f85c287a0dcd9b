#pragma once
// Latitude, longitude and altitude into the local east-north-up metres the
// filter works in: GeographicLib's LocalCartesian (WGS84) around an origin,
// the first fix of the log or one the user gives (--origin LAT,LON[,ALT]).
// A reader checks the ranges where it knows the file, line and column, then
// turns the whole log at once:
//
//   GeodeticOrigin o = parse_origin("origin", "47.397742,8.545594,488");
//   // log.rows[i].z = (lon, lat) in degrees, log.up[i] = altitude [m]
//   to_local_enu(log, o, "lat,lon,alt");  // z, up now in metres; a note says the origin

#include <optional>
#include <string>
#include <string_view>

#include "core/measurement.hpp"

namespace tsp {

/// Where the local frame's axes start: degrees, and metres above the
/// WGS84 ellipsoid. `has_alt` false: the altitude of the first fix (0 when
/// the log has none).
struct GeodeticOrigin {
  double lat = 0, lon = 0, alt = 0;
  bool has_alt = false;
};

/// The ranges a latitude and a longitude must lie in (longitude: either
/// -180..180 or 0..360, as loggers write it).
constexpr double kMaxLatitude = 90.0, kMinLongitude = -180.0, kMaxLongitude = 360.0;

/// "LAT,LON" or "LAT,LON,ALT" into an origin; throws ConfigError starting
/// with `key` when it is not two or three finite numbers in range.
GeodeticOrigin parse_origin(std::string_view key, std::string_view text);
/// The text parse_origin reads back ("47.397742,8.545594,488").
std::string origin_text(const GeodeticOrigin& o);

/// Empty when `v` is a valid latitude (longitude), else what is wrong
/// ("latitude 91 is outside [-90, 90] degrees"), for a reader's message.
std::string latitude_problem(double v);
std::string longitude_problem(double v);

/// Turns `log` read as geodetic (each row's z = (lon, lat) in degrees, `up`
/// the altitudes in metres or empty) into local east-north-up metres around
/// `origin`, or around the first row with a position when none is given.
/// Rows without a position stay gap rows; a NaN altitude stays NaN (its row
/// is turned at the origin's altitude). Sets log.geodetic_origin and adds a
/// note naming `what` (the columns or fields read) and the origin.
void to_local_enu(PositionLog& log, const std::optional<GeodeticOrigin>& origin,
                  const std::string& what);

}  // namespace tsp
