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

namespace {

bool turns(FilterModel m) {
  return m == FilterModel::Ctrv || m == FilterModel::Imm;
}

}  // namespace

std::string candidate_text(const Candidate& c) {
  const FilterSettings& s = c.settings;
  char buf[160];
  if (s.model == FilterModel::Circle)
    std::snprintf(buf, sizeof buf, "window %-5s baseline %-5s  Q %s", c.window.str().c_str(),
                  c.baseline.str().c_str(), matrix_text(s.Q).c_str());
  else if (turns(s.model))
    std::snprintf(buf, sizeof buf, "q-accel %.4g  q-turn %.4g", s.q_accel, s.q_turn);
  else
    std::snprintf(buf, sizeof buf, "q-accel %.4g", s.q_accel);
  return buf;
}

std::string at_bound_text(const Candidate& c) {
  std::string t;
  for (int slot : c.at_bound)
    t.append(t.empty() ? "" : " ").append(slot_name(slot));
  return t;
}

std::string chosen_text(const TuneResult& r) {
  const Candidate& c = r.table[r.chosen];
  const FilterSettings& s = r.settings;
  std::string t = "chosen: ";
  if (s.model == FilterModel::Circle) {
    t.append("fit-window ").append(c.window.str()).append(", baseline ").append(c.baseline.str());
    if (c.stage == "observe" || c.observation_window.value != r.table[0].observation_window.value)
      t.append(", observation-window ").append(c.observation_window.str());
    t.append("; Q = ").append(matrix_text(s.Q)).append(" m^2/s");
  } else {
    t.append("model ").append(to_string(s.model));
    t.append("; q-accel = ").append(fmt("%.4g", s.q_accel)).append(" m^2/s^3");
    if (turns(s.model)) t.append(", q-turn = ").append(fmt("%.4g", s.q_turn)).append(" rad^2/s^3");
  }
  t.append(", R = ").append(matrix_text(s.R)).append(" m^2");
  if (!s.P0.isZero()) t.append(", P0 = ").append(matrix_text(s.P0)).append(" m^2");
  if (r.kept_start) t.append(" (the starting settings: no candidate beat them held-out)");
  return t;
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
  const bool paper = r.settings.model == FilterModel::Circle;
  std::string t = "stage,window,baseline,window_samples,baseline_samples,observation_window,";
  t.append(paper ? "q_ee,q_en,q_nn" : "q_accel,q_turn");
  t.append(",r_ee,r_en,r_nn,p0_ee,p0_nn,train,held_out,iterations,seconds,starts,start_won,");
  t.append("at_bound,chosen,failed\n");
  for (std::size_t i = 0; i < r.table.size(); ++i) {
    const Candidate& c = r.table[i];
    const Mat2 &Q = c.settings.Q, &R = c.settings.R;
    // Appends, not operator+ chains: g++ 12 warns falsely (-Wrestrict) on those.
    t.append(c.stage).append(",").append(c.window.str()).append(",").append(c.baseline.str());
    t.append(",").append(std::to_string(c.window_samples));
    t.append(",").append(std::to_string(c.baseline_samples));
    t.append(",").append(c.observation_window.str());
    if (paper) t.append(",").append(fmt("%.9g", Q(0, 0))).append(",").append(fmt("%.9g", Q(0, 1)));
    t.append(",").append(fmt("%.9g", paper ? Q(1, 1) : c.settings.q_accel));
    if (!paper) t.append(",").append(fmt("%.9g", c.settings.q_turn));
    for (double v :
         {R(0, 0), R(0, 1), R(1, 1), c.settings.P0(0, 0), c.settings.P0(1, 1), c.train, c.held_out})
      t.append(",").append(fmt("%.9g", v));
    t.append(",").append(std::to_string(c.iterations)).append(",").append(fmt("%.3f", c.seconds));
    t.append(",").append(std::to_string(c.starts)).append(",").append(c.start_won);
    t.append(",").append(at_bound_text(c));
    t.append(i == r.chosen ? ",1," : ",0,");
    // The reason as one CSV field: quoted, its quotes doubled.
    if (!c.failed.empty()) {
      std::string q = "\"";
      for (char ch : c.failed)
        q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
      t.append(q).append("\"");
    }
    t.append("\n");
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
  const bool paper = r.settings.model == FilterModel::Circle;
  const std::string how =
      paper
          ? "\nchosen: fit-window " + chosen.window.str() + ", baseline " + chosen.baseline.str() +
                ", the best held-out of " + std::to_string(r.table.size() - 1) +
                " candidates\ntuned with the fit on measurements and the gate's decisions at the "
                "start (a smooth objective, METHOD.md item 4)"
          : std::string("\nmodel ") + to_string(r.settings.model) +
                ": its noise tuned, one candidate (no fit, no spans to choose)\ntuned with no "
                "gate (the run's decisions then depend on the log alone)";
  const Candidate& best = best_tuned(r);
  const std::string scores =
      r.kept_start ? "starting config " + fmt("%.6g", first.held_out) +
                         "; no candidate beat it (best " + fmt("%.6g", best.held_out) +
                         "): these are the starting settings, fit on measurements"
                   : "starting config " + fmt("%.6g", first.held_out) + ", tuned " +
                         fmt("%.6g", chosen.held_out) + "; train " + fmt("%.6g", chosen.train);
  std::string notes;
  if (r.r_from_estimate)
    notes.append("\nR: the logs' noise estimate, kept (tsp-tune --tune-r tunes it too)");
  for (const std::string& b : r.bounds)
    notes.append("\nlower bound: ").append(b);
  for (const std::string& w : r.warnings)
    notes.append("\nwarning: ").append(w);
  return "tsp-tune settings, " + data + "\nobjective: " + objective_words(o.objective, o.horizon) +
         "\nheld-out score (" + r.held_out_scheme + "): " + scores + how +
         "; the gate below is the one given" + notes +
         "\nuse it with: tsp-filter LOG -o OUTDIR --config " + config_name;
}

}  // namespace tsp::tuning
