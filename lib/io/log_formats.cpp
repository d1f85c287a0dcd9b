#include "io/log_formats.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <tuple>

#include "core/error.hpp"
#include "io/csv_reader.hpp"
#include "io/geodetic.hpp"
#include "io/read_file.hpp"
#include "io/rosbag2.hpp"
#include "io/ulog.hpp"

namespace tsp {

namespace {
constexpr std::size_t kTumFields = 8;

const char* unit_word(std::int64_t per_second) {
  return per_second == 1000      ? "milliseconds"
         : per_second == 1000000 ? "microseconds"
                                 : "nanoseconds";
}

// Scaled times that meet (1 ns apart at an epoch of 1.4e9 s: one double)
// would break the strict increase every tool relies on.
void check_increasing(const PositionLog& log, std::size_t col) {
  for (std::size_t i = 1; i < log.rows.size(); ++i)
    if (!(log.rows[i].t > log.rows[i - 1].t))
      throw InputError(log.path, log.line[i], col,
                       "time does not increase once in seconds (a step below the 2.4e-7 s a "
                       "double resolves at an epoch of 1.4e9 s)");
}

// The times of `log`, as written in column `col` of `text`, in seconds:
// the unit from options (or refused when doubtful), each cell read again
// for its exact digits when the unit is not seconds.
void scale_times(PositionLog& log, std::string_view text, char delimiter, bool header,
                 std::size_t col, const std::string& scale) {
  if (log.rows.empty()) return;
  std::vector<double> raw(log.rows.size());
  for (std::size_t i = 0; i < raw.size(); ++i)
    raw[i] = log.rows[i].t;
  const std::int64_t per_second = time_units(raw, scale, {log.path, log.line.front(), col});
  if (per_second == 1) return;
  CsvReader csv(text, log.path, delimiter);
  if (header) csv.next();
  for (std::size_t i = 0; i < raw.size() && csv.next(); ++i)
    log.rows[i].t = to_seconds(written_time(csv.cell(col - 1), raw[i]), per_second);
  check_increasing(log, col);
  log.notes.push_back(std::string("times read as ") + unit_word(per_second) + " (--time-scale " +
                      scale + ")");
}

// A format whose unit is fixed takes auto or that unit; anything else contradicts it.
void check_fixed_scale(const std::string& scale, const char* unit, const char* format) {
  if (scale == "auto" || scale == unit) return;
  units_per_second(scale);  // an unknown name is told as such
  throw ConfigError(std::string("time-scale: ") + format + " times are " +
                    (std::string_view(unit) == "ns" ? "nanoseconds" : "microseconds") +
                    " by the format; got '" + scale + "' (leave it auto, or say " + unit + ")");
}

}  // namespace

bool TumFormat::recognises(std::string_view text) const {
  CsvReader csv(text, "", ' ');
  if (!csv.next() || csv.line_text().find(',') != std::string_view::npos) return false;
  if (csv.size() != kTumFields) return false;
  double v = 0;
  for (std::string_view cell : csv.cells())
    if (parse_number(cell, v) != NumberParse::Ok) return false;
  return true;
}

PositionLog TumFormat::parse(std::string_view text, const std::string& name,
                             const LogReadOptions& options) const {
  static const char* const kNames[kTumFields] = {"t", "x", "y", "z", "qx", "qy", "qz", "qw"};
  CsvReader csv(text, name, ' ');
  PositionLog log;
  log.path = name;
  while (csv.next()) {
    if (csv.size() != kTumFields) csv.fail(0, "expected 8 numbers (TUM: t x y z qx qy qz qw)");
    double v[kTumFields];
    for (std::size_t i = 0; i < kTumFields; ++i)
      v[i] = csv.number(i, kNames[i]);
    if (!log.rows.empty() && v[0] <= log.rows.back().t) csv.fail(1, "time does not increase");
    Measurement m;
    m.t = v[0];
    m.z = Vec2(v[1], v[2]);
    log.rows.push_back(m);
    log.line.push_back(csv.line());
    log.up.push_back(v[3]);
  }
  if (log.rows.empty()) throw InputError(name, 0, 0, "no poses (TUM: t x y z qx qy qz qw)");
  scale_times(log, text, ' ', false, 1, options.time.scale);
  return log;
}

namespace {

// The first line that is not blank, without its line end, and its number.
std::string_view first_line(std::string_view text, std::size_t& line_no, std::size_t& end) {
  std::size_t pos = text.starts_with("\xEF\xBB\xBF") ? 3 : 0;
  line_no = 0;
  while (pos < text.size()) {
    end = std::min(text.find('\n', pos), text.size());
    ++line_no;
    std::string_view line = text.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    while (!line.empty() && (line.front() == ' ' || line.front() == '\t'))
      line.remove_prefix(1);
    if (!line.empty()) return line;
    pos = end + 1;
  }
  end = text.size();
  return {};
}

// "p_RS_R_x [m]" -> "p_RS_R_x": EuRoC's names carry their unit after a blank.
std::string_view euroc_name(std::string_view cell) {
  return cell.substr(0, std::min(cell.find_first_of(" \t["), cell.size()));
}

}  // namespace

bool EurocFormat::recognises(std::string_view text) const {
  std::size_t line_no = 0, end = 0;
  const std::string_view header = first_line(text, line_no, end);
  return header.starts_with("#timestamp") && header.find(',') != std::string_view::npos;
}

PositionLog EurocFormat::parse(std::string_view text, const std::string& name,
                               const LogReadOptions& options) const {
  check_fixed_scale(options.time.scale, "ns", "EuRoC");
  static constexpr const char* kWanted[] = {"#timestamp", "p_RS_R_x", "p_RS_R_y", "p_RS_R_z"};
  std::size_t header_line = 0, header_end = 0;
  const std::string_view header = first_line(text, header_line, header_end);
  // --format euroc takes any file, an empty one too.
  if (header.empty())
    throw InputError(
        name, 0, 0, "empty: expected the EuRoC header #timestamp [ns], p_RS_R_x [m], ... and rows");
  // Without its '#', which would make the reader skip it as a comment.
  CsvReader names(header.substr(1), name, ',');
  names.next();
  const std::size_t fields = names.size();
  std::size_t col[4] = {0, 0, 0, 0};  // 0-based column of each wanted name
  std::string missing;
  for (std::size_t k = 0; k < 4; ++k) {
    bool found = false;
    for (std::size_t c = 0; c < fields && !found; ++c)
      if (euroc_name(names.cell(c)) == kWanted[k] + (k == 0 ? 1 : 0)) col[k] = c, found = true;
    if (!found) missing += std::string(missing.empty() ? "" : ", ") + kWanted[k];
  }
  if (!missing.empty())
    throw InputError(name, header_line, 0,
                     "EuRoC header lacks " + missing +
                         "; expected #timestamp [ns], p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], "
                         "...");
  const std::string_view body =
      header_end >= text.size() ? std::string_view() : text.substr(header_end + 1);
  CsvReader csv(body, name, ',', header_line);
  PositionLog log;
  log.path = name;
  log.rows.reserve(csv.lines_left());
  std::int64_t last_ns = 0;
  while (csv.next()) {
    if (csv.size() != fields)
      csv.fail(0, "expected " + std::to_string(fields) + " fields (as the header), found " +
                      std::to_string(csv.size()));
    const std::string_view cell = csv.cell(col[0]);
    std::int64_t ns = 0;
    const auto [p, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), ns);
    if (cell.empty() || ec != std::errc() || p != cell.data() + cell.size() || ns < 0)
      csv.fail(col[0] + 1, "expected a whole number of nanoseconds for #timestamp, got '" +
                               std::string(cell.substr(0, 40)) + "'");
    if (!log.rows.empty() && ns <= last_ns)
      csv.fail(col[0] + 1, ns == last_ns ? "time repeats the previous row's; timestamps must "
                                           "strictly increase"
                                         : "time goes backwards; timestamps must strictly "
                                           "increase");
    last_ns = ns;
    Measurement m;
    m.t = to_seconds({ns, 0.0}, 1000000000);
    m.z = Vec2(csv.number(col[1], "p_RS_R_x"), csv.number(col[2], "p_RS_R_y"));
    log.rows.push_back(m);
    log.line.push_back(csv.line());
    log.up.push_back(csv.number(col[3], "p_RS_R_z"));
  }
  if (log.rows.empty())
    throw InputError(name, 0, 0,
                     "no rows after the EuRoC header (line " + std::to_string(header_line) + ")");
  check_increasing(log, col[0] + 1);
  log.notes.push_back(
      "read as EuRoC ground truth: t = #timestamp [ns] / 1e9, pe = p_RS_R_x, pn = p_RS_R_y, pu = "
      "p_RS_R_z (the frame R's axes; the attitude is not used)");
  return log;
}

