// End-to-end tests of the tools over many inputs: tsp-filter over several
// logs and folders of them (-j, batch.csv, --json, --quiet, --plan, the
// progress bar) and tsp-report over a folder of runs. Each log is written
// here with known rows, or copied from data/; what the tools print and
// write is read back with code of this file's own.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "../support/csv_table.hpp"
#include "../support/test_paths.hpp"
#include "../support/tool_runner.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using tsp::testing::Csv;
using tsp::testing::is_data_line;
using tsp::testing::lines_of;
using tsp::testing::parse_csv;
using tsp::testing::shell_quote;
using tsp::testing::slurp;
using tsp::testing::spit;
using Result = tsp::testing::ToolResult;

namespace {

const std::string kFilter = std::string(TSP_BINARY_DIR) + "/apps/tsp-filter/tsp-filter";
const std::string kReport = std::string(TSP_BINARY_DIR) + "/apps/tsp-report/tsp-report";
const fs::path kData = fs::path(TSP_SOURCE_DIR) / "data";
const std::set<std::string> kRunFiles = {"track.csv", "predictions.csv", "summary.json",
                                         "config.toml"};

std::set<std::string> names_in(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir))
    names.insert(e.path().filename().string());
  return names;
}

// A circle of radius 20 m at 10 Hz, `rows` rows, the fixes off the truth by
// a fixed pattern of +-0.3 m (no randomness: the same file every time).
std::string circle_log(int rows, double omega) {
  std::string text = "t,pe,pn,truth_pe,truth_pn\n";
  char line[160];
  for (int i = 0; i < rows; ++i) {
    const double t = 0.1 * i, e = 20 * std::cos(omega * t), n = 20 * std::sin(omega * t);
    const double de = 0.3 * ((i * 7) % 5 - 2) / 2, dn = 0.3 * ((i * 3) % 5 - 2) / 2;
    std::snprintf(line, sizeof line, "%.1f,%.4f,%.4f,%.4f,%.4f\n", t, e + de, n + dn, e, n);
    text += line;
  }
  return text;
}

// Rows of a CSV text, counted on its lines: every data line after the header.
std::size_t data_rows(const std::string& text) {
  std::size_t n = 0;
  bool header = false;
  for (const std::string& line : lines_of(text)) {
    if (!is_data_line(line)) continue;
    n += header;
    header = true;
  }
  return n;
}

// The filtered track's RMSE against the log's truth, from the two files.
double filtered_rmse(const std::string& log_text, const std::string& track_text) {
  const Csv log = parse_csv(log_text), track = parse_csv(track_text);
  const auto te = log.column("truth_pe"), tn = log.column("truth_pn");
  const auto fe = track.column("pe"), fn = track.column("pn"), st = track.column("status");
  double se = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < log.rows.size() && i < track.rows.size(); ++i) {
    if (st[i] == "lost" || te[i].empty()) continue;
    se += std::pow(std::stod(fe[i]) - std::stod(te[i]), 2) +
          std::pow(std::stod(fn[i]) - std::stod(tn[i]), 2);
    ++n;
  }
  return n ? std::sqrt(se / static_cast<double>(n)) : NAN;
}

// The run folder's files, summary.json without its wall time (the one
// field that may differ between two runs of the same log).
std::map<std::string, std::string> run_files(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const std::string& f : kRunFiles) {
    std::string text = slurp(dir / f);
    if (f == "summary.json") {
      json j = json::parse(text);
      j.erase("elapsed_seconds");
      text = j.dump();
    }
    files[f] = text;
  }
  return files;
}

class Batch : public ::testing::Test {
 protected:
  Result run(const std::string& tool, const std::vector<std::string>& args) const {
    return scratch_.run(tool, args);
  }
  Result filter(const std::vector<std::string>& args) const { return run(kFilter, args); }

  // The bundled logs copied into `folder` of the work folder.
  void copy_data(const std::string& folder) const {
    fs::create_directories(work_ / folder);
    for (const auto& e : fs::directory_iterator(kData))
      if (e.path().extension() == ".csv")
        fs::copy_file(e.path(), work_ / folder / e.path().filename());
  }

  tsp::testing::Scratch scratch_{"tsp-batch-test"};
  const fs::path& work_ = scratch_.work();
};

