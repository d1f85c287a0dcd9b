// End-to-end tests of tsp-filter: run the built tool on the bundled sample
// logs and on logs written here, and check its files and messages with code
// of this file's own (a CSV split, the RMSE against truth, JSON), never with
// the library that wrote them.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "../support/csv_table.hpp"
#include "../support/test_paths.hpp"
#include "../support/tool_runner.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kFilter = std::string(TSP_BINARY_DIR) + "/apps/tsp-filter/tsp-filter";
const std::string kSimulate = std::string(TSP_BINARY_DIR) + "/apps/tsp-simulate/tsp-simulate";
const fs::path kData = fs::path(TSP_SOURCE_DIR) / "data";
const std::set<std::string> kOutputs = {"track.csv", "predictions.csv", "summary.json",
                                        "config.toml"};
const std::string kErrorPrefix = "tsp-filter: error: ";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ------------------------------------------------------------------ files

using tsp::testing::slurp;
using tsp::testing::spit;

std::set<std::string> names_in(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir))
    names.insert(e.path().filename().string());
  return names;
}

// Every entry under `dir` (relative path -> bytes; folders as "name/" -> "").
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = fs::relative(e.path(), dir).string();
    if (e.is_directory())
      files[rel + "/"] = "";
    else
      files[rel] = slurp(e.path());
  }
  return files;
}

// ------------------------------------------------------------------ CSV

using tsp::testing::Csv;
using tsp::testing::is_data_line;
using tsp::testing::lines_of;
using tsp::testing::parse_csv;
using tsp::testing::split;

double num(const std::string& s) {
  return s.empty() ? kNaN : std::stod(s);
}

// The text with its header line (the first non-comment line) replaced.
std::string with_header(const std::string& text, const std::string& header) {
  std::string out;
  bool done = false;
  for (const std::string& line : lines_of(text)) {
    out += (!done && is_data_line(line)) ? header : line;
    done = done || is_data_line(line);
    out += '\n';
  }
  return out;
}

// The text with each non-empty cell of column `name` replaced by `value`.
std::string with_column_value(const std::string& text, const std::string& name,
                              const std::string& value) {
  std::string out;
  std::optional<std::size_t> col;
  for (const std::string& line : lines_of(text)) {
    if (!is_data_line(line)) {
      out += line + '\n';
      continue;
    }
    std::vector<std::string> cells = split(line);
    if (!col) {
      const auto it = std::find(cells.begin(), cells.end(), name);
      EXPECT_NE(it, cells.end()) << "no column " << name;
      col = static_cast<std::size_t>(it - cells.begin());
    } else if (*col < cells.size() && !cells[*col].empty()) {
      cells[*col] = value;
    }
    for (std::size_t i = 0; i < cells.size(); ++i)
      out += (i ? "," : "") + cells[i];
    out += '\n';
  }
  return out;
}

bool contains(const std::string& text, const std::string& piece) {
  return text.find(piece) != std::string::npos;
}

// ------------------------------------------------------------------ running

using Result = tsp::testing::ToolResult;

// Every test works in a folder of its own, removed afterwards; the tools run
// with it as their working folder, so messages name short relative paths.
class FilterTool : public ::testing::Test {
 protected:
  Result run_tool(const std::string& tool, const std::vector<std::string>& args) const {
    return scratch_.run(tool, args);
  }
  Result run(const std::vector<std::string>& args) const { return run_tool(kFilter, args); }

  // A run that must succeed; returns its output folder.
  fs::path run_ok(std::vector<std::string> args, const std::string& out) const {
    args.insert(args.end(), {"-o", out});
    const Result r = run(args);
    EXPECT_EQ(r.code, 0) << r;
    return work_ / out;
  }

  // Writes a synthetic log with tsp-simulate into the work folder.
  fs::path simulate(const std::string& name, std::vector<std::string> args) const {
    args.insert(args.end(), {"-q", "-o", name});
    const Result r = run_tool(kSimulate, args);
    EXPECT_EQ(r.code, 0) << r;
    return work_ / name;
  }

  tsp::testing::Scratch scratch_{"tsp-apps-test"};
  const fs::path& root_ = scratch_.root();
  const fs::path& work_ = scratch_.work();
};

// The one line a failed run prints: the prefix, then `begins`, then a newline.
void expect_one_error_line(const Result& r, const std::string& begins) {
  EXPECT_EQ(r.err.rfind(kErrorPrefix + begins, 0), 0u)
      << "expected to begin with: " << begins << "\n"
      << r;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r;
  EXPECT_TRUE(!r.err.empty() && r.err.back() == '\n') << r;
  EXPECT_EQ(r.out, "") << r;
}

std::vector<fs::path> bundled_logs() {
  std::vector<fs::path> logs;
  for (const auto& e : fs::directory_iterator(kData))
    if (e.path().extension() == ".csv") logs.push_back(e.path());
  std::sort(logs.begin(), logs.end());
  return logs;
}

const std::vector<double> kDefaultHorizons = {0.5, 1.0, 2.0, 3.0};

// ------------------------------------------------------------------ 1. smoke

