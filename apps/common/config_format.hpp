#pragma once
// --config files read by CLI11 with tsp's own config grammar
// (lib/io/config_reader.hpp), so that a file means the same to every tool's
// --config and to the library's readers (tsp-report reading a run's
// config.toml).

#include <CLI/CLI.hpp>
#include <istream>
#include <vector>

namespace tsp::cli {

/// Sets `app`'s config formatter to tsp's grammar. Errors in the file come
/// out of app.parse() as CLI::ConfigError "FILE:LINE:COL: what was expected".
void use_tsp_config_format(CLI::App& app);

}  // namespace tsp::cli
