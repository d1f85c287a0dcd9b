#pragma once
// The settings of a filter run as command-line flags: one flag per key of
// the library's settings table (lib/run/config_toml.hpp, which also reads
// and writes config.toml), plus the shorthands --q, --sigma and --paper.
// tsp-filter and tsp-tune register them; --config files read through the
// same table.
//
//   CLI::App app;
//   FilterOptions options(app);            // every key, in groups
//   app.parse(argc, argv);
//   const FilterConfig c = options.config();   // throws ConfigError

#include <CLI/CLI.hpp>
#include <deque>
#include <string>
#include <vector>

#include "run/config_toml.hpp"

namespace tsp::cli {

class FilterOptions {
 public:
  /// Registers every setting on `app`, in groups, starting from `initial`,
  /// and sets `app`'s config formatter to tsp's grammar.
  explicit FilterOptions(CLI::App& app, const FilterConfig& initial = {});

  /// The config after parsing: `initial`, then every key given (flag or
  /// config file), the --paper preset under any explicit flag, shorthands
  /// (--q, --sigma) expanded; validated. Throws ConfigError.
  FilterConfig config() const;
  FilterSettings settings() const { return config().settings; }
  ColumnMap columns() const { return config().columns; }

 private:
  struct Registered {
    const SettingKey* key;
    CLI::Option* option;
  };
  CLI::App& app_;
  FilterConfig initial_;
  std::vector<Registered> registered_;
  // What CLI11 stores per key; deques, so that the references it keeps stay valid.
  std::deque<std::string> scalars_;
  std::deque<std::vector<std::string>> lists_;
  std::deque<bool> flags_;
  std::string q_;
  std::string sigma_;
  bool paper_ = false;
};

}  // namespace tsp::cli
