#pragma once
// The config files of every tool (tsp-filter's config.toml, the files
// --config reads): the subset of TOML that tsp writes, read in one place.
//
//   # a comment
//   fit-window="2s"          # a quoted string (\" and \\ escaped)
//   q-ee=0.5                 # a number, true/false, or a bare word
//   horizons=[0.5,1,2,3]     # an array of those
//
// One `key = value` per line, spaces around '=' allowed; blank lines and
// '#' comments skipped (also after a value). Sections (`[name]`) and values
// over several lines are not TOML we write, and are refused.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace tsp {

struct ConfigEntry {
  std::string key;
  std::vector<std::string> values;  ///< one for a scalar; the elements of an array
  bool array = false;               ///< written as [...]
  std::size_t line = 0;             ///< 1-based, for messages
};

/// Parses `text` (the file `name`, for messages). Throws InputError
/// "name:line:col: ..." on a line that is not `key = value`, an unclosed
/// quote or array, or a key given twice.
std::vector<ConfigEntry> parse_config(std::string_view text, const std::string& name);

/// `value` as a config value: a number or true/false as it is, anything
/// else in double quotes with '"' and '\' escaped.
std::string config_scalar(const std::string& value);

/// `values` as an array: elements bare where that reads back the same
/// (no ',', '"', '[', ']', '#' and no space at either end), else quoted.
std::string config_array(const std::vector<std::string>& values);

}  // namespace tsp
