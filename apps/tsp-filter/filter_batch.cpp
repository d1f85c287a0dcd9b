#include "filter_batch.hpp"
#include "core/printable.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>

#include "batch.hpp"
#include "core/error.hpp"
#include "io/atomic_output.hpp"

namespace tsp::cli {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// One log's line of the table: what tsp-filter prints of a single run.
struct LogRow {
  std::string log, output, renamed, error;
  bool settings_error = false;
  std::optional<LogRun> run;  // kept only for the numbers below, the log dropped
  std::size_t rows = 0;
  double span = 0, seconds = 0;
  std::vector<std::string> warnings;
};

std::string number(double v) {
  if (!std::isfinite(v)) return "";
  char s[32];
  std::snprintf(s, sizeof s, "%.6g", v);
  return s;
}

const std::vector<std::string> kColumns = {
    "log",        "output",        "status",   "rows",         "span_s",  "updated",
    "gated",      "lost",          "resets",   "sigma_e",      "sigma_n", "q",
    "median_nis", "filtered_rmse", "raw_rmse", "filtered_raw", "error"};

// The numbers of a row, as JSON (null where the run has none: no truth,
// no estimate of R, no match of Q).
json row_json(const LogRow& r) {
  json j;
  j["log"] = r.log;
  j["output"] = r.output;
  j["status"] = r.error.empty() ? "ok" : "failed";
  if (!r.renamed.empty()) j["renamed"] = r.renamed;
  if (!r.error.empty()) {
    j["error"] = r.error;
    return j;
  }
  const FilterRun& run = r.run->run;
  const TrackStats& st = run.stats;
  const ResolvedSettings& rs = run.resolved;
  j["rows"] = r.rows;
  j["span_s"] = r.span;
  j["updated"] = st.updated;
  j["predicted"] = st.predicted;
  j["gated"] = st.gated;
  j["lost"] = st.lost;
  j["resets"] = st.resets_first + st.resets_gap + st.resets_gated + st.resets_numerical;
  const bool estimated = rs.noise_source == NoiseSource::Estimated;
  j["sigma_e"] = estimated ? json(rs.noise.sigma.x()) : json();
  j["sigma_n"] = estimated ? json(rs.noise.sigma.y()) : json();
  const bool matched = rs.process_noise_source == ProcessNoiseSource::Matched;
  j["q"] = matched ? json(rs.process_noise.q) : json();
  j["median_nis"] = matched ? json(rs.process_noise.median_nis) : json();
  j["filtered_rmse"] = run.has_truth ? json(run.truth.filtered_rmse) : json();
  j["raw_rmse"] = run.has_truth ? json(run.truth.raw_rmse) : json();
  j["filtered_raw"] = run.has_truth ? json(run.truth.ratio()) : json();
  j["warnings"] = r.warnings;
  j["seconds"] = r.seconds;
  return j;
}

std::vector<std::string> row_cells(const LogRow& r) {
  const json j = row_json(r);
  std::vector<std::string> cells;
  for (const std::string& c : kColumns) {
    if (!j.contains(c) || j[c].is_null())
      cells.emplace_back();
    else if (j[c].is_string())
      cells.push_back(j[c].get<std::string>());
    else if (j[c].is_number_unsigned())
      cells.push_back(std::to_string(j[c].get<std::size_t>()));
    else
      cells.push_back(number(j[c].get<double>()));
  }
  return cells;
}

LogRow run_row(const FilterBatch& batch, const BatchInput& in, const std::string& out,
               const std::vector<fs::path>& inputs) {
  LogRow r{in.path, out, in.renamed, in.error, false, std::nullopt, 0, 0, 0, {}};
  if (!r.error.empty()) {
    r.error = failure_line(in.path, r.error);
    return r;
  }
  try {
    LogRun run = batch.run_one(in.path, out, inputs);
    r.rows = run.log.rows.size();
    r.span = r.rows ? run.log.rows.back().t - run.log.rows.front().t : 0;
    r.seconds = run.seconds;
    r.warnings = run.run.resolved.warnings;
    run.log = PositionLog{};  // a hundred logs' rows need not stay in memory
    run.smoothed.clear();
    r.run = std::move(run);
  } catch (const ConfigError& e) {
    r.error = tsp::printable(e.what());
    r.settings_error = true;
  } catch (const std::exception& e) {
    r.error = tsp::printable(e.what());
  }
  if (!r.error.empty()) r.error = failure_line(in.path, r.error);
  return r;
}

json batch_json(const std::string& out_dir, const std::vector<LogRow>& rows, double seconds) {
  json j;
  j["tool"] = "tsp-filter";
  j["output"] = out_dir;
  j["logs"] = json::array();
  std::size_t failed = 0;
  for (const LogRow& r : rows) {
    j["logs"].push_back(row_json(r));
    failed += !r.error.empty();
  }
  j["written"] = rows.size() - failed;
  j["failed"] = failed;
  j["seconds"] = seconds;
  return j;
}

}  // namespace