// ------------------------------------------------------------------ failures

// One bad log among good ones: the others are written whole, the bad one is
// one line on stderr naming the file, the exit code is 1, and batch.csv has
// a row for each log in the order given.
TEST_F(Batch, OneBadLogIsOneLineAndStopsNothing) {
  const std::string a = circle_log(300, 0.5), c = circle_log(200, -0.3);
  spit(work_ / "a.csv", a);
  spit(work_ / "bad.csv", "t,pe,pn\n0,1,2\n0.1,x,3\n");
  spit(work_ / "c.csv", c);
  const Result r = filter({"a.csv", "bad.csv", "c.csv", "missing.csv", "-o", "out", "-j", "2"});
  EXPECT_EQ(r.code, 1) << r;

  // Two failures, one line each, each naming its file; nothing else on stderr.
  const std::vector<std::string> err = lines_of(r.err);
  ASSERT_EQ(err.size(), 2u) << r;
  std::set<std::string> failed(err.begin(), err.end());
  EXPECT_TRUE(failed.count(
      "tsp-filter: error: bad.csv:3:2: malformed number 'x' in column 'pe'; expected a decimal "
      "number"))
      << r;
  EXPECT_EQ(std::count_if(err.begin(), err.end(),
                          [](const std::string& l) {
                            return l.rfind("tsp-filter: error: missing.csv: ", 0) == 0;
                          }),
            1)
      << r;

  // The good logs' folders whole, the bad ones' not there at all.
  EXPECT_EQ(names_in(work_ / "out"), (std::set<std::string>{"a", "c", "batch.csv"}));
  EXPECT_EQ(names_in(work_ / "out/a"), kRunFiles);
  EXPECT_EQ(names_in(work_ / "out/c"), kRunFiles);
  EXPECT_EQ(data_rows(slurp(work_ / "out/a/track.csv")), 300u);
  EXPECT_EQ(data_rows(slurp(work_ / "out/c/track.csv")), 200u);

  const Csv table = parse_csv(slurp(work_ / "out/batch.csv"));
  ASSERT_EQ(table.rows.size(), 4u);
  EXPECT_EQ(table.column("log"),
            (std::vector<std::string>{"a.csv", "bad.csv", "c.csv", "missing.csv"}));
  EXPECT_EQ(table.column("output"),
            (std::vector<std::string>{"out/a", "out/bad", "out/c", "out/missing"}));
  EXPECT_EQ(table.column("status"), (std::vector<std::string>{"ok", "failed", "ok", "failed"}));
  EXPECT_EQ(table.column("rows"), (std::vector<std::string>{"300", "", "200", ""}));
  const auto error = table.column("error");
  EXPECT_EQ(error[0], "");
  EXPECT_EQ(error[1].rfind("bad.csv:3:2: malformed number 'x'", 0), 0u) << error[1];
  EXPECT_EQ(error[3].rfind("missing.csv: ", 0), 0u) << error[3];
  // The error against truth, recomputed from the files, to the table's 6 digits.
  const double rmse = filtered_rmse(a, slurp(work_ / "out/a/track.csv"));
  EXPECT_NEAR(std::stod(table.column("filtered_rmse")[0]), rmse, 1e-5 * rmse);

  // The terminal's table names every log with its status.
  for (const char* log : {"a.csv", "bad.csv", "c.csv", "missing.csv"})
    EXPECT_NE(r.out.find(log), std::string::npos) << r;
  EXPECT_NE(r.out.find("4 logs, 2 written, 2 failed"), std::string::npos) << r;
}

// Settings that no log can take fail every log as settings (exit 2).
TEST_F(Batch, SettingsThatFitNoLogExitTwo) {
  copy_data("logs");
  const Result r = filter({"logs", "-o", "out", "--fit-window", "3", "--baseline", "5"});
  EXPECT_EQ(r.code, 2) << r;
  EXPECT_EQ(lines_of(r.err).size(), 4u) << r;
  const Csv table = parse_csv(slurp(work_ / "out/batch.csv"));
  EXPECT_EQ(table.column("status"), std::vector<std::string>(4, "failed"));
}

// ------------------------------------------------------------------ determinism

