#pragma once
// The times of a log: the unit they are written in, read exactly, and the
// window of them a run keeps. Every reader of lib/io/log_formats.hpp ends
// with these, so --time-scale, --t-start and --t-end mean the same for
// every format.
//
//   const std::int64_t per_second = time_units(raw, "auto", {name, line, col});  // or refuses
//   log.rows[i].t = to_seconds(written_time(cell, raw[i]), per_second);
//   keep_window(log, {.start = 10, .end = 20});
//
// The rules of "auto" (README, "Time units"): times are seconds, unless
// their magnitude or their spacing makes that doubtful, and then they are
// refused with a hint naming the unit they look like. The magnitude is the
// larger of the first and last time, the spacing the median of the first
// 10000 steps, both as written. A magnitude of 1e11
// or more is a millisecond epoch (1e11 s is the year 5138), 1e14 a
// microsecond one, 1e17 a nanosecond one; epoch seconds (1.4e9) pass. A
// median step above 1000 s (samples a quarter of an hour apart) says a
// smaller unit, the one whose step is nearest 0.1 s; one below 1e-6 s (a
// megahertz log) says nothing a unit would mend, and is refused too.
// Common mistake: scaling a parsed double. A nanosecond epoch has 19 digits
// and a double 15.9: the cell is read again as whole + fraction, split into
// seconds and the rest in integers, and rounded once (to 1.2e-7 s at
// 1.4e9 s, so 200 Hz steps are kept to 2.4e-7 s, not to 5e-7 s).

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "core/measurement.hpp"

namespace tsp {

/// How a log's times are read (--time-scale, --t-start, --t-end).
struct TimeReading {
  /// The unit the times are written in: s, ms, us or ns; auto: seconds,
  /// refused when doubtful. A format that fixes its unit (EuRoC: ns, ULog:
  /// us) takes auto or that unit and refuses any other.
  std::string scale = "auto";
  double start = -std::numeric_limits<double>::infinity();  ///< [s], after scaling
  double end = std::numeric_limits<double>::infinity();     ///< [s], rows with start <= t <= end
};

/// Units of `scale` per second (s: 1, ms: 1000, ...; auto: 0). Throws
/// ConfigError for anything else.
std::int64_t units_per_second(std::string_view scale);

/// A time cell as written: whole + fraction, the whole part exact as an
/// integer (a nanosecond epoch has more digits than a double holds).
struct WrittenTime {
  std::int64_t whole = 0;
  double fraction = 0.0;  ///< same sign as the time, |fraction| < 1 unless the cell has an exponent
};

/// The cell `cell`, already read as the number `value` (parse_number Ok),
/// exactly where its form allows: [+-]digits[.digits]; otherwise `value`.
WrittenTime written_time(std::string_view cell, double value);

/// `w` written in units of 1 / `per_second` s, in seconds, rounded once.
double to_seconds(WrittenTime w, std::int64_t per_second);

/// Where a log's times stand, for messages: the first time's line and column.
struct TimeSite {
  std::string name;
  std::size_t line = 0, col = 0;
};

/// The units per second of the times `raw` (as written, increasing) under
/// `scale`: the scale's when given; with "auto", 1, or an InputError at
/// `site`, one line, naming the unit they look like and the flag to say.
std::int64_t time_units(const std::vector<double>& raw, const std::string& scale,
                        const TimeSite& site);

/// Keeps the rows of `log` (and their lines, up, truth) with t in
/// [window.start, window.end]. Throws ConfigError when start > end and
/// InputError, naming the log's span, when no row is left.
void keep_window(PositionLog& log, const TimeReading& window);

}  // namespace tsp
