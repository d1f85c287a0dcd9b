#pragma once
// What tsp-report gathers for one run before it evaluates it: the run
// folder's tables, the log the run read (raw measurements, their R, maybe
// truth) and the truth to score against.

#include <filesystem>
#include <optional>
#include <set>
#include <string>

#include "evaluation/report.hpp"
#include "io/log_formats.hpp"

namespace tsp::eval {

/// A run's inputs, named `name`: its folder `dir` (read with lib/run), the
/// log at `log_path` read with the columns of the run's config.toml (rows
/// without their own noise get its R), and the truth: `truth_file` when
/// given (its path in `truth_path`), else the log's truth columns, else none.
/// `truth_source` says which. A truth file in latitude and longitude is
/// read again (with `truth_reading`) around the log's origin. Throws
/// InputError naming the file at fault.
RunInput load_run(const std::filesystem::path& dir, const std::string& log_path,
                  const std::optional<TimedPath>& truth_file, const std::string& truth_path,
                  const std::string& name, std::string& truth_source,
                  const LogReadOptions& truth_reading = {});

/// An interceptor's positions over time from any log tsp reads (the CSV
/// contract, TUM): its rows with a position (pe, pn), gaps left out.
/// Throws InputError naming the file when it has none.
TimedPath read_interceptor_log(const std::string& path);

/// A name for the run in tables: its folder's name, made unique among
/// `taken` (which it joins) and CSV-safe.
std::string run_name(const std::filesystem::path& dir, std::set<std::string>& taken);

}  // namespace tsp::eval