PositionLog CsvFormat::parse(std::string_view text, const std::string& name,
                             const LogReadOptions& options) const {
  const char given = delimiter_char(options.delimiter);
  const char delimiter = given ? given : detect_delimiter(text);
  std::size_t time_column = 0;
  PositionLog log = parse_position_log(text, name, options.columns, delimiter, &time_column);
  if (!given && delimiter != ',')
    log.notes.push_back(std::string("fields separated by ") +
                        (delimiter == ' ' ? "spaces" : delimiter_name(delimiter)) +
                        " (detected; --delimiter says otherwise)");
  scale_times(log, text, delimiter, true, time_column, options.time.scale);
  return log;
}

void set_ulog_topic(UlogSelection& s, std::string_view text) {
  const std::size_t colon = text.rfind(':');
  const std::string_view topic = text.substr(0, colon);
  unsigned instance = 0;
  if (colon != std::string_view::npos) {
    const std::string_view digits = text.substr(colon + 1);
    const auto [p, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), instance);
    if (digits.empty() || ec != std::errc() || p != digits.data() + digits.size() || instance > 255)
      throw ConfigError("ulog-topic: expected NAME or NAME:INSTANCE (0..255), got '" +
                        std::string(text) + "'");
  }
  if (topic.empty() || topic.find_first_of(" ,;") != std::string_view::npos)
    throw ConfigError("ulog-topic: expected NAME or NAME:INSTANCE, got '" + std::string(text) +
                      "'");
  s.topic = std::string(topic);
  s.instance = instance;
}

