#pragma once
// tsp-tune's method: Q and R by Ceres for each fit window and baseline of a
// coarse grid (then a refinement around the best), each scored on data it
// was not tuned on.
//
//   TuneOptions o;                          // likelihood, diagonal Q and R
//   TuneResult r = tune({log}, FilterSettings{}, o);
//   r.settings;                             // the chosen config
//   r.table[r.chosen].held_out;             // its held-out objective
//   r.table[0].held_out;                    // the starting config's, same data
//
// Objectives (lower is better):
// - likelihood: the negative log-likelihood of the innovations per updated
//   row, 1/2 mean(v' S^-1 v + log det S); no truth needed.
// - truth-rmse: the filtered position RMSE against the log's truth [m].
//   The filter's gain depends on Q relative to R only (scaling Q, R and P0
//   together scales P and S and leaves x unchanged), so against truth R
//   stays as given and Q is tuned.
// - prediction: the RMSE of the predictor at one horizon against the truth
//   then [m]; Q tuned as above. For the paper's predictor (eq. 19-21, on the
//   filtered states) by automatic differentiation through the replay; for
//   the others (cv, ct, lap, auto) through tsp-filter's whole run, with
//   derivatives by central differences (the lap predictor's matching and
//   auto's weights are not written for Jets).
//
// While tuning, the rotation fit uses measurements (METHOD.md item 4) and
// the gate's decisions are the starting noise's (replay.hpp): the decisions
// of the run then do not move with Q and R, and the objective is smooth in
// them. The chosen settings say so. The model bank tunes with no gate (its
// Tracker on Jets would decide at each trial noise).
//
// Q is q I by default, as the defaults' match gives (noise_parameters.hpp);
// R estimated from the logs (measurement-noise auto, the default) stays
// that estimate unless TuneOptions::tune_r: on the real laps the likelihood
// takes R to half the true noise, and held out on the second half of each
// log in data/ and the real flights, keeping the estimate gave 0.95-1.01 of
// the defaults' filtered RMSE against 0.96-1.19 when R was tuned.
//
// The model bank (settings.model cv, ctrv, imm) tunes q-accel (and q-turn
// for ctrv and imm) in Q's place, and R, through its own filter on Jets
// (replay_model). It has no fit, so there is no grid: one candidate, the
// start's spans, tuned ("tuned" in the table).
//
// Held-out score: with several logs, leave one log out; with one, k-fold
// over time blocks (the log cut into k pieces, each filtered on its own).
// The starting config is scored on the same pieces; when no candidate beats
// it there, the start is what the tune gives (TuneResult::kept_start).
//
// A tune never gives up on one candidate: Q and R are bounded below by what
// the logs identify (TuningProblem::set_lower_bounds says why), each
// candidate is solved from TuneOptions::starts starting points, a failed
// one is kept with its reason, and a parameter on its bound or one the
// objective is flat in is named in TuneResult::warnings.
//
// Common mistake: reading a warning-free tune as "every parameter
// identified" when R was not tuned (truth objectives, per-row noise): only
// the free parameters are checked.

#include <array>
#include <cmath>
#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/measurement.hpp"
#include "filter/settings.hpp"
#include "tuning/noise_parameters.hpp"
#include "tuning/replay.hpp"

namespace tsp::tuning {

enum class Objective : unsigned char { Likelihood, TruthRmse, Prediction };
const char* to_string(Objective o);
/// "likelihood", "truth-rmse" or "prediction"; throws ConfigError naming --objective.
Objective parse_objective(const std::string& name);

/// The solver did not reach a usable optimum; what() says why.
class SolverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The objective over a set of logs for one fit window and baseline, as a
/// Ceres GradientProblem with automatic differentiation through the EKF.
class TuningProblem {
 public:
  /// `settings` gives the fit (resolved per log) and the slots that are not
  /// tuned; `horizon` [s] is the prediction objective's. Throws ConfigError
  /// for settings that do not fit a log, SolverError when the filter fails
  /// at the starting noise.
  /// `robust`: the likelihood leaves out the updates that are outliers at
  /// the start (mark_outliers); the filter still takes them. `threads`
  /// prepare and evaluate that many logs at a time (one below 10,000 rows).
  TuningProblem(const std::vector<const PositionLog*>& logs, const FilterSettings& settings,
                Objective objective, const NoiseParameters& parameters, double horizon = 1.0,
                bool robust = false, int threads = 1);