// Every log's files are the same bytes run alone, in a batch on one thread
// and in a batch on two (summary.json but for its wall time).
TEST_F(Batch, OneThreadTwoThreadsAndAloneGiveTheSameBytes) {
  copy_data("logs");
  Result r = filter({"logs", "-o", "one", "-j", "1", "-q"});
  ASSERT_EQ(r.code, 0) << r;
  r = filter({"logs", "-o", "two", "-j", "2", "-q"});
  ASSERT_EQ(r.code, 0) << r;
  std::size_t compared = 0;
  for (const auto& e : fs::directory_iterator(work_ / "logs")) {
    const std::string stem = e.path().stem().string();
    SCOPED_TRACE(stem);
    r = filter({"logs/" + e.path().filename().string(), "-o", "alone/" + stem, "-q"});
    ASSERT_EQ(r.code, 0) << r;
    const auto alone = run_files(work_ / "alone" / stem);
    EXPECT_EQ(run_files(work_ / "one" / stem), alone);
    EXPECT_EQ(run_files(work_ / "two" / stem), alone);
    EXPECT_GT(alone.at("track.csv").size(), 1000u);
    ++compared;
  }
  EXPECT_EQ(compared, 4u);
  // The table itself does not depend on the threads either (but for the
  // output folders' names).
  Csv one = parse_csv(slurp(work_ / "one/batch.csv")),
      two = parse_csv(slurp(work_ / "two/batch.csv"));
  for (Csv* t : {&one, &two})
    for (auto& row : t->rows)
      row[t->col("output")] = fs::path(row[t->col("output")]).filename().string();
  EXPECT_EQ(one.header, two.header);
  EXPECT_EQ(one.rows, two.rows);
}

// ------------------------------------------------------------------ inputs

