#pragma once
// config.toml: every setting of a filter run as the library type it is
// (FilterSettings and the log's column map), written and read without any
// tool's command line. tsp-filter writes one into each run folder and reads
// one with --config; tsp-tune writes its result as one; tsp-report reads a
// run's to know its log's columns and R.
//
//   FilterConfig c;                                       // the defaults
//   c.settings.Q = Mat2::Identity() * 0.5;
//   const std::string text = config_toml(c, "what made it");
//   const FilterConfig back = parse_config_toml(text, "config.toml");  // == c
//
// The keys are the long option names of tsp-filter (`q-ee`, `fit-window`,
// `col-t`, ...): `setting_keys()` is the one table of them, with their
// groups and help lines, from which the command line is made too
// (apps/common/filter_options.hpp).

#include <string>
#include <string_view>
#include <vector>

#include "filter/settings.hpp"
#include "io/log_formats.hpp"
#include "io/position_log_reader.hpp"

namespace tsp {

/// Everything a filter run is told: the filter's settings and how to read
/// its log (the CSV's columns, the format, a ULog's topic and fields, a
/// bag's topic and child frame).
struct FilterConfig {
  FilterSettings settings;
  ColumnMap columns;
  std::string format = "auto";
  UlogSelection ulog;
  std::string delimiter = "auto";  ///< the CSV's (LogReadOptions::delimiter)
  TimeReading time;                ///< the times' unit and window
  BagSelection bag;
  LogReadOptions read_options() const { return {columns, format, ulog, delimiter, time, bag}; }
};

/// One setting: its key, the group and help line it is listed under, and how
/// its value is read and written as text.
struct SettingKey {
  /// Real, Integer: a number; Span: samples or seconds ("10", "0.5s");
  /// Choice: one of `choices`; Text: a name; List: numbers, comma separated
  /// on the command line; Repeat: names, one per flag; Flag: true or false.
  enum class Kind : unsigned char { Real, Integer, Span, Choice, Text, List, Repeat, Flag };
  bool is_array() const { return kind == Kind::List || kind == Kind::Repeat; }
  const char* key;    ///< "q-ee": the flag without its dashes, and the config key
  const char* group;  ///< heading in --help and in config.toml
  const char* help;   ///< one line
  Kind kind;
  std::vector<std::string> choices;  ///< for Kind::Choice
  /// The value of `c` as text: one element, several for an array (none: unset).
  std::vector<std::string> (*get)(const FilterConfig& c);
  /// Sets the value from text (one element, or an array's several); throws
  /// ConfigError naming the key when it is not a valid value.
  void (*set)(FilterConfig& c, const std::vector<std::string>& values);
  /// When config.toml has the key (none: always). The model bank's keys are
  /// left out of a circle run's, which then reads as it always did.
  bool (*written)(const FilterConfig& c) = nullptr;
};

/// Every setting, in the order --help and config.toml list them.
const std::vector<SettingKey>& setting_keys();

/// key.set(c, values), its ConfigError always naming the key first.
void apply_setting(const SettingKey& key, FilterConfig& c, const std::vector<std::string>& values);

/// The text of config.toml for `c`: `header_comment` (one '#' line per line
/// of it), then per group a heading and each key with its help line. Keys
/// without a value (an empty column name), or not `written` for `c`, are
/// left out.
std::string config_toml(const FilterConfig& c, const std::string& header_comment);

/// Reads config text over `start`. Throws InputError "name:line: ..." for an
/// unknown key or a bad value (what the value should be, naming the key).
FilterConfig parse_config_toml(std::string_view text, const std::string& name,
                               FilterConfig start = {});

}  // namespace tsp
