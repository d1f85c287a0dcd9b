#include "options.hpp"

#include "config_format.hpp"

namespace tsp::cli {

namespace {
const char* kDescription =
    "tsp-report: an evaluation of tsp-filter runs, as tables, plots and one HTML page.\n"
    "\n"
    "Reads each RUN_DIR (a tsp-filter output folder: track.csv, predictions.csv,\n"
    "summary.json), the log it names (raw measurements, truth columns) or a separate\n"
    "--truth file, matches estimate and truth in time, and writes into OUTDIR:\n"
    "summary.csv (one row per run), horizons.csv (prediction error per horizon),\n"
    "errors.csv (per step), consistency.csv (NEES, NIS chi-square tests),\n"
    "autocorrelation.csv (innovations), report.json, PNG plots and report.html.\n"
    "\n"
    "Example: tsp-report out/eight out/eight-gated -o out/report\n";
}  // namespace

void add_report_options(CLI::App& app, ReportCommand& o) {
  app.description(kDescription);
  app.get_formatter()->column_width(34);
  app.add_option("RUN_DIR", o.run_dirs, "tsp-filter output folders (one or more)")
      ->required()
      ->configurable(false);
  app.add_option("-o,--output", o.out_dir, "output folder (created if missing)")
      ->required()
      ->configurable(false)
      ->group("Output");
  app.add_flag("--no-plots", o.no_plots, "write the tables only (no PNGs, no report.html)")
      ->group("Output");
  app.add_flag("-q,--quiet", o.quiet, "print nothing but errors")->group("Output");
  app.add_option("--truth", o.truth_path,
                 "truth file (CSV of the log contract, or TUM); default: the log's truth columns")
      ->group("Time association");
  app.add_option("--time-offset", o.settings.association.time_offset,
                 "added to truth times before matching [s]")
      ->capture_default_str()
      ->group("Time association");
  app.add_option("--max-dt", o.settings.association.max_dt,
                 "truth must lie this close on both sides of an estimate [s]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber)
      ->group("Time association");
  app.add_option("--intercept", o.settings.intercept_horizon,
                 "interception horizon of the final-point error in summary.csv [s] "
                 "(default: each run's longest)")
      ->check(CLI::PositiveNumber)
      ->group("Metrics");
  app.set_config("--config", "", "read options from a TOML file (key=value, keys as the flags)");
  use_tsp_config_format(app);
  app.allow_config_extras(false);  // a misspelt key is an error, not a silent default
}

}  // namespace tsp::cli
