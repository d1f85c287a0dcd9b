// tsp-report: how good a track and its predictions are, from tsp-filter
// output folders and truth, as CSV tables, PNG plots and one HTML page.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "evaluation/report.hpp"
#include "filter_options.hpp"
#include "io/atomic_output.hpp"
#include "io/position_log_reader.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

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

const std::vector<std::string> kPlots = {"path.png", "error_time.png", "horizons.png",
                                         "consistency.png"};

// What tsp-filter's summary.json says about the run: the log it read.
std::string log_of_run(const fs::path& dir) {
  const fs::path summary = dir / "summary.json";
  json j;
  try {
    j = json::parse(tsp::read_file(summary));
  } catch (const json::exception& e) {
    throw tsp::InputError(summary.string(), 0, 0, std::string("not JSON: ") + e.what());
  }
  if (!j.is_object() || j.value("tool", "") != "tsp-filter" || !j.contains("input") ||
      !j["input"].is_string())
    throw tsp::InputError(summary.string(), 0, 0,
                          "not a tsp-filter summary (expected \"tool\": \"tsp-filter\" and "
                          "\"input\": the log path)");
  return j["input"].get<std::string>();
}

// What the run's config.toml says about its log: the column names it
// mapped (col-*, ignore-*) and the measurement covariance of rows without one.
struct RunConfig {
  tsp::ColumnMap columns;
  tsp::Mat2 R = tsp::FilterSettings{}.R;
};

RunConfig config_of_run(const fs::path& dir) {
  const fs::path config = dir / "config.toml";
  if (!fs::exists(config)) return {};
  CLI::App app;
  tsp::cli::FilterOptions options(app);
  app.set_config("--config");
  app.allow_config_extras(true);  // only the log's columns and R matter here
  std::vector<std::string> args{config.string(), "--config"};  // CLI11 takes them reversed
  try {
    app.parse(args);
    return {options.columns(), options.settings().R};
  } catch (const CLI::ParseError& e) {
    throw tsp::InputError(config.string(), 0, 0, e.what());
  } catch (const tsp::ConfigError& e) {
    throw tsp::InputError(config.string(), 0, 0, e.what());
  }
}

// One run's inputs: its folder, its log (raw measurements, R, maybe truth)
// and the truth to score it against; `truth_source` says where that came from.
tsp::eval::RunInput load_run(const std::string& d, const std::string& log_path,
                             const std::optional<tsp::eval::TimedPath>& truth_file,
                             const std::string& truth_path, const std::string& name,
                             std::string& truth_source) {
  tsp::eval::RunInput in;
  in.files = tsp::eval::read_run_folder(d);
  if (!fs::exists(log_path))
    throw tsp::InputError(log_path, 0, 0,
                          "the log named by " + (fs::path(d) / "summary.json").string() +
                              " is not there (run tsp-report from where tsp-filter ran)");
  const RunConfig config = config_of_run(d);
  const tsp::PositionLog log = tsp::read_position_log(log_path, config.columns);
  in.name = name;
  in.measurements = log.rows;
  for (tsp::Measurement& m : in.measurements)
    if (!m.has_noise) m.R = config.R;
  if (truth_file) {
    in.truth = *truth_file;
    truth_source = truth_path;
  } else if (log.has_truth()) {
    for (std::size_t i = 0; i < log.rows.size(); ++i)
      if (log.truth[i].allFinite()) {
        in.truth.t.push_back(log.rows[i].t);
        in.truth.p.push_back(log.truth[i]);
      }
    truth_source = log_path + " (truth_pe, truth_pn)";
  }
  return in;
}

// A name for the run in tables: its folder's name, made unique and CSV-safe.
std::string run_name(const fs::path& dir, std::set<std::string>& taken) {
  std::string base = fs::absolute(dir).lexically_normal().filename().string();
  if (base.empty()) base = fs::absolute(dir).lexically_normal().parent_path().filename().string();
  for (char& c : base)
    if (c == ',' || c == '"' || c == '\n') c = '_';
  std::string name = base;
  for (int k = 2; taken.count(name); ++k)
    name = base + "-" + std::to_string(k);
  taken.insert(name);
  return name;
}

