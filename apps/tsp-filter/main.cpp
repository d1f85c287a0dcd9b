// tsp-filter: a position log in, the filtered track and predicted path out.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include "batch.hpp"
#include "config_format.hpp"
#include "core/error.hpp"
#include "core/printable.hpp"
#include "filter_batch.hpp"
#include "filter_options.hpp"
#include "io/atomic_output.hpp"
#include "io/log_formats.hpp"
#include "io/read_file.hpp"
#include "io/rosbag1.hpp"
#include "io/rosbag2.hpp"
#include "io/ulog.hpp"
#include "pipeline/smooth_run.hpp"
#include "run/run_folder.hpp"
#include "run/run_writer.hpp"

namespace {

const char* kDescription =
    "tsp-filter: the target's filtered track and predicted path from a position log.\n"
    "\n"
    "Runs the paper's EKF (circular motion about a centre fitted from the rotation of\n"
    "position differences) over every row of LOG, and the predictor at each horizon;\n"
    "--model cv, ctrv or imm runs one of the model bank instead (constant velocity,\n"
    "constant turn rate and velocity, the IMM over CV and a coordinated turn).\n"
    "Writes into OUTDIR: track.csv (one row per log row), predictions.csv (t, horizon,\n"
    "pe, pn), summary.json (counts, errors against truth when the log has it) and\n"
    "config.toml (every setting, so `tsp-filter LOG -o OUT2 --config OUTDIR/config.toml`\n"
    "repeats the run); with --smooth also smoothed.csv, the RTS-smoothed track.\n"
    "\n"
    "A PX4 ULog is read too: vehicle_local_position[0] by default, turned from NED to ENU;\n"
    "--list-topics FILE lists a ULog's topics and fields for --ulog-topic and --ulog-fields.\n"
    "A ROS 1 bag (.bag) or ROS 2 bag (a folder or its .db3) is read too: the topic --topic\n"
    "names (PoseStamped, PointStamped, TransformStamped or /tf with --child-frame, Odometry);\n"
    "--list-topics FILE lists its topics, types and message counts.\n"
    "\n"
    "Many logs: several LOGs, or a folder (its .csv, .txt, .tum and .ulg files), each\n"
    "into OUTDIR/NAME (the log's name without extension; -2, -3 on a clash, said) on -j\n"
    "threads, the same files as a run on its own. A log that fails is one line on stderr\n"
    "and the others go on; the table of every log's result is printed and written to\n"
    "OUTDIR/batch.csv; exit 1 when any failed (2 when for its settings).\n"
    "\n"
    "Example: tsp-filter data/eight_gerono_20hz.csv -o out/eight --gate-probability 0.9999\n"
    "         tsp-filter data/ flights/*.ulg -o out/all -j 2\n";

// --list-topics: each topic instance of a ULog with its rows, time span and
// fields; each topic of a bag with its type, messages and child frames.
int list_topics(const std::string& path) {
  try {
    const std::string db3 =
        std::filesystem::is_directory(path) ? tsp::rosbag2::database_in(path) : path;
    const tsp::MappedFile file(db3);
    std::string table;
    if (tsp::rosbag1::is_bag(file.text()))
      table = tsp::bag::topic_table(tsp::rosbag1::topics(db3));
    else if (tsp::rosbag2::is_database(file.text()))
      table = tsp::bag::topic_table(tsp::rosbag2::topics(db3));
    else
      table = tsp::ulog::topic_table(tsp::ulog::parse(file.text(), path));
    std::fputs(table.c_str(), stdout);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tsp-filter: error: %s\n", tsp::printable(e.what()).c_str());
    return 1;
  }
}

// The settings every log of the command is filtered with.
struct Request {
  tsp::FilterConfig config;
  bool smooth = false;
  bool progress = false;  // a percentage on stderr while a long log runs
};

using tsp::cli::LogRun;

// The whole of a run on one log into `out_dir`; `inputs` are the files no
// output may replace. Throws ConfigError for settings that do not fit the
// log, anything else for bad input or output.
LogRun run_one(const std::string& log_path, const std::string& out_dir,
               const std::vector<std::filesystem::path>& inputs, const Request& rq) {
  const auto start = std::chrono::steady_clock::now();
  // Refuse a bad output folder before the work, and stage every file so
  // that all of them appear or none does.
  tsp::OutputSet out(out_dir, inputs);
  LogRun result;
  result.log = tsp::read_log(log_path, rq.config.read_options());
  const tsp::PositionLog& log = result.log;

  const bool show_progress = rq.progress && log.rows.size() > 200000;
  tsp::RunCsvWriter files([&](std::string_view text) { out.append(tsp::kTrackFile, text); },
                          [&](std::string_view text) { out.append(tsp::kPredictionsFile, text); },
                          rq.config.settings.model);
  result.run =
      tsp::run_filter(log, rq.config.settings, &files, [&](std::size_t done, std::size_t all) {
        if (show_progress)
          std::fprintf(stderr, "\rtsp-filter: %3zu%%", all ? done * 100 / all : 100);
      });
  files.finish();
  const tsp::FilterRun& run = result.run;
  if (rq.smooth) result.smoothed = tsp::smooth_track(log, run.resolved);
  if (rq.smooth) out.stage(tsp::kSmoothedFile, tsp::smoothed_csv(result.smoothed));
  if (show_progress) std::fprintf(stderr, "\r              \r");

  const double seconds = result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.stage(tsp::kSummaryFile, tsp::summary_json(log_path, log, run, seconds));
  // With R from the log, config.toml's r-* are the estimate (measurement-
  // noise stays auto: the same log gives it again, another log its own).
  tsp::FilterConfig written = rq.config;
  written.settings.R = run.resolved.settings.R;
  written.settings.Q = run.resolved.settings.Q;
  written.settings.q_accel = run.resolved.settings.q_accel;
  out.stage(tsp::kConfigFile,
            tsp::config_toml(written, "tsp-filter settings of the run on " + log_path +
                                          "\nrepeat it with: tsp-filter LOG -o OUTDIR --config "
                                          "config.toml"));
  out.commit();
  return result;
}

// What a single run prints: the log, the noise it found, the track's counts,
// the errors against truth, where the files went.
void print_run(const std::string& log_path, const std::string& out_dir, const LogRun& r,
               const Request& rq) {
  const tsp::PositionLog& log = r.log;
  const tsp::FilterRun& run = r.run;
  const tsp::TrackStats& st = run.stats;
  std::printf("tsp-filter: %s: %zu rows over %.1f s (median interval %.4f s)\n", log_path.c_str(),
              log.rows.size(), log.rows.back().t - log.rows.front().t, run.resolved.median_dt);
  for (const std::string& note : log.notes)
    std::printf("  %s\n", note.c_str());
  std::printf(
      "  gaps: %zu rows without a measurement, %zu intervals over 1.5x median, longest %.3f "
      "s\n",
      run.gap_rows, run.time_gaps, run.longest_gap);
  const tsp::ResolvedSettings& rs = run.resolved;
  switch (rs.noise_source) {
    case tsp::NoiseSource::Estimated:
      std::printf(
          "  measurement noise from the log: sigma %.3f m east, %.3f m north (%zu "
          "differences; --sigma to set it)\n",
          rs.noise.sigma.x(), rs.noise.sigma.y(), rs.noise.differences);
      break;
    case tsp::NoiseSource::Default:
      std::printf(
          "  measurement noise: too few runs of five fixes to estimate it; R = %g, "
          "%g, %g (--sigma to set it)\n",
          rs.settings.R(0, 0), rs.settings.R(0, 1), rs.settings.R(1, 1));
      break;
    case tsp::NoiseSource::Rows:
      std::printf("  measurement noise: the log's own, row by row\n");
      break;
    case tsp::NoiseSource::Given:
      break;
  }
  switch (rs.process_noise_source) {
    case tsp::ProcessNoiseSource::Matched: {
      const tsp::ProcessNoiseMatch& m = rs.process_noise;
      const bool circle = rq.config.settings.model == tsp::FilterModel::Circle;
      std::printf("  process noise matched to the innovations: %s %.4g %s",
                  circle ? "q" : "q-accel", m.q, circle ? "m^2/s" : "m^2/s^3");
      std::printf(" (median NIS %.3f over %zu updates, %d passes; --q to set it)\n", m.median_nis,
                  m.innovations, m.passes);
      if (m.at_bound != 0)
        std::printf("  warning: the match ran to its %s bound: %s (--q to set it)\n",
                    m.at_bound < 0 ? "lower" : "upper",
                    m.at_bound < 0
                        ? "the model explains the motion with no process noise to speak of"
                        : "the innovations exceed R by more than any process noise explains; "
                          "R is likely too small");
      break;
    }
    case tsp::ProcessNoiseSource::Default:
      std::printf(
          "  process noise: too few updates to match it; the settings' value (--q to set "
          "it)\n");
      break;
    case tsp::ProcessNoiseSource::Given:
      break;
  }
  std::printf("  track: %zu updated, %zu predicted, %zu gated, %zu lost, %zu resets\n", st.updated,
              st.predicted, st.gated, st.lost,
              st.resets_first + st.resets_gap + st.resets_gated + st.resets_numerical);
  if (st.gated + st.rejected_fence > 0)
    std::printf("  gates rejected: %zu by the NIS, %zu by max-speed, %zu by the geofence\n",
                st.rejected_nis, st.rejected_speed, st.rejected_fence);
  if (rq.config.settings.model == tsp::FilterModel::Imm)
    std::printf("  model: imm; the CV mode the more probable after %zu steps, CT after %zu\n",
                st.cv, st.ct);
  else if (rq.config.settings.model != tsp::FilterModel::Circle)
    std::printf("  model: %s\n", tsp::to_string(rq.config.settings.model));
  if (run.has_truth) {
    std::printf("  error vs truth: filtered %.3f m RMSE, raw %.3f m (filtered/raw %.2f)\n",
                run.truth.filtered_rmse, run.truth.raw_rmse, run.truth.ratio());
    std::printf("  prediction error vs truth (RMSE):");
    for (std::size_t k = 0; k < run.resolved.settings.horizons.size(); ++k)
      std::printf("%s %g s: %.2f m", k ? "," : "", run.resolved.settings.horizons[k],
                  run.truth.prediction_rmse[k]);
    std::printf("\n");
    if (rq.smooth)
      std::printf("  smoothed vs truth: %.3f m RMSE (smoothed/filtered %.2f)\n",
                  tsp::smoothed_rmse(log, r.smoothed),
                  tsp::smoothed_rmse(log, r.smoothed) / run.truth.filtered_rmse);
  }
  std::printf("  wrote %s/{track.csv, predictions.csv (%zu rows), summary.json, config.toml%s}\n",
              out_dir.c_str(), run.predictions, rq.smooth ? ", smoothed.csv" : "");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(kDescription, "tsp-filter");
  app.get_formatter()->column_width(34);
  std::vector<std::string> logs;
  std::string out_dir, topics_path;
  bool quiet = false, smooth = false, json = false, plan = false;
  unsigned jobs = tsp::cli::default_jobs();
  // LOG and --output are required but for --list-topics (checked below).
  app.add_option("LOG", logs,
                 "position logs (CSV: t,pe,pn[,...], TUM, EuRoC, PX4 ULog, ROS bag; see README), "
                 "or folders of them (.csv, .txt, .tum, .ulg, .bag, .db3); several: one output "
                 "folder each under OUTDIR")
      ->configurable(false);
  app.add_option("-o,--output", out_dir, "output folder (created if missing)")->configurable(false);
  app.add_option("--list-topics", topics_path,
                 "list a ULog's or bag's topics (ULog: instances, rows, time spans, fields; bag: "
                 "types, messages, child frames) and exit")
      ->type_name("FILE")
      ->configurable(false);
  app.add_flag("-q,--quiet", quiet, "print nothing but errors")->configurable(false);
  app.add_flag("--smooth", smooth, "also write smoothed.csv (RTS smoother; not with --model imm)")
      ->configurable(false);
  app.add_option("-j,--jobs", jobs, "logs filtered at once, in a batch (default: every core)")
      ->check(tsp::cli::positive_number())
      ->configurable(false)
      ->group("Batch");
  app.add_flag("--json", json, "print a summary as JSON on stdout (one entry per log) instead")
      ->configurable(false)
      ->group("Batch");
  app.add_flag("--plan", plan,
               "print LOG<TAB>OUTPUT_FOLDER for each log as a batch names them, and run nothing "
               "(a Slurm array's or GNU parallel's list: scripts/slurm)")
      ->configurable(false)
      ->group("Batch");
  app.set_config("--config", "", "read settings from a TOML file (as written to config.toml)");
  tsp::cli::FilterOptions options(app);
  app.allow_config_extras(false);  // a misspelt key is an error, not a silent default

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::fprintf(stderr, "tsp-filter: error: %s (see --help)\n", tsp::printable(e.what()).c_str());
    return 2;
  }
  if (!topics_path.empty()) return list_topics(topics_path);
  if (logs.empty() || out_dir.empty()) {
    std::fprintf(stderr, "tsp-filter: error: %s is required (see --help)\n",
                 logs.empty() ? "LOG" : "--output");
    return 2;
  }