void set_ulog_fields(UlogSelection& s, std::string_view text) {
  std::vector<std::string> fields;
  while (!text.empty()) {
    const std::size_t comma = text.find(',');
    fields.emplace_back(text.substr(0, comma));
    text = comma == std::string_view::npos ? std::string_view{} : text.substr(comma + 1);
    if (comma != std::string_view::npos && text.empty()) fields.emplace_back();
  }
  bool bad = !fields.empty() && (fields.size() < 2 || fields.size() > 3);
  for (const std::string& f : fields)
    bad = bad || f.empty() || f == "-" || f.find(' ') != std::string::npos;
  if (bad)
    throw ConfigError(
        "ulog-fields: expected EAST,NORTH or EAST,NORTH,UP (field names, '-' in front to negate "
        "one; e.g. y,x,-z), got '" +
        ulog_fields_text({"", 0, fields}) + "'");
  s.fields = std::move(fields);
}

std::string ulog_topic_text(const UlogSelection& s) {
  return s.topic + ":" + std::to_string(s.instance);
}

std::string ulog_fields_text(const UlogSelection& s) {
  std::string out;
  for (const std::string& f : s.fields)
    out += (out.empty() ? "" : ",") + f;
  return out;
}

bool UlogFormat::recognises(std::string_view text) const {
  return ulog::is_ulog(text);
}

