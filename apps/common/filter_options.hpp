#pragma once
// The settings of a filter run as command-line flags and config-file keys:
// one table for tsp-filter's flags, its --config files, the config.toml it
// writes into each run folder, and (later) the files tsp-tune writes.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "filter/settings.hpp"
#include "io/position_log_reader.hpp"

namespace tsp::cli {

class FilterOptions {
 public:
  /// Registers every setting on `app`, in groups, starting from `initial`.
  FilterOptions(CLI::App& app, const FilterSettings& initial = {}, const ColumnMap& columns = {});

  /// The settings after parsing: the --paper preset under any explicit
  /// flag, shorthands (--q, --sigma) expanded. Throws ConfigError.
  FilterSettings settings() const;
  const ColumnMap& columns() const { return columns_; }

  /// The config file (TOML) that reproduces `s` and `columns` through --config.
  static std::string to_config(const FilterSettings& s, const ColumnMap& columns,
                               const std::string& header_comment);

 private:
  CLI::App& app_;
  FilterSettings s_;
  ColumnMap columns_;
  std::string fit_window_, baseline_, observation_window_, predictor_baseline_;
  std::string fit_source_, speed_source_, heading_;
  double q_ee_, q_en_, q_nn_, r_ee_, r_en_, r_nn_, p0_ee_, p0_en_, p0_nn_;
  double q_ = 0, sigma_ = 0;
  bool paper_ = false;
};

}  // namespace tsp::cli