int run_filter_batch(const FilterBatch& batch) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<BatchInput> ins = expand_log_inputs(batch.logs);
  name_batch_outputs(ins);
  if (batch.plan) {
    // What a Slurm array task or a GNU parallel job runs: one log into its
    // folder, by the same names a batch here would give (scripts/slurm).
    for (BatchInput& in : ins)
      if (in.error.empty() &&
          (in.path + batch.out_dir).find_first_of("\t\n\r") != std::string::npos)
        in.error = "a path with a tab or a line break cannot be a line of the plan";
    for (const BatchInput& in : ins)
      if (in.error.empty())
        std::printf("%s\t%s\n", in.path.c_str(), (fs::path(batch.out_dir) / in.name).c_str());
      else
        std::fprintf(stderr, "tsp-filter: error: %s\n", failure_line(in.path, in.error).c_str());
    return std::any_of(ins.begin(), ins.end(),
                       [](const BatchInput& in) { return !in.error.empty(); });
  }
  std::vector<fs::path> inputs = batch.inputs;
  for (const BatchInput& in : ins)
    if (in.error.empty()) inputs.emplace_back(in.path);
  const fs::path out_dir(batch.out_dir);
  try {
    // batch.csv's folder, before the work: a bad -o is one error, not one per log.
    std::error_code ec;
    if (fs::exists(out_dir, ec) && !fs::is_directory(out_dir, ec))
      throw OutputError(batch.out_dir + ": exists and is not a folder");
    fs::create_directories(out_dir, ec);
    if (ec) throw OutputError(batch.out_dir + ": cannot create output folder: " + ec.message());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tsp-filter: error: %s\n", tsp::printable(e.what()).c_str());
    return 1;
  }

  ProgressBar bar("tsp-filter", ins.size(), show_progress(batch.quiet));
  if (!batch.quiet)
    for (const BatchInput& in : ins)
      if (!in.renamed.empty())
        bar.print(stderr, "tsp-filter: note: " + in.path + " is written to " +
                              (out_dir / in.name).string() + " (" + in.renamed + ")");
  std::vector<LogRow> rows(ins.size());
  run_batch(ins.size(), batch.jobs, [&](std::size_t i) {
    rows[i] = run_row(batch, ins[i], (out_dir / ins[i].name).string(), inputs);
    for (const std::string& w : rows[i].warnings)
      bar.print(stderr, "tsp-filter: warning: " + rows[i].log + ": " + w);
    if (!rows[i].error.empty()) bar.print(stderr, "tsp-filter: error: " + rows[i].error);
    bar.done();
  });

  std::vector<std::vector<std::string>> cells;
  int code = 0;
  for (const LogRow& r : rows) {
    cells.push_back(row_cells(r));
    if (!r.error.empty()) code = std::max(code, r.settings_error ? 2 : 1);
  }
  const std::string table_path = (out_dir / "batch.csv").string();
  try {
    write_file_atomically(table_path, table_csv(kColumns, cells), inputs);
  } catch (const std::exception& e) {
    bar.print(stderr, std::string("tsp-filter: error: ") + tsp::printable(e.what()));
    code = std::max(code, 1);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (batch.json) {
    std::printf("%s\n", batch_json(batch.out_dir, rows, seconds).dump(2).c_str());
  } else if (!batch.quiet) {
    // The terminal's table: the columns that tell a log's result at a glance.
    const std::vector<std::size_t> shown = {0, 1, 2, 3, 12, 15};
    std::vector<std::string> header;
    for (std::size_t c : shown)
      header.push_back(kColumns[c]);
    std::vector<std::vector<std::string>> short_cells;
    for (const auto& row : cells) {
      short_cells.emplace_back();
      for (std::size_t c : shown)
        short_cells.back().push_back(row[c]);
    }
    const std::size_t failed = static_cast<std::size_t>(
        std::count_if(rows.begin(), rows.end(), [](const LogRow& r) { return !r.error.empty(); }));
    std::printf("tsp-filter: %zu logs, %zu written, %zu failed, %.1f s on %u threads\n",
                rows.size(), rows.size() - failed, failed, seconds,
                std::min<unsigned>(batch.jobs, static_cast<unsigned>(rows.size())));
    std::fputs(table_text(header, short_cells).c_str(), stdout);
    std::printf("  wrote %s (every column)\n", table_path.c_str());
  }
  return code;
}

std::string single_run_json(const std::string& log, const std::string& out_dir, const LogRun* run,
                            const std::string& failed) {
  LogRow r{log, out_dir, "", failed, false, std::nullopt, 0, 0, 0, {}};
  if (run) {
    r.rows = run->log.rows.size();
    r.span = r.rows ? run->log.rows.back().t - run->log.rows.front().t : 0;
    r.seconds = run->seconds;
    r.warnings = run->run.resolved.warnings;
    r.run = LogRun{PositionLog{}, run->run, {}, run->seconds};
  }
  return batch_json(out_dir, {r}, r.seconds).dump(2) + "\n";
}

}  // namespace tsp::cli