// Every bundled log: the four files and nothing else, one track row per log
// row, the prediction horizons, and the errors against truth recomputed here.
TEST_F(FilterTool, RunsOnEveryBundledLog) {
  const std::vector<fs::path> logs = bundled_logs();
  ASSERT_GE(logs.size(), 4u) << "expected the sample logs of data/README.md in " << kData;
  std::size_t eights = 0;
  std::set<std::string> outs_so_far;
  for (const fs::path& log_path : logs) {
    SCOPED_TRACE(log_path.filename().string());
    const std::string log_text = slurp(log_path);
    const std::string out = "out_" + log_path.stem().string();
    const Result r = run({log_path.string(), "-o", out});
    ASSERT_EQ(r.code, 0) << r;
    EXPECT_EQ(r.err, "") << "no progress or warnings for a small log on a pipe";
    EXPECT_TRUE(contains(r.out, "tsp-filter: " + log_path.string() + ": ")) << r;
    EXPECT_EQ(slurp(log_path), log_text) << "the input was changed";

    // Exactly the four outputs: no temporaries, nothing else.
    const fs::path dir = work_ / out;
    ASSERT_TRUE(fs::is_directory(dir));
    EXPECT_EQ(names_in(dir), kOutputs);
    outs_so_far.insert(out);
    EXPECT_EQ(names_in(work_), outs_so_far) << "nothing beside the output folders";

    const Csv log = parse_csv(log_text);
    std::size_t data_rows = 0;  // counted on the raw lines, not through Csv
    bool seen_header = false;
    for (const std::string& line : lines_of(log_text)) {
      if (!is_data_line(line)) continue;
      data_rows += seen_header;
      seen_header = true;
    }
    ASSERT_GT(data_rows, 100u);
    ASSERT_EQ(log.rows.size(), data_rows);

    // track.csv
    const std::string track_text = slurp(dir / "track.csv");
    EXPECT_EQ(track_text.rfind("t,pe,pn,p_ee,p_en,p_nn,status", 0), 0u) << track_text.substr(0, 80);
    const Csv track = parse_csv(track_text);
    ASSERT_EQ(track.rows.size(), data_rows);
    const std::vector<std::string> log_t = log.column("t"), track_t = track.column("t");
    const std::vector<std::string> status = track.column("status");
    std::map<std::string, std::size_t> status_count;
    std::set<std::string> fix_times;  // rows a prediction may start from
    for (std::size_t i = 0; i < data_rows; ++i) {
      ASSERT_EQ(track.rows[i].size(), track.header.size()) << "track row " << i;
      ASSERT_NEAR(num(track_t[i]), num(log_t[i]), 5e-7) << "track row " << i;
      ++status_count[status[i]];
      if (status[i] == "updated" || status[i] == "reset") fix_times.insert(track_t[i]);
    }
    for (const auto& [s, n] : status_count)
      EXPECT_TRUE(s == "updated" || s == "predicted" || s == "gated" || s == "reset" || s == "lost")
          << "status '" << s << "' on " << n << " rows";

    // predictions.csv: groups of the four default horizons, in order, each
    // from a row that had a fix.
    const std::string pred_text = slurp(dir / "predictions.csv");
    EXPECT_EQ(pred_text.rfind("t,horizon,pe,pn,p_ee,p_en,p_nn,source\n", 0), 0u)
        << pred_text.substr(0, 40);
    const Csv pred = parse_csv(pred_text);
    EXPECT_EQ(pred.header, (std::vector<std::string>{"t", "horizon", "pe", "pn", "p_ee", "p_en",
                                                     "p_nn", "source"}));
    ASSERT_GT(pred.rows.size(), 0u);
    ASSERT_EQ(pred.rows.size() % kDefaultHorizons.size(), 0u);
    std::set<double> horizons;
    for (std::size_t i = 0; i < pred.rows.size(); ++i) {
      const auto& row = pred.rows[i];
      ASSERT_EQ(row.size(), 8u) << "prediction row " << i;
      // A covariance (positive definite) and the predictor that made the row.
      const double pee = num(row[4]), pen = num(row[5]), pnn = num(row[6]);
      EXPECT_TRUE(pee > 0 && pnn > 0 && pee * pnn - pen * pen > 0) << "row " << i;
      EXPECT_TRUE(row[7] == "paper" || row[7] == "ct" || row[7] == "lap") << row[7];
      horizons.insert(num(row[1]));
      EXPECT_EQ(num(row[1]), kDefaultHorizons[i % kDefaultHorizons.size()]) << "row " << i;
      EXPECT_EQ(row[0], pred.rows[i - i % kDefaultHorizons.size()][0]) << "row " << i;
      EXPECT_TRUE(fix_times.count(row[0])) << "prediction at t=" << row[0] << " without a fix";
      EXPECT_TRUE(std::isfinite(num(row[2])) && std::isfinite(num(row[3]))) << "row " << i;
    }
    EXPECT_EQ(horizons, std::set<double>(kDefaultHorizons.begin(), kDefaultHorizons.end()));

    // summary.json against the files.
    const json summary = json::parse(slurp(dir / "summary.json"));
    EXPECT_EQ(summary.at("tool"), "tsp-filter");
    EXPECT_EQ(summary.at("rows").get<std::size_t>(), data_rows);
    EXPECT_EQ(summary.at("predictions").get<std::size_t>(), pred.rows.size());
    for (const char* s : {"updated", "predicted", "gated", "lost", "reset"})
      EXPECT_EQ(summary.at("status").at(s).get<std::size_t>(), status_count[s]) << s;

    // The errors against truth, recomputed from track.csv and the log.
    const std::vector<std::string> pe = log.column("pe"), pn = log.column("pn");
    const std::vector<std::string> tpe = log.column("truth_pe"), tpn = log.column("truth_pn");
    const std::vector<std::string> fpe = track.column("pe"), fpn = track.column("pn");
    double se_filtered = 0, se_raw = 0;
    std::size_t n_filtered = 0, n_raw = 0, gap_rows = 0;
    for (std::size_t i = 0; i < data_rows; ++i) {
      const double te = num(tpe[i]), tn = num(tpn[i]);
      const bool gap = pe[i].empty() && pn[i].empty();
      gap_rows += gap;
      if (!std::isfinite(te) || !std::isfinite(tn)) continue;
      if (status[i] != "lost") {
        se_filtered += std::pow(num(fpe[i]) - te, 2) + std::pow(num(fpn[i]) - tn, 2);
        ++n_filtered;
      }
      if (!gap) {
        se_raw += std::pow(num(pe[i]) - te, 2) + std::pow(num(pn[i]) - tn, 2);
        ++n_raw;
      }
    }
    EXPECT_EQ(summary.at("gaps").at("rows_without_measurement").get<std::size_t>(), gap_rows);
    ASSERT_TRUE(summary.at("truth").is_object()) << "the sample logs have truth";
    const json& truth = summary.at("truth");
    ASSERT_GT(n_filtered, 0u);
    ASSERT_GT(n_raw, 0u);
    const double filtered_rmse = std::sqrt(se_filtered / static_cast<double>(n_filtered));
    const double raw_rmse = std::sqrt(se_raw / static_cast<double>(n_raw));
    EXPECT_EQ(truth.at("filtered_count").get<std::size_t>(), n_filtered);
    EXPECT_EQ(truth.at("raw_count").get<std::size_t>(), n_raw);
    EXPECT_NEAR(truth.at("filtered_rmse").get<double>(), filtered_rmse, 1e-6 * filtered_rmse);
    EXPECT_NEAR(truth.at("raw_rmse").get<double>(), raw_rmse, 1e-6 * raw_rmse);
    const double ratio = filtered_rmse / raw_rmse;
    EXPECT_NEAR(truth.at("ratio").get<double>(), ratio, 1e-6 * ratio);
    if (log_path.filename().string().rfind("eight_", 0) == 0) {
      ++eights;
      EXPECT_LT(filtered_rmse, raw_rmse) << "the filter should beat the raw fixes";
      EXPECT_LT(truth.at("filtered_rmse").get<double>(), truth.at("raw_rmse").get<double>());
    }
  }
  EXPECT_GE(eights, 2u) << "expected both figure-of-eight logs";
}

// ------------------------------------------------------------------ 2. statuses

// A row without a fix is predicted (or lost), a row with one never is.
TEST_F(FilterTool, GapRowsAreExactlyThePredictedRows) {
  const fs::path log_path = kData / "straight_turn_straight_20hz.csv";
  const Csv log = parse_csv(slurp(log_path));
  const std::vector<std::string> pe = log.column("pe"), pn = log.column("pn");

  const fs::path dir = run_ok({log_path.string()}, "out");
  const Csv track = parse_csv(slurp(dir / "track.csv"));
  ASSERT_EQ(track.rows.size(), log.rows.size());
  const std::vector<std::string> status = track.column("status");
  std::size_t gaps = 0, predicted = 0;
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    const bool gap = pe[i].empty() && pn[i].empty();
    gaps += gap;
    predicted += status[i] == "predicted";
    if (gap)
      EXPECT_TRUE(status[i] == "predicted" || status[i] == "lost")
          << "gap row " << i << " is " << status[i];
    else
      EXPECT_TRUE(status[i] == "updated" || status[i] == "reset" || status[i] == "gated")
          << "row " << i << " has a fix but is " << status[i];
  }
  EXPECT_GT(gaps, 30u) << "the log has three bursts of 1.5 s at 20 Hz";
  EXPECT_EQ(predicted, gaps) << "bursts of 1.5 s stay under the 3 s max-gap: none lost";
}

// With --max-gap under the bursts' length the track is lost exactly when the
// last fix is longer than max-gap ago, and the next fix restarts it.
TEST_F(FilterTool, TrackIsLostAfterMaxGapAndRestartsAtTheNextFix) {
  const fs::path log_path = kData / "straight_turn_straight_20hz.csv";
  const Csv log = parse_csv(slurp(log_path));
  const std::vector<std::string> pe = log.column("pe");
  const double max_gap = 1.0;
  const fs::path dir = run_ok({log_path.string(), "--max-gap", "1"}, "out");
  const Csv track = parse_csv(slurp(dir / "track.csv"));
  ASSERT_EQ(track.rows.size(), log.rows.size());
  const std::vector<std::string> status = track.column("status"), reset = track.column("reset");
  const std::vector<std::string> t = track.column("t"), fpe = track.column("pe");
  double last_fix = -1;
  std::size_t lost = 0, gap_resets = 0;
  for (std::size_t i = 0; i < track.rows.size(); ++i) {
    const double ti = num(log.rows[i][log.col("t")]);
    const bool too_long = i > 0 && ti - last_fix > max_gap;
    if (pe[i].empty()) {
      EXPECT_EQ(status[i], too_long ? "lost" : "predicted") << "row " << i << " t=" << t[i];
      if (status[i] == "lost") {
        EXPECT_EQ(fpe[i], "") << "a lost row has no estimate";
      }
      lost += status[i] == "lost";
      continue;
    }
    const std::string cause = i == 0 ? "first-fix" : too_long ? "gap" : "";
    EXPECT_EQ(status[i], cause.empty() ? "updated" : "reset") << "row " << i << " t=" << t[i];
    EXPECT_EQ(reset[i], cause) << "row " << i << " t=" << t[i];
    gap_resets += reset[i] == "gap";
    last_fix = ti;
  }
  EXPECT_GT(lost, 0u);
  EXPECT_GT(gap_resets, 0u);
  const json summary = json::parse(slurp(dir / "summary.json"));
  EXPECT_EQ(summary.at("status").at("lost").get<std::size_t>(), lost);
  EXPECT_EQ(summary.at("resets").at("gap").get<std::size_t>(), gap_resets);
}

