#include "io/log_times.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"

namespace tsp {

namespace {

struct Unit {
  const char* name;
  const char* word;
  std::int64_t per_second;
};
constexpr Unit kUnits[] = {{"s", "seconds", 1},
                           {"ms", "milliseconds", 1000},
                           {"us", "microseconds", 1000000},
                           {"ns", "nanoseconds", 1000000000}};

// Two significant digits, exponent without '+' or leading zeros: "1.4e18".
std::string short_number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2g", x);
  std::string s = buf;
  const std::size_t e = s.find('e');
  if (e == std::string::npos) return s;
  std::string exp = s.substr(e + 1);
  const bool negative = exp.front() == '-';
  exp.erase(0, exp.front() == '+' || exp.front() == '-' ? 1 : 0);
  exp.erase(0, std::min(exp.find_first_not_of('0'), exp.size() - 1));
  return s.substr(0, e + 1) + (negative ? "-" : "") + exp;
}

std::string shortest(double x) {
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, x).ptr);
}

// The unit whose step comes nearest 0.1 s (geometrically): ms, us or ns.
const Unit& unit_by_step(double step) {
  const Unit* best = &kUnits[1];
  double best_distance = INFINITY;
  for (const Unit& u : kUnits) {
    if (u.per_second == 1) continue;
    const double d = std::abs(std::log10(step / static_cast<double>(u.per_second)) + 1.0);
    if (d < best_distance) best_distance = d, best = &u;
  }
  return *best;
}

constexpr double kEpochMs = 1e11, kEpochUs = 1e14, kEpochNs = 1e17;  // written units
constexpr double kSlowestStep = 1e3, kFastestStep = 1e-6;            // [s]

}  // namespace

std::int64_t units_per_second(std::string_view scale) {
  if (scale == "auto") return 0;
  for (const Unit& u : kUnits)
    if (scale == u.name) return u.per_second;
  throw ConfigError("time-scale: expected one of auto, s, ms, us, ns, got '" + std::string(scale) +
                    "'");
}

WrittenTime written_time(std::string_view cell, double value) {
  std::string_view s = cell;
  const bool negative = !s.empty() && s.front() == '-';
  if (!s.empty() && (s.front() == '-' || s.front() == '+')) s.remove_prefix(1);
  const std::size_t point = s.find('.');
  const std::string_view digits = s.substr(0, point);
  const std::string_view after = point == s.npos ? std::string_view() : s.substr(point + 1);
  const auto all_digits = [](std::string_view d) {
    return std::all_of(d.begin(), d.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  std::int64_t whole = 0;
  if (digits.empty() || !all_digits(digits) || !all_digits(after)) return {0, value};
  const auto [p, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), whole);
  if (ec != std::errc()) return {0, value};  // past int64: the double is all there is
  double fraction = 0.0;
  if (!after.empty()) {
    const std::string_view with_point = s.substr(point);  // ".123": from_chars reads it
    std::from_chars(with_point.data(), with_point.data() + with_point.size(), fraction);
  }
  return negative ? WrittenTime{-whole, -fraction} : WrittenTime{whole, fraction};
}

double to_seconds(WrittenTime w, std::int64_t per_second) {
  // Whole seconds and the rest in integers: one rounding, at the sum.
  const std::int64_t seconds = w.whole / per_second, rest = w.whole % per_second;
  return static_cast<double>(seconds) +
         (static_cast<double>(rest) + w.fraction) / static_cast<double>(per_second);
}

std::int64_t time_units(const std::vector<double>& raw, const std::string& scale,
                        const TimeSite& site) {
  if (const std::int64_t given = units_per_second(scale)) return given;
  if (raw.empty()) return 1;
  const double big = std::abs(raw.front()) >= std::abs(raw.back()) ? raw.front() : raw.back();
  const double magnitude = std::abs(big);
  double step = NAN;
  if (raw.size() >= 2) {
    // The first 10000 steps are plenty for a unit, and a million-row log
    // pays nothing more.
    std::vector<double> steps(std::min<std::size_t>(raw.size() - 1, 10000));
    for (std::size_t i = 1; i <= steps.size(); ++i)
      steps[i - 1] = raw[i] - raw[i - 1];
    const auto mid = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
    std::nth_element(steps.begin(), mid, steps.end());
    step = *mid;
  }
  const bool has_step = !std::isnan(step);
  const Unit* unit = magnitude >= kEpochNs   ? &kUnits[3]
                     : magnitude >= kEpochUs ? &kUnits[2]
                     : magnitude >= kEpochMs ? &kUnits[1]
                                             : nullptr;
  if (!unit && has_step && step < kFastestStep)
    throw InputError(site.name, site.line, site.col,
                     "times step by " + short_number(step) +
                         " (median), too fine for seconds (over a megahertz); say --time-scale s "
                         "to read them as seconds");
  if (unit && has_step) {
    // An epoch by its magnitude, unless its steps say another unit (nanoseconds since boot).
    const double in_unit = step / static_cast<double>(unit->per_second);
    if (in_unit > kSlowestStep || in_unit < kFastestStep) unit = &unit_by_step(step);
  }
  if (!unit && has_step && step > kSlowestStep) unit = &unit_by_step(step);
  if (!unit) return 1;
  std::string seen = short_number(big);
  if (has_step) seen += ", median step " + short_number(step);
  throw InputError(site.name, site.line, site.col,
                   std::string("times look like ") + unit->word + " (" + seen +
                       "); say --time-scale " + unit->name + " (or s to read them as seconds)");
}

void keep_window(PositionLog& log, const TimeReading& window) {
  if (window.start > window.end)
    throw ConfigError("t-start: " + shortest(window.start) + " is after t-end " +
                      shortest(window.end) + "; the window keeps t-start <= t <= t-end");
  if (!std::isfinite(window.start) && !std::isfinite(window.end)) return;
  if (log.rows.empty()) return;
  const double first = log.rows.front().t, last = log.rows.back().t;
  const std::size_t before = log.rows.size();
  std::size_t kept = 0;
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    const double t = log.rows[i].t;
    if (!(t >= window.start && t <= window.end)) continue;
    log.rows[kept] = log.rows[i];
    log.line[kept] = log.line[i];
    if (!log.up.empty()) log.up[kept] = log.up[i];
    if (!log.truth.empty()) log.truth[kept] = log.truth[i];
    ++kept;
  }
  if (kept == 0)
    throw InputError(log.path, 0, 0,
                     "no rows in the time window [" + shortest(window.start) + ", " +
                         shortest(window.end) + "] s (--t-start, --t-end); the log spans [" +
                         shortest(first) + ", " + shortest(last) + "] s");
  log.rows.resize(kept);
  log.line.resize(kept);
  if (!log.up.empty()) log.up.resize(kept);
  if (!log.truth.empty()) log.truth.resize(kept);
  log.notes.push_back("time window [" + shortest(window.start) + ", " + shortest(window.end) +
                      "] s: " + std::to_string(kept) + " of " + std::to_string(before) +
                      " rows kept, of the log's span [" + shortest(first) + ", " + shortest(last) +
                      "] s");
}

}  // namespace tsp
