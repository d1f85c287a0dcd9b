#include "run/predictions_csv.hpp"

#include "core/memory.hpp"
#include "run/run_table.hpp"

namespace tsp {

const char* const kPredictionColumns = "t,horizon,pe,pn,p_ee,p_en,p_nn,source";

void write_prediction_row(CsvWriter& w, const PredictionRow& p) {
  w.fixed(p.t, 6);
  w.recurring(p.horizon);
  w.fixed(p.x.x(), 6);
  w.fixed(p.x.y(), 6);
  w.fixed(p.P(0, 0), 6);
  w.fixed(p.P(0, 1), 6);
  w.fixed(p.P(1, 1), 6);
  w.text(to_string(p.source));
  w.end_row();
}

namespace {

std::vector<PredictionRow> parse_rows(detail::RunTable& csv) {
  const std::size_t t = csv.column("t"), h = csv.column("horizon");
  const std::size_t pe = csv.column("pe"), pn = csv.column("pn");
  // A run from before covariances and sources: NaN, and the paper's predictor.
  const std::size_t pee = csv.column("p_ee", false), pen = csv.column("p_en", false),
                    pnn = csv.column("p_nn", false), source = csv.column("source", false);
  std::vector<PredictionRow> rows;
  rows.reserve(csv.rows_hint());
  prefer_huge_pages(rows.data(), rows.capacity() * sizeof(rows[0]));
  while (csv.next()) {
    PredictionRow r;
    r.t = csv.required_number(t);
    if (!rows.empty() && r.t < rows.back().t) csv.fail(t, "time goes back");
    r.horizon = csv.required_number(h);
    r.x = {csv.required_number(pe), csv.required_number(pn)};
    // Read before the comma initializer: a bad cell throwing inside it would
    // leave it short, which Eigen asserts on while the exception unwinds.
    const double p_ee = csv.number(pee), p_en = csv.number(pen), p_nn = csv.number(pnn);
    r.P << p_ee, p_en, p_en, p_nn;
    if (source != detail::RunTable::kAbsent) {
      const auto k = parse_predictor(csv.text(source));
      if (!k || *k == PredictorKind::Auto)
        csv.fail(source, "expected a predictor (paper, cv, ct, lap), found '" +
                             std::string(csv.text(source)) + "'");
      r.source = *k;
    }
    rows.push_back(r);
  }
  return rows;  // a run too short to predict has none: not an error
}

}  // namespace

std::vector<PredictionRow> parse_predictions_csv(std::string_view text, const std::string& name) {
  detail::RunTable csv(text, name);
  return parse_rows(csv);
}

std::vector<PredictionRow> read_predictions_csv(const std::filesystem::path& file) {
  detail::RunTable csv(file);
  return parse_rows(csv);
}

}  // namespace tsp