// --smooth: smoothed.csv beside the other four, one row per log row, lost
// rows empty, the other files as without it, and a smaller error against
// truth (computed here from the files).
TEST_F(FilterTool, SmoothWritesSmoothedCsvAndLeavesTheOtherFilesAsTheyWere) {
  const fs::path log_path = kData / "straight_turn_straight_20hz.csv";
  const Csv log = parse_csv(slurp(log_path));
  const fs::path plain = run_ok({log_path.string(), "--max-gap", "1"}, "plain");
  const fs::path dir = run_ok({log_path.string(), "--max-gap", "1", "--smooth"}, "smooth");
  std::set<std::string> outputs = kOutputs;
  outputs.insert("smoothed.csv");
  EXPECT_EQ(names_in(dir), outputs);
  EXPECT_EQ(names_in(plain), kOutputs) << "no smoothed.csv without --smooth";
  for (const char* f : {"track.csv", "predictions.csv", "config.toml"})
    EXPECT_EQ(slurp(dir / f), slurp(plain / f)) << f;

  const std::string text = slurp(dir / "smoothed.csv");
  EXPECT_EQ(text.substr(0, text.find('\n')), "t,pe,pn,p_ee,p_en,p_nn");
  const Csv smoothed = parse_csv(text), track = parse_csv(slurp(dir / "track.csv"));
  ASSERT_EQ(smoothed.rows.size(), log.rows.size());
  double se_smoothed = 0, se_filtered = 0;
  std::size_t lost = 0;
  for (std::size_t i = 0; i < smoothed.rows.size(); ++i) {
    EXPECT_EQ(smoothed.cell(i, "t"), track.cell(i, "t")) << i;
    if (track.cell(i, "status") == "lost") {
      ++lost;
      for (const char* c : {"pe", "pn", "p_ee", "p_en", "p_nn"})
        EXPECT_EQ(smoothed.cell(i, c), "") << i << " " << c;
      continue;
    }
    const double te = log.num(i, "truth_pe"), tn = log.num(i, "truth_pn");
    se_smoothed +=
        std::pow(smoothed.num(i, "pe") - te, 2) + std::pow(smoothed.num(i, "pn") - tn, 2);
    se_filtered += std::pow(track.num(i, "pe") - te, 2) + std::pow(track.num(i, "pn") - tn, 2);
    EXPECT_GT(smoothed.num(i, "p_ee"), 0) << i;
    EXPECT_LE(smoothed.num(i, "p_ee"), track.num(i, "p_ee") * (1 + 1e-9)) << i;
  }
  EXPECT_GT(lost, 0u) << "the log should lose the track at --max-gap 1";
  EXPECT_LT(se_smoothed, 0.8 * 0.8 * se_filtered);
}

TEST_F(FilterTool, SmoothWithTheImmIsRefusedAndWritesNothing) {
  const fs::path log_path = kData / "circle_10hz.csv";
  const Result r = run({log_path.string(), "-o", "out", "--smooth", "--model", "imm"});
  EXPECT_EQ(r.code, 2) << r;
  expect_one_error_line(r, "--smooth does not work with --model imm");
  EXPECT_FALSE(fs::exists(work_ / "out"));
}

// ------------------------------------------------------------------ 3. replay

TEST_F(FilterTool, ConfigTomlReplaysTheRun) {
  const std::string log = (kData / "eight_gerono_20hz.csv").string();
  const std::vector<std::string> flags = {
      "--q",          "0.8", "--gate",    "13.8", "--horizons", "0.5,1.5",
      "--fit-window", "30",  "--max-gap", "2",    "--heading",  "last-difference"};
  std::vector<std::string> args = {log};
  args.insert(args.end(), flags.begin(), flags.end());
  const fs::path first = run_ok(args, "first");
  const fs::path plain = run_ok({log}, "plain");
  ASSERT_NE(slurp(first / "track.csv"), slurp(plain / "track.csv"))
      << "the flags should matter, or the replay proves nothing";

  const fs::path second = run_ok({log, "--config", "first/config.toml"}, "second");
  for (const char* f : {"track.csv", "predictions.csv", "config.toml"})
    EXPECT_EQ(slurp(second / f), slurp(first / f)) << f << " differs after the replay";
  EXPECT_EQ(names_in(second), kOutputs);

  // A flag on the command line wins over the file, and changes the run.
  const fs::path third = run_ok({log, "--config", "first/config.toml", "--baseline", "5"}, "third");
  EXPECT_NE(slurp(third / "track.csv"), slurp(first / "track.csv"));
  EXPECT_NE(slurp(third / "predictions.csv"), slurp(first / "predictions.csv"));
  const std::string config = slurp(third / "config.toml");
  EXPECT_TRUE(contains(config, "\nbaseline=5\n")) << config;
  EXPECT_TRUE(contains(config, "\ngate=13.8\n")) << config;
  EXPECT_TRUE(contains(config, "\nhorizons=[0.5,1.5]\n")) << config;
  EXPECT_EQ(
      json::parse(slurp(third / "summary.json")).at("resolved").at("baseline_samples").get<int>(),
      5);
}

// Settings with more digits than six must survive config.toml too.
TEST_F(FilterTool, ConfigTomlReplaysSettingsWithManyDigits) {
  const std::string log = (kData / "circle_10hz.csv").string();
  const fs::path first =
      run_ok({log, "--q-ee", "0.123456789", "--r-nn", "0.3333333333", "--horizons", "0.1234567,1"},
             "first");
  const fs::path second = run_ok({log, "--config", "first/config.toml"}, "second");
  const bool same = slurp(first / "track.csv") == slurp(second / "track.csv") &&
                    slurp(first / "predictions.csv") == slurp(second / "predictions.csv");
  EXPECT_TRUE(same) << "config.toml must write numbers that read back exactly";
}

// ------------------------------------------------------------------ the model bank

// --model cv, ctrv, imm: the paper's columns then mode_cv,mode_ct (the IMM's
// probabilities, summing to 1; empty for the others), the model in each row
// and in summary.json, its keys in config.toml, which repeats the run. The
// paper's run has neither the columns nor the keys.
TEST_F(FilterTool, ModelBankRunsNameTheirModelAndTheIMMsModes) {
  const std::string log = (kData / "straight_turn_straight_20hz.csv").string();
  const fs::path paper = run_ok({log}, "paper");
  const Csv plain = parse_csv(slurp(paper / "track.csv"));
  EXPECT_EQ(plain.header.back(), "radius");
  EXPECT_FALSE(contains(slurp(paper / "config.toml"), "model="));
  EXPECT_FALSE(contains(slurp(paper / "config.toml"), "q-accel="));
  for (const std::string model : {"cv", "ctrv", "imm"}) {
    SCOPED_TRACE(model);
    const fs::path run = run_ok({log, "--model", model, "--q-accel", "2"}, model);
    const Csv track = parse_csv(slurp(run / "track.csv"));
    std::vector<std::string> header = plain.header;
    header.insert(header.end(), {"mode_cv", "mode_ct"});
    EXPECT_EQ(track.header, header);
    ASSERT_EQ(track.rows.size(), plain.rows.size());
    std::size_t turning = 0;
    for (std::size_t i = 0; i < track.rows.size(); ++i) {
      if (track.cell(i, "status") == "lost") continue;
      ASSERT_EQ(track.cell(i, "model"), model) << i;
      if (model == "imm") {
        EXPECT_NEAR(track.num(i, "mode_cv") + track.num(i, "mode_ct"), 1.0, 2e-6) << i;
      } else {
        EXPECT_EQ(track.cell(i, "mode_cv"), "") << i;
      }
      if (!track.cell(i, "radius").empty()) {
        ++turning;
        // The centre lies a radius from the position, square to the heading.
        const double de = track.num(i, "pe") - track.num(i, "centre_e");
        const double dn = track.num(i, "pn") - track.num(i, "centre_n");
        EXPECT_NEAR(std::hypot(de, dn), track.num(i, "radius"), 1e-4 * track.num(i, "radius"));
        EXPECT_NEAR(de * track.num(i, "heading_e") + dn * track.num(i, "heading_n"), 0,
                    1e-4 * track.num(i, "radius"));
      }
    }
    EXPECT_EQ(turning == 0, model == "cv") << "only CV never turns";
    const json summary = json::parse(slurp(run / "summary.json"));
    EXPECT_EQ(summary.at("model"), model);
    const std::string config = slurp(run / "config.toml");
    EXPECT_TRUE(contains(config, "\nmodel=\"" + model + "\"\n")) << config;
    EXPECT_TRUE(contains(config, "\nq-accel=2\n")) << config;
    EXPECT_EQ(contains(config, "\nq-turn="), model != "cv") << config;
    EXPECT_EQ(contains(config, "\nimm-stay="), model == "imm") << config;
    const fs::path again = run_ok({log, "--config", (run / "config.toml").string()}, model + "2");
    EXPECT_EQ(slurp(again / "track.csv"), slurp(run / "track.csv"));
  }
}