  /// Threads evaluate() replays the logs on: the constructor's, or 1 for
  /// logs too short to be worth more.
  int threads() const { return threads_; }
  /// Updates the likelihood leaves out (robust), over all logs.
  std::size_t outliers() const { return outliers_; }

  const NoiseParameters& parameters() const { return parameters_; }
  /// The free parameters of the settings given (the solver's start).
  std::vector<double> initial() const;
  /// The objective at `theta`; with `gradient`, its derivative by
  /// ceres::AutoDiffFirstOrderFunction. NaN where the filter fails. The
  /// logs replay on the constructor's `threads`.
  double evaluate(const std::vector<double>& theta, std::vector<double>* gradient = nullptr) const;
  /// The objective of the given logs' subset `which` (indices) at `theta`.
  double evaluate_on(const std::vector<std::size_t>& which, const std::vector<double>& theta) const;

  struct Solution {
    std::vector<double> theta;
    double cost = 0;
    int iterations = 0;
    std::vector<int> at_bound;  ///< slots (NoiseSlot) that ended on their lower bound
  };
  /// Minimises from `start` (raised to the lower bounds) within the lower
  /// bounds: a slot that runs below its bound is held there and the others
  /// solved again (an active set), and released when the gradient points
  /// back inside. Throws SolverError when Ceres fails or R ends on its bound
  /// on a log whose noise estimate is its floor (a noiseless log: the
  /// likelihood has no maximum). `threads` replay that many logs at a time.
  Solution solve(std::vector<double> start, int max_iterations = 200, int threads = 1) const;
  /// The same on the subset `which` of the logs.
  Solution solve_on(const std::vector<std::size_t>& which, std::vector<double> start,
                    int max_iterations = 200, int threads = 1) const;

  /// The lower bound of a free or fixed slot (NoiseSlot, in its own units:
  /// the log of a standard deviation), -inf where there is none.
  double lower(int slot) const { return lower_[slot]; }
  /// Why the bound of `slot` is where it is, in words; empty without one.
  const std::string& lower_why(int slot) const { return lower_why_[slot]; }
  /// The bound of `slot` as a variance (R, P0 [m^2]; Q [m^2/s]; q-accel [m^2/s^3]).
  double lower_variance(int slot) const { return std::exp(2 * lower_[slot]); }

  /// The settings with the noise of `theta`.
  FilterSettings settings_for(const std::vector<double>& theta) const;
  std::size_t size() const { return logs_.size(); }
  /// Terms of the objective in log i (updated rows, or rows with an
  /// estimate and truth); they do not depend on Q and R.
  std::size_t terms(std::size_t i) const;

  // The pieces a Ceres functor needs (see tuner.cpp).
  struct Data {
    std::vector<const PositionLog*> logs;
    FilterModel model = FilterModel::Circle;
    std::vector<MotionTrace> traces;         ///< per log, circle: the run's decisions
    std::vector<ResolvedSettings> resolved;  ///< per log, the model bank: its Tracker's
    Objective objective = Objective::Likelihood;
    NoiseParameters parameters;
    std::array<double, kSlots> fixed{};
    Mat2 P0 = Mat2::Zero();
    std::vector<PredictionTarget> targets;  ///< per log, for Objective::Prediction
    std::vector<std::size_t> terms;         ///< per log
    /// The prediction objective of a predictor other than the paper's (its
    /// lap matching and choices are not smooth in Q): tsp-filter's whole run
    /// at the settings, derivatives by central differences.
    bool whole_run = false;
    FilterSettings settings;  ///< for whole_run: the run's, one horizon
  };

