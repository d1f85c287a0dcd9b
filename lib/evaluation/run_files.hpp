#pragma once
// What tsp-report reads: a tsp-filter output folder (track.csv,
// predictions.csv) and a truth file (the position-log contract, or TUM).

#include <filesystem>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "evaluation/association.hpp"

namespace tsp::eval {

/// One row of track.csv. Lost rows and the cells a row leaves empty are NaN.
struct TrackRow {
  double t = 0;
  Vec2 x = Vec2::Zero();  ///< filtered position [m]
  Mat2 P = Mat2::Zero();  ///< its covariance [m^2]
  std::string status, reset;
  Vec2 innovation = Vec2::Zero();
  double nis = 0;
  bool has_estimate() const { return status != "lost" && x.allFinite(); }
};

/// One row of predictions.csv: at time t, the position predicted for t + horizon.
struct PredictionRow {
  double t = 0, horizon = 0;
  Vec2 x = Vec2::Zero();
};

struct RunFiles {
  std::filesystem::path dir;
  std::vector<TrackRow> track;
  std::vector<PredictionRow> predictions;
};

/// Parses the text of track.csv (`name` for messages); throws InputError
/// "name:line:col: ..." on a missing column, a malformed number or status.
std::vector<TrackRow> parse_track_csv(const std::string& text, const std::string& name);
std::vector<PredictionRow> parse_predictions_csv(const std::string& text, const std::string& name);

/// Reads track.csv and predictions.csv of a tsp-filter output folder; throws
/// InputError naming the folder when it is not one.
RunFiles read_run_folder(const std::filesystem::path& dir);

/// Truth positions from a file: a TUM trajectory (`t x y z qx qy qz qw`,
/// space separated, '#' comments; taken when the first data line has eight
/// numbers and no comma) or a CSV of the position-log contract, whose
/// truth_pe,truth_pn columns are the truth when present and pe,pn otherwise.
/// Rows without truth are left out (gaps). Throws InputError.
TimedPath read_truth_file(const std::string& path);

}  // namespace tsp::eval