// ------------------------------------------------------------------ 4. determinism

TEST_F(FilterTool, SameInputSameOutput) {
  const std::string log = (kData / "eight_bernoulli_30hz.csv").string();
  const fs::path a = run_ok({log, "--gate", "13.8"}, "a");
  const fs::path b = run_ok({log, "--gate", "13.8"}, "b");
  for (const char* f : {"track.csv", "predictions.csv", "config.toml"})
    EXPECT_EQ(slurp(a / f), slurp(b / f)) << f;
  json sa = json::parse(slurp(a / "summary.json")), sb = json::parse(slurp(b / "summary.json"));
  ASSERT_TRUE(sa.contains("elapsed_seconds"));
  sa.erase("elapsed_seconds");
  sb.erase("elapsed_seconds");
  EXPECT_EQ(sa, sb);
}

// ------------------------------------------------------------------ 5. --paper

TEST_F(FilterTool, PaperPresetAndExplicitFlagsOverIt) {
  const std::string log = (kData / "eight_gerono_20hz.csv").string();
  const fs::path plain = run_ok({log}, "plain");
  const fs::path paper = run_ok({log, "--paper"}, "paper");
  std::string config = slurp(paper / "config.toml");
  EXPECT_TRUE(contains(config, "\nbaseline=1\n")) << config;
  EXPECT_TRUE(contains(config, "\nheading=\"last-difference\"\n")) << config;
  EXPECT_TRUE(contains(config, "\npredictor-baseline=1\n")) << config;
  EXPECT_TRUE(contains(config, "\nfit-source=\"measurements\"\n")) << config;
  EXPECT_FALSE(contains(config, "\npaper=")) << "the preset is written out, not as a flag";
  EXPECT_EQ(
      json::parse(slurp(paper / "summary.json")).at("resolved").at("baseline_samples").get<int>(),
      1);
  EXPECT_NE(slurp(paper / "track.csv"), slurp(plain / "track.csv"));

  const fs::path four = run_ok({log, "--paper", "--baseline", "4"}, "four");
  config = slurp(four / "config.toml");
  EXPECT_TRUE(contains(config, "\nbaseline=4\n")) << config;
  EXPECT_TRUE(contains(config, "\nheading=\"last-difference\"\n")) << config;
  EXPECT_TRUE(contains(config, "\npredictor-baseline=1\n")) << config;
  EXPECT_EQ(
      json::parse(slurp(four / "summary.json")).at("resolved").at("baseline_samples").get<int>(),
      4);
  EXPECT_NE(slurp(four / "track.csv"), slurp(paper / "track.csv"));
}

// ------------------------------------------------------------------ 6. bad input

struct BadCase {
  std::string what;
  std::string file;                    // the LOG argument
  std::optional<std::string> content;  // written to `file` first; nullopt: leave as is
  std::vector<std::string> extra;      // more arguments
  int code;
  std::string begins;  // the message after "tsp-filter: error: "
};

// Each bad input: exit code, one line naming the file, position and problem;
// no output folder when there was none, an existing one untouched.
TEST_F(FilterTool, BadInputIsRefusedAndWritesNothing) {
  const std::string good_text = slurp(kData / "circle_10hz.csv");
  spit(work_ / "good.csv", good_text);
  // A malformed number deep in a real log: line numbers count comment lines.
  std::vector<std::string> lines = lines_of(good_text);
  ASSERT_GT(lines.size(), 700u);
  std::vector<std::string> cells = split(lines[699]);
  cells[1] = "12.3.4";
  lines[699] = cells[0] + "," + cells[1] + "," + cells[2] + "," + cells[3] + "," + cells[4];
  std::string late;
  for (const auto& l : lines)
    late += l + "\n";

  const std::vector<BadCase> cases = {
      {"missing file", "missing.csv", std::nullopt, {}, 1, "missing.csv: no such file"},
      {"empty file", "empty.csv", "", {}, 1, "empty.csv: empty file"},
      {"comments only", "comments.csv", "# nothing\n\n", {}, 1, "comments.csv: empty file"},
      {"header only",
       "header.csv",
       "# a comment\nt,pe,pn\n",
       {},
       1,
       "header.csv: no data rows after the header (line 2)"},
      {"missing column pn",
       "no_pn.csv",
       "# a comment\nt,pe\n0,1\n0.1,2\n",
       {},
       1,
       "no_pn.csv:2: missing column 'pn'"},
      {"unknown column",
       "unknown.csv",
       "t,pe,pn,foo\n0,1,2,3\n",
       {},
       1,
       "unknown.csv:1:4: unknown column 'foo'"},
      {"malformed number",
       "malformed.csv",
       "t,pe,pn\n0,1,2\n0.1,1.2x,3\n",
       {},
       1,
       "malformed.csv:3:2: malformed number '1.2x'"},
      {"malformed number late in a log",
       "late.csv",
       late,
       {},
       1,
       "late.csv:700:2: malformed number '12.3.4'"},
      {"NaN",
       "nan.csv",
       "t,pe,pn\n0,1,2\n0.1,nan,3\n",
       {},
       1,
       "nan.csv:3:2: 'nan' in column 'pe' is not a finite number"},
      {"inf",
       "inf.csv",
       "t,pe,pn\n0,1,2\n0.1,1,inf\n",
       {},
       1,
       "inf.csv:3:3: 'inf' in column 'pn' is not a finite number"},
      {"timestamps repeating",
       "repeat.csv",
       "t,pe,pn\n0,1,2\n0.1,1,3\n0.1,2,2\n",
       {},
       1,
       "repeat.csv:4:1: time 0.1 repeats the previous row's time 0.1 (line 3)"},
      {"timestamps going backwards",
       "backwards.csv",
       "t,pe,pn\n0,1,2\n0.2,1,3\n0.1,2,2\n",
       {},
       1,
       "backwards.csv:4:1: time 0.1 goes backwards from the previous row's time 0.2 (line 3)"},
      {"wrong field count",
       "fields.csv",
       "t,pe,pn\n0,1,2\n0.1,1,3,4\n",
       {},
       1,
       "fields.csv:3: expected 3 fields, found 4"},
      {"max-gap out of range",
       "good.csv",
       std::nullopt,
       {"--max-gap", "-1"},
       2,
       "max-gap must be a finite number of seconds > 0"},
      {"fit-window shorter than two baselines",
       "good.csv",
       std::nullopt,
       {"--fit-window", "3", "--baseline", "5"},
       2,
       "fit-window (3 = 3 samples) must span at least 2 x baseline + 1 = 11 samples"},
      {"bad span text",
       "good.csv",
       std::nullopt,
       {"--fit-window", "2.5"},
       2,
       "fit-window: expected a whole number of samples"},
  };

  // An existing folder with a previous good run in it.
  const fs::path prev = run_ok({"good.csv"}, "prev");
  const auto prev_files = snapshot(prev);
  ASSERT_EQ(prev_files.size(), kOutputs.size());

  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.what);
    if (c.content) spit(work_ / c.file, *c.content);
    const bool input_exists = fs::exists(work_ / c.file);
    const std::string input = input_exists ? slurp(work_ / c.file) : "";
    const std::set<std::string> before = names_in(work_);

    std::vector<std::string> args = {c.file, "-o", "fresh"};
    args.insert(args.end(), c.extra.begin(), c.extra.end());
    Result r = run(args);
    EXPECT_EQ(r.code, c.code) << r;
    expect_one_error_line(r, c.begins);
    EXPECT_FALSE(fs::exists(work_ / "fresh")) << "a failed run created its output folder";
    EXPECT_EQ(names_in(work_), before) << "a failed run left something behind";

    args[2] = "prev";
    r = run(args);
    EXPECT_EQ(r.code, c.code) << r;
    expect_one_error_line(r, c.begins);
    EXPECT_EQ(snapshot(prev), prev_files) << "a failed run changed an existing folder";

    EXPECT_EQ(fs::exists(work_ / c.file), input_exists);
    if (input_exists) {
      EXPECT_EQ(slurp(work_ / c.file), input) << "the input was changed";
    }
  }
}

