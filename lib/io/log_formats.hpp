#pragma once
// Every format a log or a truth file may come in, behind one interface: each
// reader makes the same PositionLog from the file's bytes, so every tool
// that takes a log (tsp-filter, tsp-tune) or a truth file (tsp-report) takes
// every format. Today: the CSV of the data contract (comma, tab, semicolon
// or whitespace delimited), TUM trajectories, EuRoC ground truth, PX4 ULog
// (lib/io/ulog.hpp) and ROS 1 and ROS 2 bags (lib/io/rosbag.hpp). Each
// takes the same time options (log_times.hpp: the unit, refused when
// doubtful, and a window).
//
//   const PositionLog log = read_log("flight.txt");            // format recognised
//   const PositionLog csv = read_log("log.csv", {.columns = map, .format = "csv"});
//   const PositionLog gps = read_log("f.ulg", {.ulog = {.topic = "vehicle_gps_position",
//                                                       .fields = {"lon", "lat"}}});
//   const PositionLog ns = read_log("t.tsv", {.delimiter = "tab", .time = {.scale = "ns"}});
//
// Adding a format: a LogFormat that recognises its files and parses them,
// listed in log_formats() before "csv", which takes whatever is left.

#include <string>
#include <string_view>
#include <vector>

#include "core/measurement.hpp"
#include "io/log_times.hpp"
#include "io/position_log_reader.hpp"
#include "io/rosbag.hpp"

