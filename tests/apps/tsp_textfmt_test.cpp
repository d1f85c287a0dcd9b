// The text formats through the built tools: a tab-separated log in
// nanoseconds through tsp-filter (--time-scale, the window, the refusal)
// and tsp-report, which reads it again from config.toml; EuRoC ground truth
// and a nanosecond CSV as tsp-report's --truth against a TUM run whose
// error is known (truth + 0.3 m east, -0.4 m north: 0.5 m); and the real
// EuRoC pair of ../shared/data/real (skipped when absent).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "../support/csv_table.hpp"
#include "../support/test_paths.hpp"
#include "../support/tool_runner.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kBin = TSP_BINARY_DIR;
const std::string kReport = kBin + "/apps/tsp-report/tsp-report";
const std::string kFilter = kBin + "/apps/tsp-filter/tsp-filter";

using tsp::testing::parse_csv;
using tsp::testing::Scratch;
using tsp::testing::slurp;
using tsp::testing::spit;

constexpr std::int64_t kEpochNs = 1403715524907143168;
constexpr double kEpochS = 1403715524.907143168;

// A circle of 10 m at 0.2 rad/s, the position at t seconds after the epoch.
double east(double t) {
  return 10 * std::cos(0.2 * t);
}
double north(double t) {
  return 10 * std::sin(0.2 * t);
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// 200 rows at 20 Hz, tab separated, times in nanoseconds.
std::string tab_ns_log() {
  std::string s = "t\tpe\tpn\n";
  for (int k = 0; k < 200; ++k) {
    const double t = 0.05 * k;
    s += std::to_string(kEpochNs + k * 50000000LL) + "\t" + fixed(east(t), 6) + "\t" +
         fixed(north(t), 6) + "\n";
  }
  return s;
}

TEST(TextFormatsTools, ATabLogInNanosecondsRunsAndIsReadAgainByTheReport) {
  Scratch s("tsp-textfmt");
  spit(s.work() / "log.tsv", tab_ns_log());
  // Auto refuses it, and leaves no folder.
  const auto refused = s.run(kFilter, {"log.tsv", "-o", "run"});
  EXPECT_EQ(refused.code, 1) << refused;
  EXPECT_EQ(refused.err,
            "tsp-filter: error: log.tsv:2:1: times look like nanoseconds (1.4e18, median step "
            "5e7); say --time-scale ns (or s to read them as seconds)\n");
  EXPECT_FALSE(fs::exists(s.work() / "run"));

  const auto ran = s.run(kFilter, {"log.tsv", "-o", "run", "--time-scale", "ns"});
  ASSERT_EQ(ran.code, 0) << ran;
  EXPECT_NE(ran.out.find("fields separated by tab"), std::string::npos) << ran;
  // The same notes in summary.json, for scripts.
  const std::string summary_json = slurp(s.work() / "run/summary.json");
  EXPECT_NE(summary_json.find("\"reading\": ["), std::string::npos) << summary_json;
  EXPECT_NE(summary_json.find("fields separated by tab"), std::string::npos) << summary_json;
  EXPECT_NE(summary_json.find("times read as nanoseconds"), std::string::npos) << summary_json;
  EXPECT_NE(slurp(s.work() / "run/config.toml").find("time-scale=\"ns\""), std::string::npos);
  const auto track = parse_csv(slurp(s.work() / "run/track.csv"));
  ASSERT_EQ(track.rows.size(), 200u);
  EXPECT_NEAR(track.num(0, "t"), kEpochS, 1e-6);
  EXPECT_NEAR(track.num(199, "t") - track.num(0, "t"), 199 * 0.05, 2e-6);

  // The report reads the log again with the run's time scale: all 200.
  const auto report = s.run(kReport, {"run", "-o", "rep", "--no-plots", "--truth", "log.tsv",
                                      "--truth-time-scale", "ns"});
  ASSERT_EQ(report.code, 0) << report;
  const auto summary = parse_csv(slurp(s.work() / "rep/summary.csv"));
  EXPECT_EQ(summary.num(0, "rows"), 200);
  EXPECT_NEAR(summary.num(0, "raw_rmse"), 0.0, 1e-5);  // the log is its own truth
}

TEST(TextFormatsTools, TheWindowKeepsItsRowsAndAnEmptyOneNamesTheSpan) {
  Scratch s("tsp-textfmt");
  spit(s.work() / "log.tsv", tab_ns_log());
  // Between samples, so no boundary is a rounding question: k = 41..80.
  const auto ran =
      s.run(kFilter, {"log.tsv", "-o", "run", "--time-scale", "ns", "--t-start",
                      fixed(kEpochS + 2.025, 6), "--t-end", fixed(kEpochS + 4.025, 6)});
  ASSERT_EQ(ran.code, 0) << ran;
  const auto track = parse_csv(slurp(s.work() / "run/track.csv"));
  ASSERT_EQ(track.rows.size(), 40u);
  EXPECT_NEAR(track.num(0, "t"), kEpochS + 41 * 0.05, 1e-6);
  EXPECT_NE(slurp(s.work() / "run/config.toml").find("t-start="), std::string::npos);

  const auto empty = s.run(
      kFilter, {"log.tsv", "-o", "run2", "--time-scale", "ns", "--t-start", "0", "--t-end", "1"});
  EXPECT_EQ(empty.code, 1) << empty;
  EXPECT_EQ(empty.err.rfind("tsp-filter: error: log.tsv: no rows in the time window [0, 1] s "
                            "(--t-start, --t-end); the log spans [1403715524.907143",
                            0),
            0u)
      << empty;
  EXPECT_FALSE(fs::exists(s.work() / "run2"));
  const auto unknown = s.run(kFilter, {"log.tsv", "-o", "run3", "--delimiter", "pipe"});
  EXPECT_EQ(unknown.code, 2) << unknown;
  EXPECT_NE(unknown.err.find("--delimiter"), std::string::npos) << unknown;
}

// A TUM estimate at 20 Hz over 0.5..9.5 s: the truth + (0.3, -0.4) m.
std::string tum_estimate() {
  std::string s = "# t x y z qx qy qz qw\n";
  for (int k = 10; k <= 190; ++k) {
    const double t = 0.05 * k;
    s += fixed(kEpochS + t, 9) + " " + fixed(east(t) + 0.3, 9) + " " + fixed(north(t) - 0.4, 9) +
         " 1 0 0 0 1\n";
  }
  return s;
}

TEST(TextFormatsTools, EurocAndNanosecondCsvAreTruthForATumRun) {
  Scratch s("tsp-textfmt");
  spit(s.work() / "est.txt", tum_estimate());
  // EuRoC truth at 200 Hz over 0..10 s, and the same as a CSV in ns.
  std::string euroc = "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w []\n";
  std::string csv = "t,pe,pn\n";
  for (int k = 0; k <= 2000; ++k) {
    const double t = 0.005 * k;
    const std::string ns = std::to_string(kEpochNs + k * 5000000LL);
    euroc += ns + "," + fixed(east(t), 9) + "," + fixed(north(t), 9) + ",1,1\n";
    csv += ns + "," + fixed(east(t), 9) + "," + fixed(north(t), 9) + "\n";
  }
  spit(s.work() / "gt.csv", euroc);
  spit(s.work() / "gt_ns.csv", csv);
  const auto ran = s.run(kFilter, {"est.txt", "-o", "run"});
  ASSERT_EQ(ran.code, 0) << ran;

  const auto scored = [&](const std::vector<std::string>& truth_args) {
    std::vector<std::string> args = {"run", "-o", "rep", "--no-plots"};
    args.insert(args.end(), truth_args.begin(), truth_args.end());
    fs::remove_all(s.work() / "rep");
    const auto r = s.run(kReport, args);
    EXPECT_EQ(r.code, 0) << r;
    return parse_csv(slurp(s.work() / "rep/summary.csv"));
  };
  for (const auto& args :
       {std::vector<std::string>{"--truth", "gt.csv"},
        std::vector<std::string>{"--truth", "gt.csv", "--truth-format", "euroc"},
        std::vector<std::string>{"--truth", "gt_ns.csv", "--truth-time-scale", "ns"}}) {
    const auto summary = scored(args);
    ASSERT_EQ(summary.rows.size(), 1u) << args[1];
    EXPECT_EQ(summary.num(0, "matched"), 181) << args[1];
    EXPECT_NEAR(summary.num(0, "raw_rmse"), 0.5, 1e-4) << args[1];
  }
  // The nanosecond CSV without its scale: refused, naming the truth file and
  // the flag that says the truth's unit (the one the loop above gives).
  const auto refused = s.run(kReport, {"run", "-o", "rep2", "--no-plots", "--truth", "gt_ns.csv"});
  EXPECT_EQ(refused.code, 1) << refused;
  EXPECT_EQ(refused.err,
            "tsp-report: error: gt_ns.csv:2:1: times look like nanoseconds (1.4e18, median step "
            "5e6); say --truth-time-scale ns (or s to read them as seconds)\n");
}

TEST(TextFormatsTools, TheRealEurocTruthScoresTheRealTumEstimate) {
  const std::string dir = std::string(TSP_REAL_DATA_DIR) + "/euroc";
  if (!fs::exists(dir + "/V102_groundtruth.csv")) GTEST_SKIP() << dir << " absent";
  Scratch s("tsp-textfmt");
  // evo's estimate repeats one time (line 433): keep the first of each.
  std::string kept, last_t;
  for (const std::string& line : tsp::testing::lines_of(slurp(dir + "/V102_estimate_tum.txt"))) {
    const std::string t = line.substr(0, line.find(' '));
    if (t == last_t) continue;
    last_t = t;
    kept += line + "\n";
  }
  spit(s.work() / "est.txt", kept);
  const auto ran = s.run(kFilter, {"est.txt", "-o", "run"});
  ASSERT_EQ(ran.code, 0) << ran;
  const auto report =
      s.run(kReport, {"run", "-o", "rep", "--no-plots", "--truth", dir + "/V102_groundtruth.csv"});
  ASSERT_EQ(report.code, 0) << report;
  const auto summary = parse_csv(slurp(s.work() / "rep/summary.csv"));
  // 803 poses, all but those outside the truth's span matched.
  EXPECT_EQ(summary.num(0, "rows"), 803);
  EXPECT_GT(summary.num(0, "matched"), 780);
  EXPECT_TRUE(std::isfinite(summary.num(0, "raw_rmse")));
}

}  // namespace
