#pragma once
// report.json, tsp-report's machine-readable result: per run the counts,
// the errors against truth, per horizon the prediction errors, the
// consistency tests and the innovations' whiteness, the coverage of the
// predicted covariances (pooled and per predictor) and the interception.

#include <filesystem>
#include <string>
#include <vector>

#include "evaluation/report.hpp"

namespace tsp::eval {

/// Where a run's inputs came from, as report.json records them.
struct RunSource {
  std::filesystem::path folder;
  std::string log;           ///< the log the run read
  std::string truth_source;  ///< empty: no truth
};

/// The text of report.json for `runs` (and their `sources`, same order);
/// `outputs`, when not empty, lists the files written beside it.
std::string report_json(const std::vector<RunReport>& runs, const std::vector<RunSource>& sources,
                        const ReportSettings& settings,
                        const std::vector<std::string>& outputs = {});

}  // namespace tsp::eval
