#include "io/geodetic.hpp"

#include <GeographicLib/LocalCartesian.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "io/number_list.hpp"

namespace tsp {

namespace {

// Shortest text that reads back to the same double, so the origin in the
// notes and summary.json converts back exactly.
std::string exact(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  double back = 0;
  for (int digits = 6; digits < 17; ++digits) {
    char shorter[32];
    std::snprintf(shorter, sizeof shorter, "%.*g", digits, v);
    if (std::sscanf(shorter, "%lf", &back) == 1 && back == v) return shorter;
  }
  return buf;
}

}  // namespace

std::string latitude_problem(double v) {
  if (!std::isfinite(v)) return "latitude " + exact(v) + " is not a finite number";
  if (v < -kMaxLatitude || v > kMaxLatitude)
    return "latitude " + exact(v) + " is outside [-90, 90] degrees";
  return {};
}

std::string longitude_problem(double v) {
  if (!std::isfinite(v)) return "longitude " + exact(v) + " is not a finite number";
  if (v < kMinLongitude || v > kMaxLongitude)
    return "longitude " + exact(v) + " is outside [-180, 180] (or [0, 360]) degrees";
  return {};
}

GeodeticOrigin parse_origin(std::string_view key, std::string_view text) {
  const std::string k(key);
  const std::string t(text);
  const std::size_t n = static_cast<std::size_t>(std::count(t.begin(), t.end(), ',')) + 1;
  std::vector<double> v;
  try {
    if (n == 2 || n == 3) v = number_list(k, t, n);
  } catch (const ConfigError&) {
    v.clear();  // the message below says what an origin is
  }
  if (v.size() != 2 && v.size() != 3)
    throw ConfigError(k + ": expected LAT,LON or LAT,LON,ALT (degrees, metres above the WGS84 " +
                      "ellipsoid), got '" + std::string(text) + "'");
  for (const std::string& problem : {latitude_problem(v[0]), longitude_problem(v[1])})
    if (!problem.empty()) throw ConfigError(k + ": " + problem);
  if (v.size() == 3 && !std::isfinite(v[2]))
    throw ConfigError(k + ": altitude " + exact(v[2]) + " is not a finite number");
  return {v[0], v[1], v.size() == 3 ? v[2] : 0.0, v.size() == 3};
}

std::string origin_text(const GeodeticOrigin& o) {
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "," + string.
  std::string s = exact(o.lat);
  s += ',';
  s += exact(o.lon);
  if (o.has_alt) {
    s += ',';
    s += exact(o.alt);
  }
  return s;
}

void to_local_enu(PositionLog& log, const std::optional<GeodeticOrigin>& origin,
                  const std::string& what) {
  const bool has_up = !log.up.empty();
  GeodeticOrigin o;
  std::string whence = "the given origin";
  if (origin) {
    o = *origin;
  } else {
    std::size_t first = 0;
    while (first < log.rows.size() && !log.rows[first].has_position)
      ++first;
    if (first == log.rows.size()) return;  // gap rows only: nothing to place
    o.lat = log.rows[first].z.y();
    o.lon = log.rows[first].z.x();
    whence = "the first fix (t = " + exact(log.rows[first].t) + " s)";
  }
  if (!o.has_alt) {
    // The first fix's altitude, so that up starts near 0.
    o.alt = 0.0;
    for (std::size_t i = 0; has_up && i < log.rows.size(); ++i)
      if (log.rows[i].has_position && std::isfinite(log.up[i])) {
        o.alt = log.up[i];
        break;
      }
    o.has_alt = true;
  }
  const GeographicLib::LocalCartesian frame(o.lat, o.lon, o.alt);
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    Measurement& m = log.rows[i];
    if (!m.has_position) continue;
    const double alt = has_up && std::isfinite(log.up[i]) ? log.up[i] : o.alt;
    double e = 0, n = 0, u = 0;
    frame.Forward(m.z.y(), m.z.x(), alt, e, n, u);
    m.z = Vec2(e, n);
    if (has_up && std::isfinite(log.up[i])) log.up[i] = u;
  }
  // A gap row's altitude has no horizontal place to be turned with.
  for (std::size_t i = 0; has_up && i < log.rows.size(); ++i)
    if (!log.rows[i].has_position) log.up[i] = std::nan("");
  log.geodetic_origin = {o.lat, o.lon, o.alt};
  log.notes.push_back(what + " (degrees, WGS84) -> local east-north-up metres around " + whence +
                      " " + origin_text(o) + " (LAT,LON,ALT; --origin to choose)");
}

}  // namespace tsp