TEST_F(FilterTool, BadOutputFolderIsRefused) {
  spit(work_ / "good.csv", slurp(kData / "circle_10hz.csv"));
  spit(work_ / "plain.txt", "a regular file\n");
  const std::string good = slurp(work_ / "good.csv");
  struct Case {
    std::string what, out, begins;
  };
  const std::vector<Case> cases = {
      {"folder under a regular file", "plain.txt/sub",
       "plain.txt/sub: cannot create output folder"},
      {"folder deeper under a regular file", "plain.txt/a/b",
       "plain.txt/a/b: cannot create output folder"},
      {"a regular file", "plain.txt", "plain.txt: exists and is not a folder"},
      {"the input file itself", "good.csv", "good.csv: the output folder is the input file"},
      {"the input file by another path", "./good.csv",
       "./good.csv: the output folder is the input file"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    const std::set<std::string> before = names_in(work_);
    const Result r = run({"good.csv", "-o", c.out});
    EXPECT_EQ(r.code, 1) << r;
    expect_one_error_line(r, c.begins);
    EXPECT_EQ(names_in(work_), before);
    EXPECT_EQ(slurp(work_ / "good.csv"), good) << "the input was changed";
    EXPECT_EQ(slurp(work_ / "plain.txt"), "a regular file\n");
    EXPECT_TRUE(fs::is_regular_file(work_ / "plain.txt"));
  }

  // A missing folder several levels deep is created whole, and removed whole
  // when the run fails late (a setting that does not fit the log).
  Result r = run({"good.csv", "-o", "new/a/b", "--fit-window", "3", "--baseline", "5"});
  EXPECT_EQ(r.code, 2) << r;
  EXPECT_FALSE(fs::exists(work_ / "new"));
  r = run({"good.csv", "-o", "new/a/b", "-q"});
  EXPECT_EQ(r.code, 0) << r;
  EXPECT_EQ(r.out, "") << "--quiet prints nothing";
  EXPECT_EQ(names_in(work_ / "new/a/b"), kOutputs);
}

// Replaying into the run's own folder would overwrite the config being read:
// refused, and the folder keeps its files (no temporaries either).
TEST_F(FilterTool, ReplayIntoItsOwnFolderIsRefused) {
  const std::string log = (kData / "circle_10hz.csv").string();
  const fs::path out = run_ok({log}, "out");
  const auto files = snapshot(out);
  const Result r = run({log, "-o", "out", "--config", "out/config.toml"});
  EXPECT_EQ(r.code, 1) << r;
  expect_one_error_line(r, "out/config.toml: output would replace the input");
  EXPECT_EQ(snapshot(out), files);
}

TEST_F(FilterTool, BadConfigFileIsRefused) {
  const std::string log = (kData / "circle_10hz.csv").string();
  const std::string log_text = slurp(log);
  const fs::path good = run_ok({log}, "good");
  const std::string config = slurp(good / "config.toml");
  const auto replaced = [&](const std::string& line, const std::string& by) {
    const std::size_t at = config.find("\n" + line + "\n");
    EXPECT_NE(at, std::string::npos) << line << " not in\n" << config;
    std::string text = config;
    if (at != std::string::npos) text.replace(at + 1, line.size(), by);
    return text;
  };
  spit(work_ / "range.toml", replaced("max-gap=3", "max-gap=-1"));
  spit(work_ / "type.toml", replaced("gate=0", "gate=\"high\""));
  struct Case {
    std::string what, file;
    int code;
  };
  for (const Case& c : {Case{"a setting out of range", "range.toml", 2},
                        Case{"a value of the wrong type", "type.toml", -1}}) {
    SCOPED_TRACE(c.what);
    const Result r = run({log, "-o", "out", "--config", c.file});
    EXPECT_NE(r.code, 0) << r;
    if (c.code > 0) {
      EXPECT_EQ(r.code, c.code) << r;
      expect_one_error_line(r, "max-gap must be");
    }
    EXPECT_FALSE(fs::exists(work_ / "out"));
  }
  EXPECT_EQ(slurp(log), log_text);
}

TEST_F(FilterTool, ConfigFileWithAnUnknownKeyIsRefused) {
  const std::string log = (kData / "circle_10hz.csv").string();
  const fs::path good = run_ok({log}, "good");
  spit(work_ / "typo.toml", slurp(good / "config.toml") + "max-gapp=1\n");
  const Result r = run({log, "-o", "out", "--config", "typo.toml"});
  EXPECT_EQ(r.code, 2) << r;
  expect_one_error_line(r, "typo.toml:");
  EXPECT_TRUE(contains(r.err, "unknown setting 'max-gapp'")) << r;
  EXPECT_FALSE(fs::exists(work_ / "out"));
}

// ------------------------------------------------------------------ 7. --help

TEST_F(FilterTool, HelpNamesEveryOptionGroup) {
  const Result r = run({"--help"});
  EXPECT_EQ(r.code, 0) << r;
  std::set<std::string> group_lines;
  for (const std::string& line : lines_of(r.out))
    if (!line.empty() && line.back() == ':' && line.front() != ' ') group_lines.insert(line);
  for (const char* group : {"Noise", "Motion fit", "Prediction", "Gaps", "Log columns"}) {
    const bool found = std::any_of(group_lines.begin(), group_lines.end(),
                                   [&](const auto& l) { return l.rfind(group, 0) == 0; });
    EXPECT_TRUE(found) << "no option group '" << group << "' in\n" << r.out;
  }
  for (const char* flag :
       {"--output", "--config", "--paper", "--q-ee", "--sigma", "--fit-window", "--baseline",
        "--horizons", "--max-gap", "--gate", "--col-t", "--ignore-column", "--ignore-unknown"})
    EXPECT_TRUE(contains(r.out, flag)) << flag;
  EXPECT_FALSE(fs::exists(work_ / "track.csv"));
  EXPECT_TRUE(names_in(work_).empty());
}

// ------------------------------------------------------------------ 8. columns

TEST_F(FilterTool, ColumnAliasesAndMappedColumnsGiveTheSameTrack) {
  const fs::path sim = simulate(
      "sim.csv", {"--shape", "gerono", "--size", "20", "--speed", "4.5", "--rate", "20",
                  "--duration", "20", "--sigma", "0.5", "--dropout", "0.02", "--seed", "11"});
  const std::string text = slurp(sim);
  ASSERT_EQ(parse_csv(text).header,
            (std::vector<std::string>{"t", "pe", "pn", "truth_pe", "truth_pn"}));
  spit(work_ / "alias.csv", with_header(text, "time,east,north,truth_pe,truth_pn"));
  spit(work_ / "mapped.csv", with_header(text, "stamp,E,N,truth_pe,truth_pn"));

  const fs::path standard = run_ok({"sim.csv"}, "standard");
  const fs::path alias = run_ok({"alias.csv"}, "alias");
  const fs::path mapped =
      run_ok({"mapped.csv", "--col-t", "stamp", "--col-pe", "E", "--col-pn", "N"}, "mapped");
  const std::string track = slurp(standard / "track.csv");
  ASSERT_EQ(parse_csv(track).rows.size(), parse_csv(text).rows.size());
  for (const fs::path& dir : {alias, mapped}) {
    SCOPED_TRACE(dir.filename().string());
    EXPECT_EQ(slurp(dir / "track.csv"), track);
    EXPECT_EQ(slurp(dir / "predictions.csv"), slurp(standard / "predictions.csv"));
  }
  // The mapping is written to config.toml, so the replay finds the columns.
  const std::string config = slurp(mapped / "config.toml");
  EXPECT_TRUE(contains(config, "\ncol-t=\"stamp\"\n")) << config;
  const fs::path replay = run_ok({"mapped.csv", "--config", "mapped/config.toml"}, "replay");
  EXPECT_EQ(slurp(replay / "track.csv"), track);

  // Without the mapping the same file is refused, naming the column.
  const Result r = run({"mapped.csv", "-o", "unmapped"});
  EXPECT_EQ(r.code, 1) << r;
  expect_one_error_line(r, "mapped.csv:");
  EXPECT_TRUE(contains(r.err, "unknown column 'stamp'")) << r;
  EXPECT_FALSE(fs::exists(work_ / "unmapped"));
}

// A log in latitude and longitude (the simulated eight's metres turned into
// degrees here with the tangent plane, WGS84's radii of curvature at the
// origin; under 0.1 mm off at 20 m) tracks as the log in metres does, around
// --origin; summary.json and config.toml say the origin; a latitude out of
// range is one line.
TEST_F(FilterTool, ALatitudeLongitudeLogTracksInLocalMetresAroundItsOrigin) {
  const fs::path sim =
      simulate("sim.csv", {"--shape", "gerono", "--size", "20", "--speed", "4.5", "--rate", "20",
                           "--duration", "10", "--sigma", "0.5", "--seed", "11"});
  const Csv metres = parse_csv(slurp(sim));
  const double lat0 = 47.3977419, lon0 = 8.5455938, a = 6378137, f = 1 / 298.257223563;
  const double e2 = f * (2 - f), rad = 3.14159265358979323846 / 180;
  const double s0 = std::sin(lat0 * rad);
  const double r_n = a / std::sqrt(1 - e2 * s0 * s0), r_m = r_n * (1 - e2) / (1 - e2 * s0 * s0);
  std::ostringstream gps;
  gps.precision(15);
  gps << "t,lat,lon,truth_pe,truth_pn\n";
  for (std::size_t i = 0; i < metres.rows.size(); ++i)
    gps << metres.cell(i, "t") << "," << lat0 + metres.num(i, "pn") / r_m / rad << ","
        << lon0 + metres.num(i, "pe") / (r_n * std::cos(lat0 * rad)) / rad << ","
        << metres.cell(i, "truth_pe") << "," << metres.cell(i, "truth_pn") << "\n";
  spit(work_ / "gps.csv", gps.str());

  const fs::path standard = run_ok({"sim.csv"}, "standard");
  const fs::path local = run_ok({"gps.csv", "--origin", "47.3977419,8.5455938"}, "local");
  const Csv want = parse_csv(slurp(standard / "track.csv"));
  const Csv got = parse_csv(slurp(local / "track.csv"));
  ASSERT_EQ(got.rows.size(), want.rows.size());
  for (std::size_t i = 0; i < want.rows.size(); ++i) {
    if (want.cell(i, "pe").empty()) continue;
    ASSERT_NEAR(got.num(i, "pe"), want.num(i, "pe"), 1e-3) << "row " << i;
    ASSERT_NEAR(got.num(i, "pn"), want.num(i, "pn"), 1e-3) << "row " << i;
  }
  const json summary = json::parse(slurp(local / "summary.json"));
  EXPECT_EQ(summary["origin"]["lat"].get<double>(), lat0);
  EXPECT_EQ(summary["origin"]["lon"].get<double>(), lon0);
  EXPECT_EQ(summary["origin"]["alt"].get<double>(), 0.0);
  EXPECT_FALSE(json::parse(slurp(standard / "summary.json")).contains("origin"));
  const std::string config = slurp(local / "config.toml");
  EXPECT_TRUE(contains(config, "\norigin=\"47.3977419,8.5455938\"\n")) << config;
  const fs::path replay = run_ok({"gps.csv", "--config", "local/config.toml"}, "replay");
  EXPECT_EQ(slurp(replay / "track.csv"), slurp(local / "track.csv"));

  spit(work_ / "far.csv", "t,lat,lon\n0,47,8\n0.1,47,8\n0.2,-91,8\n");
  const Result r = run({"far.csv", "-o", "far"});
  EXPECT_EQ(r.code, 1) << r;
  expect_one_error_line(r,
                        "far.csv:4:2: latitude -91 is outside [-90, 90] degrees in column 'lat'");
  EXPECT_FALSE(fs::exists(work_ / "far"));
  const Result bad_origin = run({"gps.csv", "--origin", "47.3", "-o", "bad"});
  EXPECT_EQ(bad_origin.code, 2) << bad_origin;  // a bad setting, as every other one
  expect_one_error_line(bad_origin, "origin: expected LAT,LON or LAT,LON,ALT");
  EXPECT_FALSE(fs::exists(work_ / "bad"));
}

// --ignore-unknown was once lost on the way through config.toml: the replay
// of a run on a log with extra columns then refused the log.
TEST_F(FilterTool, IgnoreUnknownIsReplayedFromConfigToml) {
  const fs::path sim =
      simulate("sim.csv", {"--shape", "circle", "--duration", "10", "--seed", "3"});
  std::string text = slurp(sim);
  text = with_header(text, "t,pe,pn,truth_pe,truth_pn");
  std::string extra;
  for (const std::string& line : tsp::testing::lines_of(text))
    if (tsp::testing::is_data_line(line))
      extra += line + (line.rfind("t,", 0) == 0 ? ",battery\n" : ",12.5\n");
  spit(work_ / "extra.csv", extra);
  const fs::path first = run_ok({"extra.csv", "--ignore-unknown"}, "first");
  EXPECT_TRUE(contains(slurp(first / "config.toml"), "\nignore-unknown=true\n"));
  const fs::path replay = run_ok({"extra.csv", "--config", "first/config.toml"}, "replay");
  EXPECT_EQ(slurp(replay / "track.csv"), slurp(first / "track.csv"));
}

// ------------------------------------------------------------------ 9. per-row noise

// By default R is the log's own noise, estimated and said so; --sigma S and
// r-* (flag or an old config.toml without measurement-noise) give it; the
// config a run writes repeats it.
TEST_F(FilterTool, MeasurementNoiseFromTheLogByDefaultAndGivenOnRequest) {
  simulate("eight.csv", {"--sigma", "0.7", "--duration", "120", "--seed", "2"});
  const auto noise = [&](const fs::path& dir) {
    return json::parse(slurp(dir / "summary.json"))["measurement_noise"];
  };
  const Result r = run({"eight.csv", "-o", "auto"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_NE(r.out.find("measurement noise from the log: sigma 0."), std::string::npos) << r;
  const json a = noise(work_ / "auto");
  EXPECT_EQ(a["source"], "estimated");
  EXPECT_NEAR(std::sqrt(a["r_ee"].get<double>()), 0.7, 0.07);  // within 10% of the truth
  EXPECT_NEAR(a["estimate"]["sigma_n"].get<double>(), 0.7, 0.07);
  const std::string config = slurp(work_ / "auto" / "config.toml");
  EXPECT_NE(config.find("\nmeasurement-noise=\"auto\"\n"), std::string::npos) << config;
  // The run's config repeats it: the same track.
  run_ok({"eight.csv", "--config", "auto/config.toml"}, "again");
  EXPECT_EQ(slurp(work_ / "again" / "track.csv"), slurp(work_ / "auto" / "track.csv"));

  const json s = noise(run_ok({"eight.csv", "--sigma", "0.5"}, "sigma"));
  EXPECT_EQ(s["source"], "given");
  EXPECT_EQ(s["r_ee"].get<double>(), 0.25);
  const json e = noise(run_ok({"eight.csv", "--r-ee", "0.3"}, "ree"));
  EXPECT_EQ(e["source"], "given");
  EXPECT_EQ(e["r_ee"].get<double>(), 0.3);
  EXPECT_EQ(e["r_nn"].get<double>(), 0.25);
  // An old config (R given, no measurement-noise key) reads as it did.
  spit(work_ / "old.toml", "r-ee=0.09\nr-en=0\nr-nn=0.09\n");
  EXPECT_EQ(noise(run_ok({"eight.csv", "--config", "old.toml"}, "old"))["source"], "given");
  // Explicitly auto, even with r-* beside it (a run's own config.toml).
  EXPECT_EQ(noise(run_ok({"eight.csv", "--sigma", "auto"}, "sauto"))["source"], "estimated");

  const Result bad = run({"eight.csv", "-o", "bad", "--sigma", "fuzzy"});
  EXPECT_EQ(bad.code, 2) << bad;
  expect_one_error_line(bad, "--sigma: expected auto or a standard deviation > 0 m, got 'fuzzy'");
  EXPECT_FALSE(fs::exists(work_ / "bad"));
}

// Rows 1 ns apart: the spans in seconds would be billions of samples; the
// run takes them over the whole log, at once, and says why on stderr and
// in summary.json (it once ran 89 s and died of bad_alloc).
TEST_F(FilterTool, NanosecondStepsFinishWithAWarningNotAnAllocation) {
  std::string text = "t,pe,pn\n";
  for (int i = 0; i < 200; ++i) {
    char row[64];
    std::snprintf(row, sizeof row, "%.9f,%.2f,0\n", 1e-9 * i, 0.01 * (i % 7));
    text += row;
  }
  spit(work_ / "ns.csv", text);
  // Read as they are, times 1 ns apart are refused as seconds (a doubtful
  // unit, README "Formats and time units")...
  const Result refused = run({"ns.csv", "-o", "ns"});
  EXPECT_EQ(refused.code, 1) << refused;
  EXPECT_EQ(refused.err,
            "tsp-filter: error: ns.csv:2:1: times step by 1e-9 (median), too fine for seconds "
            "(over a megahertz); say --time-scale s to read them as seconds\n");
  // ... and, said to be seconds, finish with a warning, not an allocation.
  const Result r = run({"ns.csv", "-o", "ns", "--time-scale", "s"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_NE(r.err.find("tsp-filter: warning: ns.csv: fit-window 2s is 2e+09 samples"),
            std::string::npos)
      << r;
  const json w = json::parse(slurp(work_ / "ns" / "summary.json"))["warnings"];
  ASSERT_EQ(w.size(), 2u);
  EXPECT_NE(w[0].get<std::string>().find("are the times in seconds?"), std::string::npos);
}

// Q is matched to the log's innovations by default, said in the output and
// summary.json; a value given by flag or config (or an old config with q-*
// and no process-noise key) wins.
TEST_F(FilterTool, ProcessNoiseMatchedToTheLogByDefaultAndGivenOnRequest) {
  simulate("eight.csv", {"--sigma", "0.5", "--duration", "90", "--seed", "4"});
  const auto process = [&](const fs::path& dir) {
    return json::parse(slurp(dir / "summary.json"))["process_noise"];
  };
  const Result r = run({"eight.csv", "-o", "auto"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_NE(r.out.find("process noise matched to the innovations: q 0."), std::string::npos) << r;
  const json a = process(work_ / "auto");
  EXPECT_EQ(a["source"], "matched");
  EXPECT_NEAR(a["match"]["median_nis"].get<double>(), 2 * std::log(2.0), 0.03);
  EXPECT_EQ(a["match"]["at_bound"], "none");
  // The slow eight wants far less than the old fixed q = 1.
  EXPECT_LT(a["q_ee"].get<double>(), 0.8);
  EXPECT_EQ(a["q_ee"], a["q_nn"]);
  const std::string config = slurp(work_ / "auto" / "config.toml");
  EXPECT_NE(config.find("\nprocess-noise=\"auto\"\n"), std::string::npos) << config;
  run_ok({"eight.csv", "--config", "auto/config.toml"}, "again");
  EXPECT_EQ(slurp(work_ / "again" / "track.csv"), slurp(work_ / "auto" / "track.csv"));

  const json q = process(run_ok({"eight.csv", "--q", "0.5"}, "q"));
  EXPECT_EQ(q["source"], "given");
  EXPECT_EQ(q["q_ee"].get<double>(), 0.5);
  EXPECT_FALSE(q.contains("match"));
  EXPECT_EQ(process(run_ok({"eight.csv", "--q-ee", "0.3"}, "qee"))["q_nn"].get<double>(), 1.0);
  spit(work_ / "old.toml", "q-ee=2\nq-en=0\nq-nn=2\n");
  EXPECT_EQ(process(run_ok({"eight.csv", "--config", "old.toml"}, "old"))["source"], "given");
  EXPECT_EQ(process(run_ok({"eight.csv", "--q", "auto"}, "qauto"))["source"], "matched");
  // The model bank matches its acceleration noise instead.
  const json cv = process(run_ok({"eight.csv", "--model", "cv"}, "cv"));
  EXPECT_EQ(cv["source"], "matched");
  EXPECT_TRUE(cv.contains("q_accel"));
  EXPECT_NE(cv["q_accel"].get<double>(), 5.0);

  const Result bad = run({"eight.csv", "-o", "bad", "--q", "lots"});
  EXPECT_EQ(bad.code, 2) << bad;
  expect_one_error_line(bad, "--q: expected auto or a process noise PSD >= 0 m^2/s, got 'lots'");
  EXPECT_FALSE(fs::exists(work_ / "bad"));
}

TEST_F(FilterTool, PerRowSigmaSetsTheMeasurementNoise) {
  const fs::path sim = simulate(
      "sim.csv", {"--shape", "circle", "--size", "15", "--speed", "3", "--rate", "10", "--duration",
                  "20", "--sigma", "0.5", "--dropout", "0.02", "--write-sigma", "--seed", "5"});
  const std::string text = slurp(sim);
  ASSERT_EQ(parse_csv(text).header,
            (std::vector<std::string>{"t", "pe", "pn", "sigma", "truth_pe", "truth_pn"}));
  spit(work_ / "tight.csv", with_column_value(text, "sigma", "0.1"));
  spit(work_ / "loose.csv", with_column_value(text, "sigma", "1.0"));

  const Csv tight = parse_csv(slurp(run_ok({"tight.csv"}, "tight") / "track.csv"));
  const Csv loose = parse_csv(slurp(run_ok({"loose.csv"}, "loose") / "track.csv"));
  const Csv ignored =
      parse_csv(slurp(run_ok({"tight.csv", "--ignore-column", "sigma"}, "ignored") / "track.csv"));
  ASSERT_EQ(tight.rows.size(), parse_csv(text).rows.size());
  ASSERT_EQ(loose.rows.size(), tight.rows.size());
  ASSERT_EQ(ignored.rows.size(), tight.rows.size());

  // The first fix starts from its own R = sigma^2 I (default --r-ee is 0.25).
  const std::vector<std::string> pt = tight.column("p_ee"), pl = loose.column("p_ee");
  const std::vector<std::string> pnt = tight.column("p_nn"), st = tight.column("status");
  const std::vector<std::string> sl = loose.column("status");
  ASSERT_EQ(st[0], "reset");
  EXPECT_NEAR(num(pt[0]), 0.01, 1e-12);
  EXPECT_NEAR(num(pnt[0]), 0.01, 1e-12);
  EXPECT_NEAR(num(pl[0]), 1.0, 1e-12);
  // Without its sigma column the log's R comes from its positions.
  const json noise = json::parse(slurp(work_ / "ignored" / "summary.json"))["measurement_noise"];
  EXPECT_EQ(noise["source"], "estimated");
  EXPECT_NEAR(num(ignored.column("p_ee")[0]), noise["r_ee"].get<double>(), 1e-12);

  std::size_t compared = 0;
  for (std::size_t i = 1; i < tight.rows.size(); ++i) {
    if (st[i] != "updated" || sl[i] != "updated") continue;
    EXPECT_LT(num(pt[i]), num(pl[i])) << "row " << i;
    EXPECT_LT(num(pt[i]), 0.01) << "row " << i << ": an update ends below R";
    ++compared;
  }
  EXPECT_GT(compared, tight.rows.size() / 2);
  EXPECT_NE(tight.column("pe"), loose.column("pe"));
}

// The README's figure: one percent outliers of 20 m on the simulated eight.
// With the default gate the filtered RMSE is within 10% of the run without
// outliers, every outlier row (where the two logs differ) is `gated` by
// `nis` with a test ratio above 1, and summary.json counts them; without the
// gate the same outliers double the error or worse.
TEST_F(FilterTool, DefaultGateKeepsTheEightsErrorWithOnePercentOutliers) {
  const std::vector<std::string> eight = {"--shape", "gerono", "--size", "20",         "--speed",
                                          "4.5",     "--rate", "20",     "--duration", "60",
                                          "--sigma", "0.5",    "--seed", "1"};
  std::vector<std::string> with_outliers = eight;
  with_outliers.insert(with_outliers.end(), {"--outliers", "0.01", "--outlier-sigma", "20"});
  simulate("clean.csv", eight);
  simulate("outliers.csv", with_outliers);
  const auto rmse = [&](const fs::path& dir) {
    return json::parse(slurp(dir / "summary.json"))["truth"]["filtered_rmse"].get<double>();
  };
  const fs::path clean = run_ok({"clean.csv"}, "clean");
  const fs::path gated = run_ok({"outliers.csv"}, "gated");
  const fs::path open = run_ok({"outliers.csv", "--gate-probability", "0"}, "open");
  EXPECT_NEAR(rmse(gated) / rmse(clean), 1.0, 0.10) << rmse(gated) << " vs " << rmse(clean);
  EXPECT_GT(rmse(open), 2 * rmse(clean));

  const Csv a = parse_csv(slurp(work_ / "clean.csv")), b = parse_csv(slurp(work_ / "outliers.csv"));
  const Csv track = parse_csv(slurp(gated / "track.csv"));
  ASSERT_EQ(a.rows.size(), track.rows.size());
  std::size_t outliers = 0, gated_rows = 0;
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    const bool outlier = a.cell(i, "pe") != b.cell(i, "pe");
    const std::string status = track.cell(i, "status");
    gated_rows += status == "gated";
    if (track.cell(i, "gate") == "nis") {
      EXPECT_GT(track.num(i, "gate_ratio"), 1.0) << i;
    } else if (status == "updated") {
      EXPECT_LE(track.num(i, "gate_ratio"), 1.0) << i;
    }
    if (!outlier) continue;
    ++outliers;
    EXPECT_EQ(status, "gated") << "row " << i;
    EXPECT_EQ(track.cell(i, "gate"), "nis") << "row " << i;
  }
  EXPECT_GT(outliers, 5u);
  const json gates = json::parse(slurp(gated / "summary.json"))["gates"];
  EXPECT_EQ(gates["rejected"]["nis"].get<std::size_t>(), gated_rows);
  EXPECT_NEAR(gates["nis_threshold"].get<double>(), -2 * std::log(1 - 0.9999), 1e-9);
}

// An old config's `gate` alone decides, as before gate-probability: 0 is no
// gate at all; a threshold is used as given. Bad gate values are one line.
TEST_F(FilterTool, AGateGivenAloneDecidesAsBefore) {
  simulate("eight.csv", {"--duration", "30", "--outliers", "0.02", "--outlier-sigma", "20"});
  const fs::path off = run_ok({"eight.csv", "--gate-probability", "0"}, "off");
  spit(work_ / "old.toml", "gate=0\n");
  const fs::path old = run_ok({"eight.csv", "--config", "old.toml"}, "old");
  EXPECT_EQ(slurp(old / "track.csv"), slurp(off / "track.csv"));
  const fs::path fixed = run_ok({"eight.csv", "--gate", "9.21"}, "fixed");
  const json g = json::parse(slurp(fixed / "summary.json"))["gates"];
  EXPECT_EQ(g["nis_threshold"].get<double>(), 9.21);
  EXPECT_EQ(g["widened_by_median_of"].get<int>(), 0);
  const std::string config = slurp(fixed / "config.toml");
  EXPECT_TRUE(contains(config, "\ngate=9.21\n")) << config;
  EXPECT_TRUE(contains(config, "\ngeofence=\"none\"\n")) << config;
  const Result r = run({"eight.csv", "-o", "bad", "--geofence", "1,2,3"});
  EXPECT_EQ(r.code, 2) << r;
  expect_one_error_line(r, "geofence: expected 4 comma-separated numbers, got '1,2,3'");
  const Result p = run({"eight.csv", "-o", "bad", "--gate-probability", "1"});
  EXPECT_EQ(p.code, 2) << p;
  expect_one_error_line(p, "gate-probability must be in [0, 1)");
  EXPECT_FALSE(fs::exists(work_ / "bad"));
}

}  // namespace

// ------------------------------------------------------------------ 10. PX4 ULog

namespace {

// A ULog of one topic written here from the spec's layouts: a circle of
// 20 m at 10 Hz in PX4's north-east-down x, y, z.
std::string circle_ulog(std::size_t rows) {
  std::string b("ULog\x01\x12\x35\x01", 8);
  const auto le = [&](std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i)
      b += static_cast<char>((v >> (8 * i)) & 0xff);
  };
  const auto message = [&](char type, const std::string& body) {
    le(body.size(), 2);
    b += type;
    b += body;
  };
  le(0, 8);
  message('F', "vehicle_local_position:uint64_t timestamp;float x;float y;float z;bool xy_valid;");
  message('A', std::string("\0\0\0", 3) + "vehicle_local_position");
  for (std::size_t i = 0; i < rows; ++i) {
    const double a = 0.05 * static_cast<double>(i);
    std::string row("\0\0", 2);
    std::swap(b, row);  // le() appends to b: write the row there, then swap back
    le(1000000 + 100000 * i, 8);
    for (float v :
         {static_cast<float>(20 * std::cos(a)), static_cast<float>(20 * std::sin(a)), -5.0f}) {
      std::uint32_t u;
      std::memcpy(&u, &v, 4);
      le(u, 4);
    }
    b += '\1';
    std::swap(b, row);
    message('D', row);
  }
  return b;
}

}  // namespace

TEST_F(FilterTool, ReadsAPx4UlogTurnedFromNedToEnuAndListsItsTopics) {
  spit(work_ / "circle.ulg", circle_ulog(300));
  const Result listed = run({"--list-topics", "circle.ulg"});
  EXPECT_EQ(listed.code, 0) << listed;
  const std::size_t line = listed.out.find("  vehicle_local_position[0] ");
  ASSERT_NE(line, std::string::npos) << listed;
  const std::string row = listed.out.substr(line, listed.out.find('\n', line) - line);
  EXPECT_NE(row.find(" 300 "), std::string::npos) << row;  // its rows
  EXPECT_NE(listed.out.find("fields: timestamp, x, y, z, xy_valid"), std::string::npos) << listed;

  const Result r = run({"circle.ulg", "-o", "out"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_NE(r.out.find("\n  read as ULog topic vehicle_local_position[0]: NED x,y,z -> ENU (pe = "
                       "y, pn = x, pu = -z)\n"),
            std::string::npos)
      << r;
  const Csv track = parse_csv(slurp(work_ / "out" / "track.csv"));
  ASSERT_EQ(track.rows.size(), 300u);
  // Row 100: x (north) = 20 cos 5, y (east) = 20 sin 5; the filtered track
  // on these exact positions is within a metre, and pe is east.
  EXPECT_NEAR(num(track.rows[100][track.col("pe")]), 20 * std::sin(5.0), 1.0);
  EXPECT_NEAR(num(track.rows[100][track.col("pn")]), 20 * std::cos(5.0), 1.0);

  const Result csv = run({"--list-topics", (kData / "circle_10hz.csv").string()});
  EXPECT_EQ(csv.code, 1);
  EXPECT_NE(csv.err.find("not a ULog file"), std::string::npos) << csv;
  expect_one_error_line(run({"-o", "x"}), "LOG is required");
}
