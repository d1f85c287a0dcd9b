#pragma once
// --config files read by CLI11 with tsp's own config grammar
// (lib/io/config_reader.hpp), so that a file means the same to every tool's
// --config and to the library's readers (tsp-report reading a run's
// config.toml).

#include <CLI/CLI.hpp>
#include <istream>
#include <string>
#include <vector>

namespace tsp::cli {

/// Sets `app`'s config formatter to tsp's grammar. Errors in the file come
/// out of app.parse() as CLI::ConfigError "FILE:LINE:COL: what was expected";
/// with `filter_settings`, so does a bad value of a filter setting (a
/// number that is not one, a choice not offered).
void use_tsp_config_format(CLI::App& app, bool filter_settings = false);

/// "0.5,1" and ["0.5", "1"] alike as 0.5 and 1; an empty item ("0.5,,1",
/// "1,") kept, as '', for the setting to refuse (CLI11's delimiter drops it).
std::vector<std::string> split_items(const std::vector<std::string>& values);

/// CLI::PositiveNumber with a message in tsp's words ("expected a number >
/// 0, got 'fast'"), not CLI11's range of 0 to 1.8e308 written out in full.
CLI::Validator positive_number();

}  // namespace tsp::cli