 private:
  void set_lower_bounds();
  std::vector<const PositionLog*> logs_;
  FilterSettings settings_;
  NoiseParameters parameters_;
  Data data_;
  std::array<double, kSlots> lower_{};
  std::array<std::string, kSlots> lower_why_{};
  bool noiseless_ = false;  ///< some log's noise estimate is at its floor
  std::size_t outliers_ = 0;
  int threads_ = 1;  ///< logs replayed at a time by evaluate()
};

/// One row of the tuning table.
struct Candidate {
  std::string stage;  ///< "start", "grid", "refine" or "observe" (prediction: observation windows)
  SampleSpan window, baseline;
  SampleSpan observation_window;  ///< the predictor's (searched by the prediction objective)
  int window_samples = 0;         ///< on the first log
  int baseline_samples = 0;
  std::size_t outliers = 0;  ///< updates the likelihood left out (outliers at the start)
  FilterSettings settings;   ///< Q and R tuned on all the data
  double train = 0;          ///< objective on all the data, tuned on all of it
  double held_out = 0;       ///< pooled objective on each fold, tuned without it
  int iterations = 0;        ///< Ceres iterations, all solves of this row
  double seconds = 0;        ///< wall time of this row
  /// Why its solve failed (a boundary, Ceres, the filter): it is kept in the
  /// table and skipped; empty when it did not.
  std::string failed;
  int starts = 0;             ///< starting points of its all-data solve
  std::string start_won;      ///< the one with the best training objective: "warm", "Qx0.1", "Qx10"
  std::vector<int> at_bound;  ///< slots (NoiseSlot) on their lower bound after the all-data solve
  std::vector<std::string> bounds;    ///< its lower bounds in words (TuneResult::bounds)
  std::vector<std::string> warnings;  ///< its unidentifiable parameters (TuneResult::warnings)
};

struct TuneOptions {
  Objective objective = Objective::Likelihood;
  double horizon = 1.0;                           ///< [s] of Objective::Prediction
  std::vector<double> baselines{0.25, 0.5, 1.0};  ///< coarse grid [s]
  std::vector<double> windows{1.5, 2.0, 3.0};     ///< coarse grid [s]
  bool refine = true;                             ///< then midpoints around the best of the grid
  int folds = 2;                 ///< time blocks for the held-out score of one log (>= 2)
  bool full_covariance = false;  ///< full 2x2 Q and R (Cholesky), not diagonal
  /// Q per axis (diag(q_ee, q_nn)) instead of q I (circle; ignored with full_covariance).
  bool q_per_axis = false;
  /// Tune R too where it is estimated from the logs (measurement-noise auto);
  /// otherwise that estimate stays. An R given is always tuned.
  bool tune_r = false;
  int max_iterations = 200;  ///< per Ceres solve
  int threads = 2;           ///< folds (and the logs of one solve) run in parallel
  /// Starting points per candidate: the warm start (the best so far), then
  /// its process noise x0.1 and x10; the best training objective is kept.
  int starts = 3;
  /// Objective::Prediction: the predictor's observation windows [s] tried at
  /// the best fit-window and baseline ("observe" rows).
  std::vector<double> observation_windows{1.0, 2.0, 3.0};
  bool tune_p0 = false;  ///< tune P0's diagonal too (written as p0-*)
  /// Called after each candidate (the row just added to the table).
  std::function<void(const Candidate&)> progress;
  /// Empty when valid, else what is wrong, naming the option.
  std::string problem() const;
};

struct TuneResult {
  std::vector<Candidate> table;  ///< table[0]: the starting config, untuned
  std::size_t chosen = 0;        ///< the best held-out row
  FilterSettings settings;       ///< the chosen config: fit-source measurements, the start's gate
  std::string held_out_scheme;   ///< in words, e.g. "2-fold time blocks of one log"
  std::size_t skipped = 0;       ///< candidates too long for the data
  /// Filtered RMSE against truth on all the data, start and chosen; NaN
  /// without truth in every log.
  double start_truth_rmse = 0, chosen_truth_rmse = 0;
  /// No candidate beat the starting config held-out: its settings are
  /// written (chosen is 0).
  bool kept_start = false;
  std::size_t best = 0;  ///< the best held-out tuned row (chosen, unless kept_start)
  /// R is the logs' noise estimate, not tuned (measurement-noise auto
  /// without TuneOptions::tune_r).
  bool r_from_estimate = false;
  /// The chosen candidate's lower bounds, one line per kind, in words.
  std::vector<std::string> bounds;
  /// A parameter the logs cannot identify, named: on its lower bound, or
  /// the objective flat in it (a factor 2 changes it by less than the
  /// likelihood-ratio test's 95% threshold, or 0.1% of an RMSE).
  std::vector<std::string> warnings;
};

/// The whole tune. Throws ConfigError (bad options, no truth for a truth
/// objective), InputError (logs too short for every window) or SolverError.
TuneResult tune(const std::vector<PositionLog>& logs, const FilterSettings& start,
                const TuneOptions& options);

/// `log` cut into `k` pieces of about equal rows, in time order; each keeps
/// its truth and names its piece in `path`.
std::vector<PositionLog> time_blocks(const PositionLog& log, int k);

}  // namespace tsp::tuning
