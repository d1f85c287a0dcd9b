// Latitude, longitude and altitude columns into local east-north-up metres,
// checked against computations of the test's own: the tangent plane with
// WGS84's radii of curvature for 100 m steps (good to a few millimetres
// there), the exact ECEF-to-ENU rotation for a point 10 km off, and the
// origin itself at 0; the origin flag; the errors, word for word.
#include "io/geodetic.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "core/error.hpp"
#include "io/position_log_reader.hpp"

namespace tsp {
namespace {

constexpr const char* kName = "gps.csv";
constexpr double kA = 6378137.0, kF = 1 / 298.257223563, kE2 = kF * (2 - kF);  // WGS84
constexpr double kDeg = std::numbers::pi / 180;
// PX4's SITL home (Zurich), above the ellipsoid.
constexpr double kLat0 = 47.3977419, kLon0 = 8.5455938, kAlt0 = 488.0;

// Radii of curvature at latitude `lat` [deg]: prime vertical and meridian.
double r_n(double lat) {
  const double s = std::sin(lat * kDeg);
  return kA / std::sqrt(1 - kE2 * s * s);
}
double r_m(double lat) {
  const double s = std::sin(lat * kDeg);
  return kA * (1 - kE2) / std::pow(1 - kE2 * s * s, 1.5);
}

struct Enu {
  double e, n, u;
};

// The exact local east-north-up of (lat, lon, alt) around (lat0, lon0,
// alt0): both to earth-centred coordinates, the difference rotated.
Enu exact_enu(double lat, double lon, double alt, double lat0, double lon0, double alt0) {
  const auto ecef = [](double la, double lo, double h, double out[3]) {
    const double n = r_n(la);
    out[0] = (n + h) * std::cos(la * kDeg) * std::cos(lo * kDeg);
    out[1] = (n + h) * std::cos(la * kDeg) * std::sin(lo * kDeg);
    out[2] = (n * (1 - kE2) + h) * std::sin(la * kDeg);
  };
  double p[3], p0[3];
  ecef(lat, lon, alt, p);
  ecef(lat0, lon0, alt0, p0);
  const double dx = p[0] - p0[0], dy = p[1] - p0[1], dz = p[2] - p0[2];
  const double sf = std::sin(lat0 * kDeg), cf = std::cos(lat0 * kDeg);
  const double sl = std::sin(lon0 * kDeg), cl = std::cos(lon0 * kDeg);
  return {-sl * dx + cl * dy, -sf * cl * dx - sf * sl * dy + cf * dz,
          cf * cl * dx + cf * sl * dy + sf * dz};
}

std::string row(double t, double lat, double lon, double alt) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%g,%.12f,%.12f,%.6f\n", t, lat, lon, alt);
  return buf;
}

std::string error_of(const std::string& text, const ColumnMap& map = {}) {
  try {
    parse_position_log(text, kName, map);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

std::string config_error_of(const std::string& text) {
  try {
    parse_origin("origin", text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(GeodeticLog, TheFirstFixIsTheOriginAndAHundredMetresStepIsAHundredMetres) {
  // Steps of 100 m north and east in the tangent plane: dlat = 100 / R_M,
  // dlon = 100 / ((R_N + h) cos lat0); 10 m straight up.
  const double dlat = 100 / (r_m(kLat0) + kAlt0) / kDeg;
  const double dlon = 100 / ((r_n(kLat0) + kAlt0) * std::cos(kLat0 * kDeg)) / kDeg;
  const PositionLog log = parse_position_log(
      "t,lat,lon,alt\n" + row(0, kLat0, kLon0, kAlt0) + row(1, kLat0 + dlat, kLon0, kAlt0) +
          row(2, kLat0, kLon0 + dlon, kAlt0) + row(3, kLat0, kLon0, kAlt0 + 10),
      kName);
  ASSERT_EQ(log.rows.size(), 4u);
  ASSERT_EQ(log.up.size(), 4u);
  EXPECT_NEAR(log.rows[0].z.x(), 0, 1e-9);
  EXPECT_NEAR(log.rows[0].z.y(), 0, 1e-9);
  EXPECT_NEAR(log.up[0], 0, 1e-9);
  // The plane leaves out terms of d^2 / R: about 1 mm at 100 m.
  EXPECT_NEAR(log.rows[1].z.x(), 0, 3e-3);
  EXPECT_NEAR(log.rows[1].z.y(), 100, 3e-3);
  EXPECT_NEAR(log.rows[2].z.x(), 100, 3e-3);
  EXPECT_NEAR(log.rows[2].z.y(), 0, 3e-3);
  EXPECT_NEAR(log.up[2], -100.0 * 100 / (2 * r_n(kLat0)), 1e-3);  // the earth falls away
  EXPECT_NEAR(log.rows[3].z.norm(), 0, 1e-6);
  EXPECT_NEAR(log.up[3], 10, 1e-6);
  EXPECT_EQ(log.geodetic_origin, (std::vector<double>{kLat0, kLon0, kAlt0}));
  ASSERT_EQ(log.notes.size(), 1u);
  EXPECT_EQ(log.notes[0],
            "columns lat,lon,alt (degrees, WGS84) -> local east-north-up metres around the first "
            "fix (t = 0 s) 47.3977419,8.5455938,488 (LAT,LON,ALT; --origin to choose)");
}

TEST(GeodeticLog, AGivenOriginPlacesAPoint10KmOffAsTheExactRotationDoes) {
  ColumnMap map;
  map.origin = parse_origin("origin", "47.3,8.4,400");
  const double lat = 47.37, lon = 8.51, alt = 612.5;
  const PositionLog log = parse_position_log(
      "t,lat,lon,alt\n" + row(0, lat, lon, alt) + row(1, 47.3, 8.4, 400), kName, map);
  const Enu want = exact_enu(lat, lon, alt, 47.3, 8.4, 400);
  EXPECT_GT(std::hypot(want.e, want.n), 9000);
  EXPECT_NEAR(log.rows[0].z.x(), want.e, 1e-6);
  EXPECT_NEAR(log.rows[0].z.y(), want.n, 1e-6);
  EXPECT_NEAR(log.up[0], want.u, 1e-6);
  EXPECT_NEAR(log.rows[1].z.norm(), 0, 1e-9);  // the origin itself, on the second row
  EXPECT_NEAR(log.up[1], 0, 1e-9);
  EXPECT_EQ(log.geodetic_origin, (std::vector<double>{47.3, 8.4, 400}));
  EXPECT_NE(log.notes[0].find("around the given origin 47.3,8.4,400 "), std::string::npos)
      << log.notes[0];
}

TEST(GeodeticLog, AnOriginWithoutAltitudeTakesTheFirstFixs) {
  ColumnMap map;
  map.origin = parse_origin("origin", "47.3,8.4");
  EXPECT_FALSE(map.origin->has_alt);
  const PositionLog log =
      parse_position_log("t,lat,lon,alt\n0,,,\n" + row(1, 47.3, 8.4, 350), kName, map);
  EXPECT_EQ(log.geodetic_origin, (std::vector<double>{47.3, 8.4, 350}));
  EXPECT_NEAR(log.up[1], 0, 1e-9);
  EXPECT_FALSE(log.rows[0].has_position);  // a gap row stays one
  EXPECT_TRUE(std::isnan(log.up[0]));
}

TEST(GeodeticLog, WithoutAltitudeTheLogIsPlanarAtTheEllipsoid) {
  const PositionLog log = parse_position_log(
      "time,latitude,longitude\n0,-33.9,151.2\n1,-33.9,151.2"
      "01\n",
      kName);
  EXPECT_TRUE(log.up.empty());
  const Enu want = exact_enu(-33.9, 151.201, 0, -33.9, 151.2, 0);
  EXPECT_NEAR(log.rows[1].z.x(), want.e, 1e-6);  // ~92 m east in the south
  EXPECT_NEAR(log.rows[1].z.y(), want.n, 1e-6);
  EXPECT_EQ(log.geodetic_origin, (std::vector<double>{-33.9, 151.2, 0}));
}

TEST(GeodeticLog, NoiseColumnsStayInMetresAndMappedNamesAreRead) {
  ColumnMap map;
  map.lat = "Latitude_deg";
  map.lon = "Longitude_deg";
  const PositionLog log = parse_position_log(
      "t,Latitude_deg,Longitude_deg,sigma\n0,10,20,2\n1,10.0001,20,3\n", kName, map);
  EXPECT_EQ(log.rows[0].R, Mat2::Identity() * 4.0);
  EXPECT_EQ(log.rows[1].R, Mat2::Identity() * 9.0);
  EXPECT_NEAR(log.rows[1].z.y(), exact_enu(10.0001, 20, 0, 10, 20, 0).n, 1e-6);
}

TEST(GeodeticLog, ALongitudeFrom0To360IsTheSamePlace) {
  const PositionLog a = parse_position_log("t,lat,lon\n0,40,-73.9\n1,40.001,-73.9\n", kName);
  const PositionLog b = parse_position_log("t,lat,lon\n0,40,286.1\n1,40.001,286.1\n", kName);
  EXPECT_NEAR(a.rows[1].z.x(), b.rows[1].z.x(), 1e-6);
  EXPECT_NEAR(a.rows[1].z.y(), b.rows[1].z.y(), 1e-6);
}

TEST(GeodeticLogErrors, OutOfRangeOrNotFiniteDegrees) {
  EXPECT_EQ(error_of("t,lat,lon\n0,47,8\n1,91,8\n"),
            "gps.csv:3:2: latitude 91 is outside [-90, 90] degrees in column 'lat'");
  EXPECT_EQ(error_of("t,lat,lon\n0,-90.5,8\n"),
            "gps.csv:2:2: latitude -90.5 is outside [-90, 90] degrees in column 'lat'");
  EXPECT_EQ(error_of("t,lon,lat\n0,361,8\n"),
            "gps.csv:2:2: longitude 361 is outside [-180, 180] (or [0, 360]) degrees in column "
            "'lon'");
  EXPECT_EQ(error_of("t,lat,longitude\n0,8,-180.25\n"),
            "gps.csv:2:3: longitude -180.25 is outside [-180, 180] (or [0, 360]) degrees in "
            "column 'longitude' (lon)");
  EXPECT_EQ(error_of("t,lat,lon\n0,nan,8\n"),
            "gps.csv:2:2: 'nan' in column 'lat' is not a finite number; expected a decimal number");
  EXPECT_EQ(error_of("t,lat,lon,alt\n0,8,8,inf\n"),
            "gps.csv:2:4: 'inf' in column 'alt' is not a finite number; expected a decimal number");
  EXPECT_EQ(error_of("t,lat,lon\n0,8,\n"),
            "gps.csv:2:3: lon is empty but lat is not; give both, or leave both empty for a gap "
            "row");
}

TEST(GeodeticLogErrors, MetresAndDegreesTogether) {
  EXPECT_EQ(error_of("t,pe,pn,lat,lon\n0,1,2,47,8\n"),
            "gps.csv:1:4: 'pe' (column 2) and 'lat' (column 4) both give the position, in metres "
            "and in degrees; keep one family (pe,pn[,pu] or lat,lon[,alt]), skip the other with "
            "--ignore-column");
  EXPECT_EQ(error_of("t,lat,lon,z\n0,47,8,3\n"),
            "gps.csv:1:4: 'z' (column 4) and 'lat' (column 2) both give the position, in metres "
            "and in degrees; keep one family (pe,pn[,pu] or lat,lon[,alt]), skip the other with "
            "--ignore-column");
  EXPECT_EQ(error_of("t,lat,alt\n0,47,8\n"),
            "gps.csv:1: missing column 'lon' (or longitude); header is: t,lat,alt");
}

TEST(GeodeticOrigin, ReadsTwoOrThreeNumbersInRange) {
  const GeodeticOrigin o = parse_origin("origin", "47.3977419, 8.5455938, 488.25");
  EXPECT_EQ(o.lat, 47.3977419);
  EXPECT_EQ(o.lon, 8.5455938);
  EXPECT_EQ(o.alt, 488.25);
  EXPECT_TRUE(o.has_alt);
  EXPECT_EQ(origin_text(o), "47.3977419,8.5455938,488.25");
  EXPECT_EQ(origin_text(parse_origin("origin", "-12.5,300")), "-12.5,300");
  const std::string expected =
      "origin: expected LAT,LON or LAT,LON,ALT (degrees, metres above the WGS84 ellipsoid), got ";
  EXPECT_EQ(config_error_of("47"), expected + "'47'");
  EXPECT_EQ(config_error_of("47,8,1,2"), expected + "'47,8,1,2'");
  EXPECT_EQ(config_error_of("north,8"), expected + "'north,8'");
  EXPECT_EQ(config_error_of("47,8,inf"), expected + "'47,8,inf'");
  EXPECT_EQ(config_error_of("95,8"), "origin: latitude 95 is outside [-90, 90] degrees");
  EXPECT_EQ(config_error_of("45,-200"),
            "origin: longitude -200 is outside [-180, 180] (or [0, 360]) degrees");
}

}  // namespace
}  // namespace tsp