namespace {

// One of the log's coordinates: a number of the topic, negated or not.
struct Coordinate {
  ulog::Scalar at;
  double sign = 1.0;
  std::string as_named;
  double per_unit = 1.0;  // stored counts per degree or metre (PX4's int32 lat: 1e7)
  double of(const ulog::Log& ul, std::size_t row) const {
    return sign * ul.value(row, at) / per_unit;
  }
};

const std::vector<std::string> kNedFields{"y", "x", "-z"};

// PX4's names of a GPS fix: sensor_gps and vehicle_gps_position have
// int32 lat, lon (1e-7 degrees) and alt, alt_ellipsoid (mm) up to v1.14;
// newer ones double latitude_deg, longitude_deg, altitude_ellipsoid_m.
bool is_longitude(std::string_view f) {
  return f == "lon" || f == "longitude_deg";
}
bool is_latitude(std::string_view f) {
  return f == "lat" || f == "latitude_deg";
}

bool is_integer(ulog::Type t) {
  return t != ulog::Type::Float && t != ulog::Type::Double && t != ulog::Type::Bool &&
         t != ulog::Type::Char && t != ulog::Type::Nested;
}

// Fields naming a longitude and a latitude (east, north) are read as
// degrees and turned into local metres; named the other way round or
// negated, they are refused rather than turned into a mirrored track.
bool is_geodetic(const std::string& name, const std::vector<std::string>& fields) {
  const auto leaf = [](std::string_view f) {
    if (!f.empty() && f.front() == '-') f.remove_prefix(1);
    const std::size_t dot = f.rfind('.');
    return dot == std::string_view::npos ? f : f.substr(dot + 1);
  };
  bool degrees = false;
  for (const std::string& f : fields)
    degrees = degrees || is_longitude(leaf(f)) || is_latitude(leaf(f));
  if (!degrees) return false;
  const bool east_north =
      fields.size() >= 2 && is_longitude(leaf(fields[0])) && is_latitude(leaf(fields[1]));
  bool negated = false;
  for (const std::string& f : fields)
    negated = negated || f.front() == '-';
  if (!east_north || negated)
    throw InputError(name, 0, 0,
                     "ulog-fields " + ulog_fields_text({"", 0, fields}) +
                         ": latitude and longitude are read as lon,lat[,alt] (east, north, up; "
                         "not negated), e.g. --ulog-fields lon,lat,alt_ellipsoid");
  return true;
}

// The fields of a GPS topic left to the defaults: lon, lat and the height
// above the ellipsoid when logged (else above mean sea level).
std::vector<std::string> geodetic_default_fields(const ulog::Log& ul, const ulog::Series& s) {
  if (ul.has_scalar(s, "x")) return {};
  for (const auto& [lon, lat, alts] :
       {std::tuple<const char*, const char*, std::vector<const char*>>{
            "lon", "lat", {"alt_ellipsoid", "alt"}},
        {"longitude_deg", "latitude_deg", {"altitude_ellipsoid_m", "altitude_msl_m"}}}) {
    if (!ul.has_scalar(s, lon) || !ul.has_scalar(s, lat)) continue;
    std::vector<std::string> f{lon, lat};
    for (const char* a : alts)
      if (ul.has_scalar(s, a)) {
        f.emplace_back(a);
        break;
      }
    return f;
  }
  return {};
}

std::string seconds(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f s", t);
  return buf;
}

}  // namespace

