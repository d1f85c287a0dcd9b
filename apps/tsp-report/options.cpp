#include "options.hpp"

#include <cmath>
#include <cstdio>

#include "batch.hpp"
#include "config_format.hpp"
#include "core/error.hpp"
#include "number_list.hpp"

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
    "autocorrelation.csv (innovations), horizons_by_source.csv (per predictor),\n"
    "report.json, PNG plots and report.html; with an interceptor, the aim point and\n"
    "miss distance per decision (interception.csv, interception_by_source.csv).\n"
    "\n"
    "Many runs: a folder that is not a run folder stands for the run folders in it\n"
    "(tsp-filter's batch output); each run is one row of the same tables. With more\n"
    "than one run, a run that cannot be read or scored is one line on stderr and is\n"
    "left out, the others are reported, and the exit code is 1.\n"
    "\n"
    "Example: tsp-report out/eight out/eight-gated -o out/report\n"
    "         tsp-report out/batch -o out/batch-report -j 2   # every run of a tsp-filter batch\n"
    "         tsp-report out/eight --interceptor 0,-30 --interceptor-speed 10 -o out/r\n";
}  // namespace

void add_report_options(CLI::App& app, ReportCommand& o) {
  app.description(kDescription);
  app.get_formatter()->column_width(34);
  app.add_option("RUN_DIR", o.run_dirs,
                 "tsp-filter output folders (one or more), or folders of them (a batch's -o)")
      ->required()
      ->configurable(false);
  app.add_option("-o,--output", o.out_dir, "output folder (created if missing)")
      ->required()
      ->configurable(false)
      ->group("Output");
  app.add_flag("--no-plots", o.no_plots, "write the tables only (no PNGs, no report.html)")
      ->group("Output");
  app.add_flag("--no-js", o.no_js,
               "report.html with the PNG plots only, no script (default: interactive plots, "
               "Chart.js inlined)")
      ->group("Output");
  app.add_flag("-q,--quiet", o.quiet, "print nothing but errors")->group("Output");
  app.add_flag("--json", o.json,
               "print report.json on stdout instead of the summary, with the runs that failed")
      ->configurable(false)
      ->group("Output");
  o.jobs = default_jobs();
  app.add_option("-j,--jobs", o.jobs, "runs evaluated at once (default: every core)")
      ->check(tsp::cli::positive_number())
      ->configurable(false)
      ->group("Output");
  app.add_option("--truth", o.truth_path,
                 "truth file (any log format: CSV of the log contract, TUM, EuRoC ground truth, "
                 "ULog); default: the log's truth columns")
      ->group("Time association");
  // The truth file's reading, as tsp-filter's --format, --delimiter, --time-scale for a log.
  app.add_option("--truth-format", o.truth_reading.format,
                 "the truth file's format: auto (recognised), ulog, euroc, tum or csv")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "ulog", "euroc", "tum", "csv"}))
      ->group("Time association");
  app.add_option("--truth-delimiter", o.truth_reading.delimiter,
                 "a CSV truth file's field separator: auto, comma, tab, semicolon or space")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "comma", "tab", "semicolon", "space"}))
      ->group("Time association");
  app.add_option("--truth-time-scale", o.truth_reading.time.scale,
                 "the unit of the truth file's times: s, ms, us, ns; auto: seconds, refused with "
                 "a hint when doubtful (EuRoC is ns by its format)")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "s", "ms", "us", "ns"}))
      ->group("Time association");
  app.add_option("--time-offset", o.settings.association.time_offset,
                 "added to truth times before matching [s]")
      ->capture_default_str()
      ->group("Time association");
  app.add_option("--max-dt", o.settings.association.max_dt,
                 "truth must lie this close on both sides of an estimate (nearest: to it) [s]")
      ->capture_default_str()
      ->check(tsp::cli::positive_number())
      ->group("Time association");
  app.add_option("--association", o.association,
                 "how estimate and truth are paired: interpolate (truth on both sides within "
                 "--max-dt, interpolated) or nearest (as evo: the nearest stamp within --max-dt)")
      ->capture_default_str()
      ->check(CLI::IsMember({"interpolate", "nearest"}))
      ->group("Time association");
  app.add_option("--intercept", o.settings.intercept_horizon,
                 "interception horizon of the final-point error in summary.csv [s] "
                 "(default: each run's longest)")
      ->check(tsp::cli::positive_number())
      ->group("Metrics");
  app.add_option("--from-t", o.from_t,
                 "score from this time on: track rows and predictions made at t >= T [s]")
      ->type_name("T")
      ->group("Metrics");
  auto* at = app.add_option("--interceptor", o.interceptor,
                            "a fixed interceptor position east,north [m]: the aim point and miss "
                            "distance at each decision (interception.csv)")
                 ->type_name("E,N")
                 ->group("Interception");
  app.add_option("--interceptor-log", o.interceptor_log,
                 "the interceptor's positions over time instead (any log tsp reads), "
                 "interpolated to each decision time; must cover them all")
      ->type_name("FILE")
      ->excludes(at)
      ->group("Interception");
  app.add_option("--interceptor-speed", o.interceptor_speed,
                 "the interceptor's speed [m/s], with --interceptor or --interceptor-log")
      ->type_name("V")
      ->group("Interception");
  app.set_config("--config", "", "read options from a TOML file (key=value, keys as the flags)");
  use_tsp_config_format(app);
  app.allow_config_extras(false);  // a misspelt key is an error, not a silent default
}

void resolve_report_options(const CLI::App& app, ReportCommand& o) {
  o.settings.association.method = eval::parse_association_method(o.association);
  if (!std::isfinite(o.settings.association.time_offset))
    throw ConfigError("--time-offset: expected a finite number");
  if (app.count("--from-t") > 0) {
    if (!std::isfinite(o.from_t)) throw ConfigError("--from-t: expected a finite time [s]");
    o.settings.from_t = o.from_t;
  }
  const bool where = !o.interceptor.empty() || !o.interceptor_log.empty();
  const bool speed = app.count("--interceptor-speed") > 0;
  if (!where && !speed) return;
  if (!where)
    throw ConfigError("--interceptor-speed: needs --interceptor E,N or --interceptor-log FILE");
  if (!speed)
    throw ConfigError(std::string(o.interceptor.empty() ? "--interceptor-log" : "--interceptor") +
                      ": needs --interceptor-speed V [m/s]");
  if (!(o.interceptor_speed > 0) || !std::isfinite(o.interceptor_speed)) {
    char got[32];
    std::snprintf(got, sizeof got, "%g", o.interceptor_speed);
    throw ConfigError(
        std::string("--interceptor-speed: expected a positive finite speed [m/s], got ") + got);
  }
  eval::Interceptor& i = o.settings.interceptor.emplace();
  i.speed = o.interceptor_speed;
  if (!o.interceptor.empty()) {
    const std::vector<double> p = number_list("--interceptor", o.interceptor, 2);
    i.fixed = {p[0], p[1]};
  }
  i.log_name = o.interceptor_log;
}

}  // namespace tsp::cli
