#pragma once
// What tsp-tune writes and prints about a tune, as text: the tuning table
// (one CSV row per candidate), the header of the config it writes (the
// data, the objective, the scores and how to use it), and a 2x2 matrix on
// one line.
//
//   const TuneResult r = tune(logs, start, options);
//   const std::string header = config_header(logs, options, r, "tuned.toml");  // above r.settings
//   out.stage("tuning.csv", table_csv(r));
//   std::printf("Q = %s\n", matrix_text(r.settings.Q).c_str());
//
// The table gives Q, R and the objectives to 9 significant digits; the
// header and the printed matrices, which are for people, to 4 to 6.

#include <string>
#include <vector>

#include "core/measurement.hpp"
#include "core/types.hpp"
#include "tuning/tuner.hpp"

namespace tsp::tuning {

/// "[a b; c d]", each to 4 significant digits.
std::string matrix_text(const Mat2& M);

/// A candidate's spans and process noise as tsp-tune's progress line shows
/// them: "window 2s    baseline 0.5s   Q [...]", or for the model bank
/// "q-accel 1.2 q-turn 0.05" (q-turn for ctrv and imm).
std::string candidate_text(const Candidate& c);

/// The best tuned row (the chosen one, unless the start was kept).
inline const Candidate& best_tuned(const TuneResult& r) {
  return r.table[r.best];
}

/// The slots of c.at_bound by name, space separated ("r_ee r_nn"); empty without.
std::string at_bound_text(const Candidate& c);

/// "chosen: fit-window 2s, baseline 0.5s; Q = [...] m^2/s, R = [...] m^2", or
/// for the model bank its q-accel (and q-turn) and R.
std::string chosen_text(const TuneResult& r);

/// The objective in words, with its unit, as the config's header names it.
std::string objective_words(Objective o, double horizon);

/// The tuning table: a header line, then one row per candidate of r.table
/// (stage, window, baseline, their samples, observation_window, Q, R, p0_ee,
/// p0_nn, train, held_out, iterations, seconds, starts, start_won,
/// at_bound, chosen 0/1, failed); for the model bank q_accel, q_turn in
/// the place of Q's three columns.
std::string table_csv(const TuneResult& r);

/// The comment lines (without '#') that head the tuned config: the logs
/// and their rows, the objective, the held-out scores of the start and the
/// chosen candidate, what was chosen, how it was tuned, and the tsp-filter
/// command that uses `config_name`.
std::string config_header(const std::vector<PositionLog>& logs, const TuneOptions& o,
                          const TuneResult& r, const std::string& config_name);

}  // namespace tsp::tuning