  Request rq;
  std::vector<std::filesystem::path> inputs;
  if (auto* c = app.get_config_ptr(); c && c->count() > 0)
    inputs.emplace_back(c->as<std::string>());
  try {
    rq.config = options.config();
    rq.smooth = smooth;
    if (smooth) tsp::check_smoothable(rq.config.settings.model);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tsp-filter: error: %s\n", tsp::printable(e.what()).c_str());
    return dynamic_cast<const tsp::ConfigError*>(&e) ? 2 : 1;
  }
  // Several logs, or a folder: one output folder each under OUTDIR.
  std::error_code ec;
  if (plan || logs.size() > 1 ||
      (std::filesystem::is_directory(logs[0], ec) && !tsp::cli::is_log_folder(logs[0]))) {
    tsp::cli::FilterBatch batch{logs, out_dir, jobs, quiet, json, plan, {}, inputs};
    batch.run_one = [&](const std::string& log, const std::string& out,
                        const std::vector<std::filesystem::path>& in) {
      return run_one(log, out, in, rq);
    };
    return tsp::cli::run_filter_batch(batch);
  }

  const std::string& log_path = logs[0];
  inputs.insert(inputs.begin(), log_path);
  rq.progress = !quiet && !json && ::isatty(STDERR_FILENO);
  int code = 0;
  std::string failed;
  std::optional<LogRun> result;
  try {
    result = run_one(log_path, out_dir, inputs, rq);
    for (const std::string& w : result->run.resolved.warnings)
      std::fprintf(stderr, "tsp-filter: warning: %s: %s\n", log_path.c_str(), w.c_str());
    if (!quiet && !json) print_run(log_path, out_dir, *result, rq);
  } catch (const tsp::ConfigError& e) {
    std::fprintf(stderr, "tsp-filter: error: %s\n", tsp::printable(e.what()).c_str());
    failed = tsp::cli::failure_line(log_path, tsp::printable(e.what()));
    code = 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tsp-filter: error: %s\n", tsp::printable(e.what()).c_str());
    failed = tsp::cli::failure_line(log_path, tsp::printable(e.what()));
    code = 1;
  }
  if (json)
    std::fputs(
        tsp::cli::single_run_json(log_path, out_dir, result ? &*result : nullptr, failed).c_str(),
        stdout);
  return code;
}