json stats_json(const tsp::eval::ErrorStats& s) {
  return {{"count", s.count}, {"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median},
          {"p5", s.p5},       {"p95", s.p95},   {"max", s.max}};
}

json position_json(const tsp::eval::PositionErrors& e) {
  return {{"norm", stats_json(e.norm)},
          {"east", stats_json(e.east)},
          {"north", stats_json(e.north)},
          {"bias", {e.bias.x(), e.bias.y()}}};
}

json chi_square_json(const std::optional<tsp::eval::ChiSquareTest>& c) {
  if (!c) return nullptr;
  return {{"count", c->count},
          {"dof", c->dof},
          {"confidence", c->confidence},
          {"mean", c->mean},
          {"interval", {c->lower, c->upper}},
          {"fraction_inside", c->fraction_inside},
          {"mean_interval", {c->mean_lower, c->mean_upper}},
          {"mean_inside", c->mean_inside}};
}

json acf_json(const std::optional<tsp::eval::Autocorrelation>& a) {
  if (!a) return nullptr;
  return {{"n", a->n}, {"band", a->band}, {"rho", a->rho}, {"outside", a->outside}};
}

json run_json(const tsp::eval::RunReport& r, const fs::path& dir, const std::string& log,
              const std::string& truth_source) {
  const tsp::eval::StatusCounts& c = r.counts;
  json j;
  j["name"] = r.name;
  j["folder"] = dir.string();
  j["log"] = log;
  j["truth"] = truth_source.empty() ? json(nullptr) : json(truth_source);
  j["rows"] = {{"all", c.rows},    {"updated", c.updated}, {"predicted", c.predicted},
               {"gated", c.gated}, {"reset", c.reset},     {"lost", c.lost}};
  j["resets"] = {{"first-fix", c.reset_first_fix},
                 {"gap", c.reset_gap},
                 {"gated", c.reset_gated},
                 {"numerical", c.reset_numerical}};
  j["matched"] = r.matched;
  j["unmatched"] = r.unmatched;
  if (r.track) {
    j["filtered"] = position_json(r.track->filtered);
    if (r.track->raw.norm.count)
      j["raw"] = position_json(r.track->raw);
    else
      j["raw"] = nullptr;
    j["ratio"] = std::isfinite(r.track->ratio) ? json(r.track->ratio) : json(nullptr);
  }
  json horizons = json::array();
  for (std::size_t k = 0; k < r.horizons.size(); ++k) {
    const tsp::eval::HorizonErrors& h = r.horizons[k];
    json hj = {{"horizon", h.horizon},
               {"against", r.horizons_against_truth ? "truth" : "measurements"},
               {"count", h.norm.count},
               {"unmatched", r.horizon_unmatched[k]},
               {"error", stats_json(h.norm)}};
    if (h.along.count) {
      hj["along_track"] = stats_json(h.along);
      hj["along_track_bias"] = h.along_bias;
      hj["cross_track"] = stats_json(h.cross);
    }
    if (!r.horizons_against_truth) {
      // A measurement's noise adds trace(R) to the mean squared error.
      hj["measurement_noise_ms"] = r.horizon_noise[k];
      hj["rmse_noise_removed"] =
          std::sqrt(std::max(0.0, h.norm.rmse * h.norm.rmse - r.horizon_noise[k]));
    }
    horizons.push_back(hj);
  }
  j["horizons"] = horizons;
  if (r.intercept && r.horizons_against_truth)
    j["intercept"] = {{"horizon", r.intercept->horizon}, {"error", stats_json(r.intercept->norm)}};
  else
    j["intercept"] = nullptr;
  j["nees"] = chi_square_json(r.nees);
  j["nis"] = chi_square_json(r.nis);
  j["innovation_autocorrelation"] = {{"east", acf_json(r.innovation_east)},
                                     {"north", acf_json(r.innovation_north)}};
  return j;
}

// Runs the plot script (matplotlib, Agg) on the tables in `dir`; it writes
// the PNGs and report.html beside them. Throws OutputError with its last
// line of stderr when it fails.
void run_plot_script(const fs::path& dir) {
  const fs::path err = dir / "plot-report.stderr";
  const pid_t pid = ::fork();
  if (pid < 0) throw tsp::OutputError("cannot start the plot script");
  if (pid == 0) {
    const int fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, STDERR_FILENO);
      ::dup2(fd, STDOUT_FILENO);
    }
    const std::string d = dir.string();
    ::execl(TSP_PLOT_PYTHON, TSP_PLOT_PYTHON, TSP_PLOT_SCRIPT, d.c_str(),
            static_cast<char*>(nullptr));
    std::fprintf(stderr, "cannot run %s\n", TSP_PLOT_PYTHON);
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return;
  std::string text = fs::exists(err) ? tsp::read_file(err) : std::string();
  while (!text.empty() && text.back() == '\n')
    text.pop_back();
  const std::size_t nl = text.rfind('\n');
  throw tsp::OutputError(std::string("plotting failed (") + TSP_PLOT_SCRIPT +
                         "): " + (nl == std::string::npos ? text : text.substr(nl + 1)) +
                         " (--no-plots writes the tables only)");
}