// A folder stands for its logs (.csv, .txt, .tum, .ulg, .bag, .db3) in name order;
// other files, hidden files and subfolders are not logs.
TEST_F(Batch, FolderArgumentTakesItsLogsInNameOrder) {
  fs::create_directories(work_ / "flights/sub");
  spit(work_ / "flights/b.csv", circle_log(150, 0.4));
  spit(work_ / "flights/a.CSV", circle_log(120, 0.4));
  // A TUM trajectory: t x y z qx qy qz qw.
  std::string tum;
  for (int i = 0; i < 130; ++i)
    tum += std::to_string(0.1 * i) + " " + std::to_string(20 * std::cos(0.04 * i)) + " " +
           std::to_string(20 * std::sin(0.04 * i)) + " 0 0 0 0 1\n";
  spit(work_ / "flights/c.txt", tum);
  spit(work_ / "flights/README.md", "not a log\n");
  spit(work_ / "flights/.hidden.csv", "t,pe,pn\n");
  spit(work_ / "flights/sub/d.csv", circle_log(100, 0.4));

  Result r = filter({"flights", "-o", "out", "--plan"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_EQ(r.out, "flights/a.CSV\tout/a\nflights/b.csv\tout/b\nflights/c.txt\tout/c\n");
  EXPECT_FALSE(fs::exists(work_ / "out")) << "--plan runs nothing";

  r = filter({"flights/", "-o", "out", "--json"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_EQ(names_in(work_ / "out"), (std::set<std::string>{"a", "b", "c", "batch.csv"}));
  const json j = json::parse(r.out);
  std::vector<std::size_t> rows;
  for (const json& l : j.at("logs"))
    rows.push_back(l.at("rows").get<std::size_t>());
  EXPECT_EQ(rows, (std::vector<std::size_t>{120, 150, 130}));

  // A folder with no logs is one failure, not silence.
  fs::create_directories(work_ / "empty");
  r = filter({"empty", "flights/b.csv", "-o", "out2"});
  EXPECT_EQ(r.code, 1) << r;
  EXPECT_EQ(
      r.err,
      "tsp-filter: error: empty: a folder without logs (.csv, .txt, .tum, .ulg, .bag, .db3)\n");
}

// --plan's lines are LOG<TAB>FOLDER: a path that would break them is refused.
TEST_F(Batch, PlanRefusesAPathWithATab) {
  spit(work_ / "a.csv", circle_log(100, 0.3));
  spit(work_ / "b\tc.csv", circle_log(100, 0.3));
  const Result r = filter({"a.csv", "b\tc.csv", "-o", "out", "--plan"});
  EXPECT_EQ(r.code, 1) << r;
  EXPECT_EQ(r.out, "a.csv\tout/a\n");
  EXPECT_EQ(r.err,
            "tsp-filter: error: b\tc.csv: a path with a tab or a line break cannot be a line of "
            "the plan\n");
}

// Two logs with the same stem: the second gets name-2, and it is said.
TEST_F(Batch, ClashingNamesAreNumberedInOrderAndSaid) {
  fs::create_directories(work_ / "x");
  fs::create_directories(work_ / "y");
  spit(work_ / "x/f.csv", circle_log(100, 0.3));
  spit(work_ / "y/f.csv", circle_log(110, 0.3));
  spit(work_ / "f-2.csv", circle_log(120, 0.3));
  const Result r = filter({"x/f.csv", "y/f.csv", "f-2.csv", "-o", "out"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_EQ(r.err,
            "tsp-filter: note: y/f.csv is written to out/f-2 ('f' is taken by an earlier input)\n"
            "tsp-filter: note: f-2.csv is written to out/f-2-2 ('f-2' is taken by an earlier "
            "input)\n");
  EXPECT_EQ(data_rows(slurp(work_ / "out/f/track.csv")), 100u);
  EXPECT_EQ(data_rows(slurp(work_ / "out/f-2/track.csv")), 110u);
  EXPECT_EQ(data_rows(slurp(work_ / "out/f-2-2/track.csv")), 120u);
}

// ------------------------------------------------------------------ output

// --json is one JSON document on stdout whose numbers are the files'.
TEST_F(Batch, JsonParsesAndMatchesTheOutputs) {
  copy_data("logs");
  spit(work_ / "logs/zz_bad.csv", "t,pe\n");
  const Result r = filter({"logs", "-o", "out", "--json", "-j", "2"});
  EXPECT_EQ(r.code, 1) << r;
  const json j = json::parse(r.out);  // throws, failing the test, if it is not JSON
  EXPECT_EQ(j.at("tool"), "tsp-filter");
  EXPECT_EQ(j.at("written"), 4);
  EXPECT_EQ(j.at("failed"), 1);
  ASSERT_EQ(j.at("logs").size(), 5u);
  for (const json& l : j.at("logs")) {
    const std::string log = l.at("log");
    SCOPED_TRACE(log);
    if (log == "logs/zz_bad.csv") {
      EXPECT_EQ(l.at("status"), "failed");
      EXPECT_EQ(l.at("error").get<std::string>().rfind("logs/zz_bad.csv:", 0), 0u) << l;
      continue;
    }
    EXPECT_EQ(l.at("status"), "ok");
    const fs::path out = work_ / l.at("output").get<std::string>();
    const std::string log_text = slurp(work_ / log), track = slurp(out / "track.csv");
    EXPECT_EQ(l.at("rows").get<std::size_t>(), data_rows(log_text));
    EXPECT_EQ(l.at("rows").get<std::size_t>(), data_rows(track));
    const double rmse = filtered_rmse(log_text, track);
    EXPECT_NEAR(l.at("filtered_rmse").get<double>(), rmse, 1e-6 * rmse);
    std::size_t updated = 0;
    for (const std::string& s : parse_csv(track).column("status"))
      updated += s == "updated";
    EXPECT_EQ(l.at("updated").get<std::size_t>(), updated);
  }

  // A single log's --json: the same document with one entry, the run's own layout.
  const Result one = filter({"logs/circle_10hz.csv", "-o", "single", "--json"});
  ASSERT_EQ(one.code, 0) << one;
  const json s = json::parse(one.out);
  ASSERT_EQ(s.at("logs").size(), 1u);
  EXPECT_EQ(s.at("logs")[0].at("rows"), data_rows(slurp(work_ / "logs/circle_10hz.csv")));
  EXPECT_EQ(names_in(work_ / "single"), kRunFiles);
}

// --quiet: nothing at all on a batch that succeeds; without it, the table
// on stdout and nothing on stderr when piped (no progress bar).
TEST_F(Batch, QuietPrintsNothingAndAPipeGetsNoBar) {
  copy_data("logs");
  Result r = filter({"logs", "-o", "out", "-q"});
  EXPECT_EQ(r.code, 0) << r;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(names_in(work_ / "out").size(), 5u);
  r = filter({"logs", "-o", "out2"});
  EXPECT_EQ(r.code, 0) << r;
  EXPECT_EQ(r.err, "") << "no bar on a pipe";
  EXPECT_NE(r.out.find("4 logs, 4 written, 0 failed"), std::string::npos) << r;
}

// On a terminal (script(1) gives it one) the bar is drawn on stderr and
// cleared at the end.
TEST_F(Batch, ATerminalGetsTheBar) {
  if (std::system("command -v script >/dev/null 2>&1") != 0) GTEST_SKIP() << "no script(1)";
  copy_data("logs");
  const std::string cmd = shell_quote(kFilter) + " logs -o out -j 2 >/dev/null";
  const Result r = scratch_.shell("script -qec " + shell_quote(cmd) + " /dev/null");
  EXPECT_EQ(r.code, 0) << r;
  EXPECT_NE(r.out.find("tsp-filter [##############################] 4/4"), std::string::npos) << r;
  EXPECT_NE(r.out.find("0/4"), std::string::npos) << r;
}

// One log keeps today's layout: the files straight into -o, no batch.csv.
TEST_F(Batch, SingleLogKeepsItsLayout) {
  spit(work_ / "a.csv", circle_log(200, 0.5));
  const Result r = filter({"a.csv", "-o", "out"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_EQ(names_in(work_ / "out"), kRunFiles);
  EXPECT_EQ(r.out.rfind("tsp-filter: a.csv: 200 rows over 19.9 s", 0), 0u) << r;
  EXPECT_EQ(r.err, "");
}

// ------------------------------------------------------------------ tsp-report

// tsp-report over a batch's folder: one row per run in summary.csv; a run
// that cannot be read is one line, left out, exit 1.
TEST_F(Batch, ReportOverABatchFolder) {
  copy_data("logs");
  Result r = filter({"logs", "-o", "runs", "-q"});
  ASSERT_EQ(r.code, 0) << r;
  r = run(kReport, {"runs", "-o", "rep", "--no-plots", "-j", "2"});
  ASSERT_EQ(r.code, 0) << r;
  // The console's comparison: one line per run, with its matched rows.
  EXPECT_NE(r.out.find("tsp-report: 4 runs\n  run "), std::string::npos) << r;
  EXPECT_NE(r.out.find("\n  circle_10hz                 900 "), std::string::npos) << r;
  Csv summary = parse_csv(slurp(work_ / "rep/summary.csv"));
  EXPECT_EQ(summary.column("run"),
            (std::vector<std::string>{"circle_10hz", "eight_bernoulli_30hz", "eight_gerono_20hz",
                                      "straight_turn_straight_20hz"}));
  // Its filtered RMSE per run is the one recomputed here from the files.
  const auto rmse = summary.column("filtered_rmse");
  for (std::size_t k = 0; k < summary.rows.size(); ++k) {
    const std::string name = summary.column("run")[k];
    const double mine = filtered_rmse(slurp(work_ / "logs" / (name + ".csv")),
                                      slurp(work_ / "runs" / name / "track.csv"));
    EXPECT_NEAR(std::stod(rmse[k]), mine, 1e-5 * mine) << name;  // summary.csv's 6 digits
  }

  fs::create_directories(work_ / "runs/broken");
  spit(work_ / "runs/broken/summary.json", R"({"tool": "tsp-filter", "input": "gone.csv"})");
  r = run(kReport, {"runs", "-o", "rep2", "--no-plots", "--json"});
  EXPECT_EQ(r.code, 1) << r;
  EXPECT_EQ(r.err,
            "tsp-report: error: runs/broken: not a tsp-filter output folder (no track.csv)\n");
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("runs").size(), 4u);
  EXPECT_EQ(j.at("failed"),
            json::array({"runs/broken: not a tsp-filter output folder (no track.csv)"}));
  summary = parse_csv(slurp(work_ / "rep2/summary.csv"));
  EXPECT_EQ(summary.rows.size(), 4u);
}

}  // namespace
