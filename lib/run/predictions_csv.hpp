#pragma once
// predictions.csv of a tsp-filter run folder, written and read in one
// place: long form `t,horizon,pe,pn`, at time t the position predicted for
// t + horizon (README, "tsp-filter").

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

/// Appends `p` to `w`: t and the position with 6 decimals, the horizon exactly.
void write_prediction_row(CsvWriter& w, const PredictionRow& p);

/// Parses the text of predictions.csv; every cell must be a number, times
/// must not go back. A run too short to predict has no rows: not an error.
/// Throws InputError "name:line:col: ...".
std::vector<PredictionRow> parse_predictions_csv(std::string_view text, const std::string& name);

}  // namespace tsp