PositionLog UlogFormat::parse(std::string_view text, const std::string& name,
                              const LogReadOptions& options) const {
  check_fixed_scale(options.time.scale, "us", "ULog");
  const ulog::Log ul = ulog::parse(text, name);
  const UlogSelection& want = options.ulog;
  const std::string topic = want.topic + "[" + std::to_string(want.instance) + "]";
  const ulog::Series* s = ul.find(want.topic, want.instance);
  if (!s)
    throw InputError(name, 0, 0,
                     "no topic " + topic +
                         " in the log (--ulog-topic NAME[:INSTANCE]); it has: " + ul.series_list());
  if (s->rows.empty()) throw InputError(name, 0, 0, "topic " + topic + " has no rows");

  // A GPS topic (lat, lon and no x) read as it is, without fields named.
  const std::vector<std::string> gps_fields = geodetic_default_fields(ul, *s);
  const bool turned = want.fields.empty() && gps_fields.empty();  // NED x, y, z to ENU
  const std::vector<std::string>& fields = !want.fields.empty() ? want.fields
                                           : gps_fields.empty() ? kNedFields
                                                                : gps_fields;
  std::vector<Coordinate> coords;
  for (const std::string& f : fields) {
    const bool negated = f.front() == '-';
    const std::string_view path = std::string_view(f).substr(negated ? 1 : 0);
    if (turned && coords.size() == 2 && !ul.has_scalar(*s, path)) break;  // no up: planar
    coords.push_back({ul.scalar(*s, path), negated ? -1.0 : 1.0, f});
  }
  const bool geodetic = is_geodetic(name, fields);
  // PX4's int32 lat, lon count 1e-7 degrees and its int32 alt millimetres.
  for (std::size_t k = 0; geodetic && k < coords.size(); ++k)
    if (is_integer(coords[k].at.type)) coords[k].per_unit = k < 2 ? 1e7 : 1e3;
  const bool has_fix_type = geodetic && ul.has_scalar(*s, "fix_type");
  const ulog::Scalar fix_type = has_fix_type ? ul.scalar(*s, "fix_type") : ulog::Scalar{};
  std::size_t no_fix = 0;
  // PX4's validity flags, where the numbers read are the ones they describe.
  const auto reads = [&](std::size_t k, const char* field) {
    return k < coords.size() && coords[k].at.name == field;
  };
  const bool has_xy_valid =
      ((reads(0, "y") && reads(1, "x")) || (reads(0, "x") && reads(1, "y"))) &&
      ul.has_scalar(*s, "xy_valid");
  const bool has_z_valid = reads(2, "z") && ul.has_scalar(*s, "z_valid");
  const ulog::Scalar xy_valid = has_xy_valid ? ul.scalar(*s, "xy_valid") : ulog::Scalar{};
  const ulog::Scalar z_valid = has_z_valid ? ul.scalar(*s, "z_valid") : ulog::Scalar{};

  const std::vector<std::uint64_t> t_us = ul.timestamps_us(*s);
  // What a row holds, for telling a repeat of the row before from a new one.
  const std::size_t row_bytes = s->format->size - s->format->trailing_padding;
  PositionLog log;
  log.path = name;
  log.rows.reserve(s->rows.size());
  log.line.reserve(s->rows.size());
  std::size_t repeated = 0, invalid = 0, not_finite = 0;
  std::uint64_t last_us = 0;  // of the last row kept
  for (std::size_t i = 0; i < s->rows.size(); ++i) {
    const std::size_t at = s->rows[i];
    if (!log.rows.empty()) {
      const std::size_t before = log.line.back();
      if (t_us[i] == last_us &&
          std::memcmp(text.data() + at, text.data() + before, row_bytes) == 0) {
        ++repeated;  // the logger wrote the same sample twice
        continue;
      }
      if (t_us[i] <= last_us)
        throw InputError(name, 0, 0,
                         "at byte " + std::to_string(at) + ": " + topic + " time " +
                             seconds(static_cast<double>(t_us[i]) * 1e-6) +
                             " does not increase from the row at byte " + std::to_string(before) +
                             " (" + seconds(log.rows.back().t) +
                             "); timestamps must strictly increase");
    }
    last_us = t_us[i];
    Measurement m;
    m.t = static_cast<double>(t_us[i]) * 1e-6;
    const Vec2 z(coords[0].of(ul, at), coords[1].of(ul, at));
    if (has_xy_valid && ul.value(at, xy_valid) == 0.0) {
      m.has_position = false;
      ++invalid;
    } else if (has_fix_type && ul.value(at, fix_type) < 2) {
      m.has_position = false;  // PX4's fix_type 0, 1: no fix; 2: 2-D, 3: 3-D, ...
      ++no_fix;
    } else if (!z.allFinite()) {
      m.has_position = false;
      ++not_finite;
    } else {
      if (geodetic)
        for (const std::string& problem : {latitude_problem(z.y()), longitude_problem(z.x())})
          if (!problem.empty())
            throw InputError(name, 0, 0,
                             "at byte " + std::to_string(at) + ": " + problem + " (" + topic +
                                 " fields " + coords[0].as_named + "," + coords[1].as_named + ")");
      m.z = z;
    }
    if (coords.size() == 3)
      log.up.push_back(has_z_valid && ul.value(at, z_valid) == 0.0 ? std::nan("")
                                                                   : coords[2].of(ul, at));
    log.rows.push_back(m);
    log.line.push_back(at);
  }

  std::string read = "read as ULog topic " + topic + ": ";
  if (geodetic) {
    read += "lon = " + coords[0].as_named + ", lat = " + coords[1].as_named;
    if (coords.size() == 3) read += ", alt = " + coords[2].as_named;
    if (is_integer(coords[0].at.type)) read += " (1e-7 degrees, mm)";
  } else if (turned)
    read += coords.size() == 3 ? "NED x,y,z -> ENU (pe = y, pn = x, pu = -z)"
                               : "NED x,y -> ENU (pe = y, pn = x)";
  else
    for (std::size_t k = 0; k < coords.size(); ++k)
      read += std::string(k ? ", " : "") +
              (k == 0   ? "pe = "
               : k == 1 ? "pn = "
                        : "pu = ") +
              coords[k].as_named;
  std::string others;
  for (const ulog::Series& o : ul.series)
    if (o.topic == want.topic && o.instance != want.instance)
      others += (others.empty() ? "" : ", ") + std::to_string(o.instance);
  if (!others.empty()) read += "; instances " + others + " too (--ulog-topic NAME:INSTANCE)";
  log.notes.push_back(read);
  if (ul.dropouts)
    log.notes.push_back("ULog dropouts: " + std::to_string(ul.dropouts) + ", " +
                        std::to_string(ul.dropout_ms) + " ms in all (messages the logger lost)");
  if (invalid) log.notes.push_back(std::to_string(invalid) + " rows with xy_valid false: gap rows");
  if (no_fix) log.notes.push_back(std::to_string(no_fix) + " rows with fix_type below 2: gap rows");
  if (not_finite)
    log.notes.push_back(std::to_string(not_finite) + " rows without a finite position: gap rows");
  if (repeated)
    log.notes.push_back(std::to_string(repeated) +
                        " rows repeated byte for byte at the same timestamp: dropped");
  if (ul.appended_parts)
    log.notes.push_back("ULog appended data: " + std::to_string(ul.appended_parts) +
                        " parts, read on from each");
  if (!ul.cut_at.empty())
    log.notes.push_back(std::to_string(ul.cut_at.size()) +
                        " messages cut short (the first at byte " +
                        std::to_string(ul.cut_at.front()) + "): discarded, as the ULog spec says");
  if (geodetic) {
    std::string what = "ULog fields " + coords[0].as_named + "," + coords[1].as_named;
    if (coords.size() == 3) what += "," + coords[2].as_named;
    to_local_enu(log, options.columns.origin, what);
  }
  return log;
}