namespace tsp {

/// Which numbers of a PX4 ULog make the log (UlogFormat).
struct UlogSelection {
  std::string topic = "vehicle_local_position";
  unsigned instance = 0;  ///< multi_id: 0 for the first of several sensors or estimators
  /// east, north[, up]: field paths ("x", "q[2]", "est.x"), a leading '-'
  /// negating one. Empty: y, x, -z, the turn of a local-position topic
  /// from north-east-down to east-north-up.
  std::vector<std::string> fields{};
};

/// "vehicle_local_position:1" (the instance is 0 when left out) into `s`;
/// throws ConfigError saying what is expected.
void set_ulog_topic(UlogSelection& s, std::string_view text);
/// "east,north[,up]" into `s.fields` (empty text: the default turn).
void set_ulog_fields(UlogSelection& s, std::string_view text);
/// The texts set_ulog_topic and set_ulog_fields read back.
std::string ulog_topic_text(const UlogSelection& s);
std::string ulog_fields_text(const UlogSelection& s);

struct LogReadOptions {
  ColumnMap columns{};          ///< the CSV's header names; its origin for a ULog's GPS too
  std::string format = "auto";  ///< a LogFormat's name, or "auto": the first that recognises it
  UlogSelection ulog{};         ///< for a ULog's topic and fields
  /// The CSV's delimiter: auto (detect_delimiter), comma, tab, semicolon or
  /// space (runs of blanks). TUM and EuRoC fix their own.
  std::string delimiter = "auto";
  TimeReading time{};  ///< the times' unit and the window kept, for every format
  BagSelection bag{};  ///< for a ROS bag's topic and child frame
};

class LogFormat {
 public:
  virtual ~LogFormat() = default;
  /// "csv", "tum": what --format names it.
  virtual const char* name() const = 0;
  /// True when `text` looks like this format (for "auto").
  virtual bool recognises(std::string_view text) const = 0;
  /// The log in `text`, the file `name`; throws InputError "name:line:col: ...".
  virtual PositionLog parse(std::string_view text, const std::string& name,
                            const LogReadOptions& options) const = 0;
  /// The log in the file at `path`, whose bytes are `text`. The bag formats,
  /// whose libraries open the file themselves, read `path`; the others parse
  /// `text`.
  virtual PositionLog read(const std::string& path, std::string_view text,
                           const LogReadOptions& options) const {
    return parse(text, path, options);
  }
};

/// The formats, in the order "auto" tries them; "csv" last.
const std::vector<const LogFormat*>& log_formats();

/// Parses `text` (the file `name`) in the format the options name or
/// recognise, and keeps the rows in options.time's window. Throws
/// ConfigError for an unknown format name or a contradicting time scale,
/// InputError for bad content (a doubtful time unit, an empty window).
PositionLog parse_log(std::string_view text, const std::string& name,
                      const LogReadOptions& options = {});

/// Reads and parses the file at `path` (InputError if missing or unreadable);
/// a folder is a ROS 2 bag, its .db3 read.
PositionLog read_log(const std::string& path, const LogReadOptions& options = {});

/// A TUM trajectory, `t x y z qx qy qz qw` per line, separated by spaces,
/// '#' comments; recognised when its first data line is eight numbers and
/// has no comma. As a log: t, x as pe, y as pn and z as pu, every row a
/// measurement without its own noise; the attitude is not used. Times are
/// seconds by TUM's definition, but --time-scale reads other units (and
/// auto refuses doubtful ones, as for the CSV).
class TumFormat : public LogFormat {
 public:
  const char* name() const override { return "tum"; }
  bool recognises(std::string_view text) const override;
  PositionLog parse(std::string_view text, const std::string& name,
                    const LogReadOptions& options) const override;
};

/// PX4 ULog (lib/io/ulog.hpp), recognised by its magic. As a log: one topic
/// instance's rows (options.ulog; vehicle_local_position[0] by default),
/// t = timestamp / 1e6 s, by default pe = y, pn = x, pu = -z (PX4's local
/// frame is north-east-down). A row with xy_valid false (when x and y are
/// read), or a position that is not finite, is a gap row; z_valid false
/// (when z is read) leaves pu NaN. Times are microseconds by the format: a
/// --time-scale other than auto or us is refused. A row repeated
/// byte for byte at the same timestamp is dropped (counted in the notes);
/// any other time that does not increase is an error, as in the CSV. The
/// notes say what was read, the turn, dropouts and gap rows.
/// Fields lon,lat[,alt] (by name: lon/longitude_deg, lat/latitude_deg), or
/// a topic without x that has them (sensor_gps, vehicle_gps_position) left
/// to the defaults, are degrees: int32 in 1e-7 degrees and mm, floating
/// point in degrees and m, turned into local east-north-up metres around
/// options.columns.origin or the first fix (lib/io/geodetic.hpp); fix_type
/// below 2 is a gap row; out of range, named lat,lon or negated: an error.
class UlogFormat : public LogFormat {
 public:
  const char* name() const override { return "ulog"; }
  bool recognises(std::string_view text) const override;
  PositionLog parse(std::string_view text, const std::string& name,
                    const LogReadOptions& options) const override;
};

/// EuRoC ground truth (state_groundtruth_estimate0/data.csv): a header
/// `#timestamp [ns], p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [],
/// ...`, comma separated, recognised by its `#timestamp` header. As a log:
/// t = timestamp / 1e9 s, read as an integer (exact to the nanosecond before
/// the one rounding to seconds), x as pe, y as pn, z as pu; the attitude,
/// velocities and biases are not used. Its times are nanoseconds: a
/// --time-scale other than auto or ns is refused.
class EurocFormat : public LogFormat {
 public:
  const char* name() const override { return "euroc"; }
  bool recognises(std::string_view text) const override;
  PositionLog parse(std::string_view text, const std::string& name,
                    const LogReadOptions& options) const override;
};

/// A ROS 1 bag (lib/io/rosbag1.hpp), recognised by its "#ROSBAG V2.0"
/// line. As a log: one topic's positions (options.bag), bag::track_log.
class Rosbag1Format : public LogFormat {
 public:
  const char* name() const override { return "ros1"; }
  bool recognises(std::string_view text) const override;
  /// Through a temporary copy of `text`: rosbag reads files only.
  PositionLog parse(std::string_view text, const std::string& name,
                    const LogReadOptions& options) const override;
  PositionLog read(const std::string& path, std::string_view text,
                   const LogReadOptions& options) const override;
};

/// A ROS 2 bag's .db3 (lib/io/rosbag2.hpp), recognised as an SQLite
/// database. As a log: one topic's positions (options.bag), bag::track_log.
class Rosbag2Format : public LogFormat {
 public:
  const char* name() const override { return "ros2"; }
  bool recognises(std::string_view text) const override;
  /// Through a temporary copy of `text`: sqlite reads files.
  PositionLog parse(std::string_view text, const std::string& name,
                    const LogReadOptions& options) const override;
  PositionLog read(const std::string& path, std::string_view text,
                   const LogReadOptions& options) const override;
};

/// The data contract's CSV (README, "Data contract"): parse_position_log,
/// with options.delimiter, then the time unit (log_times.hpp).
class CsvFormat : public LogFormat {
 public:
  const char* name() const override { return "csv"; }
  bool recognises(std::string_view) const override { return true; }
  PositionLog parse(std::string_view text, const std::string& name,
                    const LogReadOptions& options) const override;
};

}  // namespace tsp
