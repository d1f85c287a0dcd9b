#include "tuning/tune_report.hpp"

#include <cstdio>

namespace tsp::tuning {

namespace {

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace

std::string matrix_text(const Mat2& M) {
  // Appends, not operator+ chains: g++ 12 warns falsely (-Wrestrict) on those.
  std::string t = "[";
  t.append(fmt("%.4g", M(0, 0))).append(" ").append(fmt("%.4g", M(0, 1)));
  t.append("; ").append(fmt("%.4g", M(1, 0))).append(" ").append(fmt("%.4g", M(1, 1)));
  return t.append("]");
}

std::string objective_words(Objective o, double horizon) {
  switch (o) {
    case Objective::Likelihood:
      return "likelihood (mean negative log-likelihood of the innovations per updated row, "
             "1/2 (v' S^-1 v + log det S))";
    case Objective::TruthRmse:
      return "truth-rmse (filtered position RMSE against the log's truth [m]; R as given)";
    case Objective::Prediction:
      break;
  }
  return "prediction (RMSE of the predicted position " + fmt("%g", horizon) +
         " s ahead against the log's truth [m]; R as given)";
}

std::string table_csv(const TuneResult& r) {
  std::string t =
      "stage,window,baseline,window_samples,baseline_samples,q_ee,q_en,q_nn,r_ee,r_en,r_nn,"
      "train,held_out,iterations,seconds,chosen\n";
  for (std::size_t i = 0; i < r.table.size(); ++i) {
    const Candidate& c = r.table[i];
    const Mat2 &Q = c.settings.Q, &R = c.settings.R;
    // Appends, not operator+ chains: g++ 12 warns falsely (-Wrestrict) on those.
    t.append(c.stage).append(",").append(c.window.str()).append(",").append(c.baseline.str());
    t.append(",").append(std::to_string(c.window_samples));
    t.append(",").append(std::to_string(c.baseline_samples));
    for (double v : {Q(0, 0), Q(0, 1), Q(1, 1), R(0, 0), R(0, 1), R(1, 1), c.train, c.held_out})
      t.append(",").append(fmt("%.9g", v));
    t.append(",").append(std::to_string(c.iterations)).append(",").append(fmt("%.3f", c.seconds));
    t.append(i == r.chosen ? ",1\n" : ",0\n");
  }
  return t;
}

std::string config_header(const std::vector<PositionLog>& logs, const TuneOptions& o,
                          const TuneResult& r, const std::string& config_name) {
  const Candidate& chosen = r.table[r.chosen];
  const Candidate& first = r.table.front();
  std::string data = "tuned on";
  for (std::size_t i = 0; i < logs.size(); ++i)
    data += (i ? ", " : " ") + logs[i].path + " (" + std::to_string(logs[i].rows.size()) + " rows)";
  return "tsp-tune settings, " + data + "\nobjective: " + objective_words(o.objective, o.horizon) +
         "\nheld-out score (" + r.held_out_scheme + "): starting config " +
         fmt("%.6g", first.held_out) + ", tuned " + fmt("%.6g", chosen.held_out) + "; train " +
         fmt("%.6g", chosen.train) + "\nchosen: fit-window " + chosen.window.str() + ", baseline " +
         chosen.baseline.str() + ", the best held-out of " + std::to_string(r.table.size() - 1) +
         " candidates\ntuned with the fit on measurements and no gate (a smooth objective, "
         "METHOD.md item 4); the gate below is the one given\nuse it with: tsp-filter LOG -o "
         "OUTDIR --config " +
         config_name;
}

}  // namespace tsp::tuning
