#include "run/predictions_csv.hpp"

#include "run/run_table.hpp"

namespace tsp {

const char* const kPredictionColumns = "t,horizon,pe,pn";

void write_prediction_row(CsvWriter& w, const PredictionRow& p) {
  w.fixed(p.t, 6);
  w.exact(p.horizon);
  w.fixed(p.x.x(), 6);
  w.fixed(p.x.y(), 6);
  w.end_row();
}

std::vector<PredictionRow> parse_predictions_csv(std::string_view text, const std::string& name) {
  detail::RunTable csv(text, name);
  const std::size_t t = csv.column("t"), h = csv.column("horizon");
  const std::size_t pe = csv.column("pe"), pn = csv.column("pn");
  std::vector<PredictionRow> rows;
  while (csv.next()) {
    PredictionRow r;
    r.t = csv.required_number(t);
    if (!rows.empty() && r.t < rows.back().t) csv.fail(t, "time goes back");
    r.horizon = csv.required_number(h);
    r.x = {csv.required_number(pe), csv.required_number(pn)};
    rows.push_back(r);
  }
  return rows;  // a run too short to predict has none: not an error
}

}  // namespace tsp