// A scratch folder for the plot script's input and output, removed on exit.
class ScratchDir {
 public:
  ScratchDir() {
    std::string tmpl = (fs::temp_directory_path() / "tsp-report.XXXXXX").string();
    if (!::mkdtemp(tmpl.data())) throw tsp::OutputError("cannot create a temporary folder");
    path_ = tmpl;
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(kDescription, "tsp-report");
  app.get_formatter()->column_width(34);
  std::vector<std::string> run_dirs;
  std::string out_dir, truth_path;
  bool quiet = false, no_plots = false;
  tsp::eval::ReportSettings settings;
  app.add_option("RUN_DIR", run_dirs, "tsp-filter output folders (one or more)")
      ->required()
      ->configurable(false);
  app.add_option("-o,--output", out_dir, "output folder (created if missing)")
      ->required()
      ->configurable(false)
      ->group("Output");
  app.add_flag("--no-plots", no_plots, "write the tables only (no PNGs, no report.html)")
      ->group("Output");
  app.add_flag("-q,--quiet", quiet, "print nothing but errors")->group("Output");
  app.add_option("--truth", truth_path,
                 "truth file (CSV of the log contract, or TUM); default: the log's truth columns")
      ->group("Time association");
  app.add_option("--time-offset", settings.association.time_offset,
                 "added to truth times before matching [s]")
      ->capture_default_str()
      ->group("Time association");
  app.add_option("--max-dt", settings.association.max_dt,
                 "truth must lie this close on both sides of an estimate [s]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber)
      ->group("Time association");
  app.add_option("--intercept", settings.intercept_horizon,
                 "interception horizon of the final-point error in summary.csv [s] "
                 "(default: each run's longest)")
      ->check(CLI::PositiveNumber)
      ->group("Metrics");
  app.set_config("--config", "", "read options from a TOML file (key=value, keys as the flags)");
  app.allow_config_extras(false);  // a misspelt key is an error, not a silent default

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::fprintf(stderr, "tsp-report: error: %s (see --help)\n", e.what());
    return 2;
  }
  if (!std::isfinite(settings.association.time_offset)) {
    std::fprintf(stderr, "tsp-report: error: --time-offset: expected a finite number\n");
    return 2;
  }

  try {
    // Inputs are every file read; no output may replace one of them.
    std::vector<fs::path> inputs;
    for (const std::string& d : run_dirs)
      for (const char* f : {"track.csv", "predictions.csv", "summary.json", "config.toml"})
        inputs.push_back(fs::path(d) / f);
    if (!truth_path.empty()) inputs.emplace_back(truth_path);
    if (auto* c = app.get_config_ptr(); c && c->count() > 0)
      inputs.emplace_back(c->as<std::string>());
    std::vector<std::string> log_paths;
    for (const std::string& d : run_dirs) {
      // Not a run folder: read_run_folder says which file is missing.
      if (!fs::is_regular_file(fs::path(d) / "summary.json")) tsp::eval::read_run_folder(d);
      log_paths.push_back(log_of_run(d));
      inputs.emplace_back(log_paths.back());
    }
    tsp::OutputSet out(out_dir, inputs);

    std::optional<tsp::eval::TimedPath> truth_file;
    if (!truth_path.empty()) truth_file = tsp::eval::read_truth_file(truth_path);

    std::vector<tsp::eval::RunReport> reports;
    json runs = json::array();
    std::set<std::string> names;
    for (std::size_t k = 0; k < run_dirs.size(); ++k) {
      const std::string& d = run_dirs[k];
      const std::string& log_path = log_paths[k];
      std::string truth_source;
      const tsp::eval::RunInput in =
          load_run(d, log_path, truth_file, truth_path, run_name(d, names), truth_source);
      reports.push_back(tsp::eval::evaluate_run(in, settings));
      runs.push_back(run_json(reports.back(), d, log_path, truth_source));
    }
    json report = {{"tool", "tsp-report"},
                   {"time_offset", settings.association.time_offset},
                   {"max_dt", settings.association.max_dt},
                   {"runs", runs}};

    const std::vector<std::pair<std::string, std::string>> tables = {
        {"summary.csv", tsp::eval::summary_csv(reports)},
        {"horizons.csv", tsp::eval::horizons_csv(reports)},
        {"errors.csv", tsp::eval::errors_csv(reports)},
        {"consistency.csv", tsp::eval::consistency_csv(reports)},
        {"autocorrelation.csv", tsp::eval::autocorrelation_csv(reports)},
    };
    std::vector<std::string> outputs;
    for (const auto& [name, text] : tables) {
      out.stage(name, text);
      outputs.push_back(name);
    }
    if (!no_plots) {
      ScratchDir scratch;
      for (const auto& [name, text] : tables)
        tsp::write_file_atomically(scratch.path() / name, text);
      tsp::write_file_atomically(scratch.path() / "paths.csv", tsp::eval::paths_csv(reports));
      tsp::write_file_atomically(scratch.path() / "report.json", report.dump(2) + "\n");
      run_plot_script(scratch.path());
      for (const std::string& name : kPlots) {
        out.stage(name, tsp::read_file(scratch.path() / name));
        outputs.push_back(name);
      }
      out.stage("report.html", tsp::read_file(scratch.path() / "report.html"));
      outputs.push_back("report.html");
    }
    outputs.push_back("report.json");
    report["outputs"] = outputs;
    out.stage("report.json", report.dump(2) + "\n");
    out.commit();

    if (!quiet) {
      for (const tsp::eval::RunReport& r : reports) {
        std::printf(
            "tsp-report: %s: %zu rows (%zu updated, %zu predicted, %zu gated, %zu reset, %zu "
            "lost)\n",
            r.name.c_str(), r.counts.rows, r.counts.updated, r.counts.predicted, r.counts.gated,
            r.counts.reset, r.counts.lost);
        if (r.track) {
          std::printf("  matched %zu estimates to truth, %zu unmatched\n", r.matched, r.unmatched);
          std::printf("  error: filtered %.3f m RMSE, raw %.3f m (filtered/raw %.2f)\n",
                      r.track->filtered.norm.rmse, r.track->raw.norm.rmse, r.track->ratio);
        } else {
          std::printf("  no truth: consistency from NIS only, predictions against measurements\n");
        }
        if (r.intercept && r.horizons_against_truth)
          std::printf("  final-point error at %g s: %.3f m RMSE, %.3f m median (%zu scored)\n",
                      r.intercept->horizon, r.intercept->norm.rmse, r.intercept->norm.median,
                      r.intercept->norm.count);
        if (r.nees)
          std::printf("  NEES mean %.2f (run interval %.2f..%.2f), %.1f%% inside %.3f..%.2f\n",
                      r.nees->mean, r.nees->mean_lower, r.nees->mean_upper,
                      100 * r.nees->fraction_inside, r.nees->lower, r.nees->upper);
        if (r.nis)
          std::printf("  NIS mean %.2f (run interval %.2f..%.2f), %.1f%% inside %.3f..%.2f\n",
                      r.nis->mean, r.nis->mean_lower, r.nis->mean_upper,
                      100 * r.nis->fraction_inside, r.nis->lower, r.nis->upper);
      }
      std::printf("  wrote %s/{", out_dir.c_str());
      for (std::size_t k = 0; k < outputs.size(); ++k)
        std::printf("%s%s", k ? ", " : "", outputs[k].c_str());
      std::printf("}\n");
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tsp-report: error: %s\n", e.what());
    return 1;
  }
}