const std::vector<const LogFormat*>& log_formats() {
  static const UlogFormat ulog;
  static const Rosbag1Format ros1;
  static const Rosbag2Format ros2;
  static const EurocFormat euroc;
  static const TumFormat tum;
  static const CsvFormat csv;
  // ULog and the bags first: their magic is certain, and their bytes are no text to try.
  static const std::vector<const LogFormat*> formats{&ulog, &ros1, &ros2, &euroc, &tum, &csv};
  return formats;
}

namespace {
const LogFormat& format_of(std::string_view text, const LogReadOptions& options) {
  std::string names;
  for (const LogFormat* f : log_formats()) {
    if (options.format == "auto" ? f->recognises(text) : options.format == f->name()) return *f;
    names += std::string(names.empty() ? "" : ", ") + f->name();
  }
  throw ConfigError("format: expected auto, " + names + ", got '" + options.format + "'");
}

// The bags' stamps are seconds and nanoseconds by the format; the window
// applies to every format, after its unit.
const LogFormat& checked(const LogFormat& f, const LogReadOptions& options) {
  const std::string_view name = f.name();
  if (name == "ros1" || name == "ros2") check_fixed_scale(options.time.scale, "ns", "ROS bag");
  return f;
}

}  // namespace

PositionLog parse_log(std::string_view text, const std::string& name,
                      const LogReadOptions& options) {
  PositionLog log = checked(format_of(text, options), options).parse(text, name, options);
  keep_window(log, options.time);
  return log;
}

PositionLog read_log(const std::string& path, const LogReadOptions& options) {
  // A ROS 2 bag is a folder (metadata.yaml and a .db3): its .db3 is read.
  const std::string file = std::filesystem::is_directory(path) ? rosbag2::database_in(path) : path;
  const MappedFile bytes(file);
  PositionLog log =
      checked(format_of(bytes.text(), options), options).read(file, bytes.text(), options);
  keep_window(log, options.time);
  return log;
}

}  // namespace tsp
