#include "io/log_formats.hpp"

#include "core/error.hpp"
#include "io/csv_reader.hpp"
#include "io/read_file.hpp"

namespace tsp {

namespace {
constexpr std::size_t kTumFields = 8;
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
                             const LogReadOptions&) const {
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
  return log;
}

const std::vector<const LogFormat*>& log_formats() {
  static const TumFormat tum;
  static const CsvFormat csv;
  static const std::vector<const LogFormat*> formats{&tum, &csv};
  return formats;
}

PositionLog parse_log(std::string_view text, const std::string& name,
                      const LogReadOptions& options) {
  std::string names;
  for (const LogFormat* f : log_formats()) {
    if (options.format == "auto" ? f->recognises(text) : options.format == f->name())
      return f->parse(text, name, options);
    names += std::string(names.empty() ? "" : ", ") + f->name();
  }
  throw ConfigError("format: expected auto, " + names + ", got '" + options.format + "'");
}

PositionLog read_log(const std::string& path, const LogReadOptions& options) {
  const MappedFile file(path);
  return parse_log(file.text(), path, options);
}

}  // namespace tsp
