#pragma once
// predictions.csv of a tsp-filter run folder, written and read in one
// place: long form `t,horizon,pe,pn,p_ee,p_en,p_nn,source`, at time t the
// position predicted for t + horizon, its covariance (calibrated) and the
// predictor that made it (README, "tsp-filter").

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/types.hpp"
#include "io/csv_writer.hpp"
#include "prediction/prediction.hpp"

namespace tsp {

/// The header of predictions.csv, comma separated.
extern const char* const kPredictionColumns;

/// One row of predictions.csv: at time t, the position predicted for t + horizon.
using PredictionRow = Prediction;

/// Appends `p` to `w`: t, the position and the covariance with 6 decimals
/// (1 um, and 1e-6 m^2: below a thousandth of any prediction's), the
/// horizon exactly.
void write_prediction_row(CsvWriter& w, const PredictionRow& p);

/// Parses the text of predictions.csv; t, horizon, pe, pn must be numbers,
/// times must not go back. The covariance and source columns may be absent
/// (a run from before them): NaN and paper. A run too short to predict has
/// no rows: not an error.
/// Throws InputError "name:line:col: ...".
std::vector<PredictionRow> parse_predictions_csv(std::string_view text, const std::string& name);
/// The same, read from `file` a chunk at a time (its text never held whole).
std::vector<PredictionRow> read_predictions_csv(const std::filesystem::path& file);

}  // namespace tsp
