#include "options.hpp"

#include "core/error.hpp"

namespace tsp::cli {

namespace {

const char* kDescription =
    "tsp-tune: the filter's noise (Q, R) and the rotation fit's window and baseline from\n"
    "position logs, written as a config that `tsp-filter --config` reads.\n"
    "\n"
    "For each fit-window and baseline of a coarse grid (then midpoints around the best),\n"
    "Ceres minimises the objective over Q = q I (--q-per-axis: per axis) and R where it\n"
    "is given (an R estimated from the log stays; --tune-r tunes it too), by automatic\n"
    "differentiation through the whole EKF run, and scores the result on data it was\n"
    "not tuned on: leave one log\n"
    "out with several logs, k-fold over time blocks with one. The best held-out row is\n"
    "chosen, unless the starting config (scored on the same pieces) does as well: then\n"
    "the starting settings are written, and it says so. Each candidate is solved from\n"
    "--starts starting Q (the warm start, x0.1, x10), the best training objective kept.\n"
    "Q and R are bounded below by what the data identify: R by the log's noise\n"
    "estimate's 95% lower limit, Q where its variance over the fit window is 1% of R;\n"
    "the output names a parameter on its bound, or one the objective is flat in (a\n"
    "factor 2 below the likelihood-ratio test's 95% threshold), as not identifiable.\n"
    "The likelihood leaves out the innovations that are outliers at the start (NIS\n"
    "beyond chi2(2) 99.9%, scaled to its median); the filter still takes them.\n"
    "Objectives (lower is better):\n"
    "  likelihood   1/2 mean(v' S^-1 v + log det S) over the innovations; no truth needed\n"
    "  truth-rmse   filtered RMSE against the log's truth columns [m]; Q is tuned, R stays\n"
    "               as given (the track depends on Q relative to R only)\n"
    "  prediction   RMSE of the predictor (--predictor) --horizon seconds ahead against\n"
    "               the truth [m]; Q is tuned, R stays as given; for paper by automatic\n"
    "               differentiation, for the others through the whole run (central\n"
    "               differences); it also tries --observation-windows at the best fit\n"
    "While tuning, the fit uses measurements and the gate decides as at the start, so that\n"
    "the objective is smooth in Q and R (METHOD.md item 4); the config keeps fit-source\n"
    "measurements.\n"
    "With --model cv, ctrv or imm (the model bank) it tunes that model's q-accel (and\n"
    "q-turn for ctrv and imm) and R instead, one candidate: the model has no fit, so no\n"
    "window or baseline to search.\n"
    "Every tsp-filter setting (flags or --config) is the starting config, the first row\n"
    "of the table (its fit-window and baseline too; the search uses --windows, --baselines).\n"
    "Several LOGs are one tune over all of them (one config that suits every log), not a\n"
    "batch as in tsp-filter: for a config per log, run tsp-tune once per log (README,\n"
    "*Many flights*).\n"
    "\n"
    "Example: tsp-tune data/eight_gerono_20hz.csv -o tuned.toml --table tuning.csv\n"
    "         tsp-filter data/eight_gerono_20hz.csv -o out/tuned --config tuned.toml\n";

const char* kTuning = "Tuning";

}  // namespace

tuning::TuneOptions TuneCommand::tune_options() const {
  tuning::TuneOptions t = tuning;
  t.objective = tuning::parse_objective(objective_name);
  t.refine = !no_refine;
  if (const std::string p = t.problem(); !p.empty()) throw ConfigError(p);
  return t;
}

void add_tune_options(CLI::App& app, TuneCommand& o) {
  app.description(kDescription);
  app.get_formatter()->column_width(34);
  app.add_option(
         "LOG", o.log_paths,
         "position logs (any format tsp-filter reads) or folders of them, all tuned jointly "
         "(one config)")
      ->required()
      ->configurable(false);
  app.add_option("-o,--output", o.config_path,
                 "config file to write (TOML, for tsp-filter --config)")
      ->required()
      ->configurable(false);
  app.add_option("--table", o.table_path, "tuning table to write (CSV, one row per candidate)")
      ->configurable(false);
  app.add_flag("-q,--quiet", o.quiet, "print nothing but errors")->configurable(false);
  app.add_flag("--json", o.json,
               "print the result as one JSON document on stdout instead (for scripts)")
      ->configurable(false);
  app.add_option("--objective", o.objective_name, "what is minimised")
      ->check(CLI::IsMember({"likelihood", "truth-rmse", "prediction"}))
      ->capture_default_str()
      ->group(kTuning)
      ->configurable(false);
  app.add_option("--horizon", o.tuning.horizon, "prediction horizon of --objective prediction [s]")
      ->capture_default_str()
      ->group(kTuning)
      ->configurable(false);
  app.add_option("--windows", o.tuning.windows, "fit-window grid [s], comma separated")
      ->delimiter(',')
      ->capture_default_str()
      ->group(kTuning)
      ->configurable(false);
  app.add_option("--baselines", o.tuning.baselines, "baseline grid [s], comma separated")
      ->delimiter(',')
      ->capture_default_str()
      ->group(kTuning)
      ->configurable(false);
  app.add_flag("--no-refine", o.no_refine, "the coarse grid only, no midpoints around its best")
      ->group(kTuning)
      ->configurable(false);
  app.add_option("--folds", o.tuning.folds, "time blocks for the held-out score of a single log")
      ->capture_default_str()
      ->group(kTuning)
      ->configurable(false);
  app.add_flag("--full-covariance", o.tuning.full_covariance,
               "tune full 2x2 Q and R (Cholesky factors), not diagonal ones")
      ->group(kTuning)
      ->configurable(false);
  app.add_flag("--q-per-axis", o.tuning.q_per_axis,
               "tune Q per axis, diag(q-ee, q-nn), instead of one q (Q = q I, as the defaults' "
               "match)")
      ->group(kTuning)
      ->configurable(false);
  app.add_flag("--tune-r", o.tuning.tune_r,
               "tune R too where it comes from the log's noise estimate (the default keeps the "
               "estimate: the likelihood's R is biased low on real motion); an R given is "
               "always tuned")
      ->group(kTuning)
      ->configurable(false);
  app.add_option("--starts", o.tuning.starts,
                 "starting Q per candidate: the warm start, then x0.1 and x10 (1 to 3)")
      ->capture_default_str()
      ->group(kTuning)
      ->configurable(false);
  app.add_option("--observation-windows", o.tuning.observation_windows,
                 "--objective prediction: the predictor's observation windows [s] tried at the "
                 "best fit")
      ->delimiter(',')
      ->capture_default_str()
      ->group(kTuning)
      ->configurable(false);
  app.add_flag("--tune-p0", o.tuning.tune_p0,
               "tune P0's diagonal too (the config then gives p0-ee, p0-nn)")
      ->group(kTuning)
      ->configurable(false);
  app.add_option("--max-iterations", o.tuning.max_iterations, "per Ceres solve")
      ->capture_default_str()
      ->group(kTuning)
      ->configurable(false);
  app.set_config("--config", "", "starting settings from a TOML file (tsp-filter's config.toml)");
}

}  // namespace tsp::cli
