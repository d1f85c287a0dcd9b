// tsp-tune end to end: the built tool on logs made by tsp-simulate, its
// config read back by tsp-filter, its table and its errors, checked with
// code of this file's own.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../support/csv_table.hpp"
#include "../support/test_paths.hpp"
#include "../support/tool_runner.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kTune = std::string(TSP_BINARY_DIR) + "/apps/tsp-tune/tsp-tune";
const std::string kFilter = std::string(TSP_BINARY_DIR) + "/apps/tsp-filter/tsp-filter";
const std::string kSimulate = std::string(TSP_BINARY_DIR) + "/apps/tsp-simulate/tsp-simulate";

using tsp::testing::lines_of;
using tsp::testing::slurp;
using tsp::testing::split;

// key=value lines of a TOML file written by FilterOptions::to_config.
std::map<std::string, std::string> toml_values(const std::string& text) {
  std::map<std::string, std::string> kv;
  for (const std::string& line : lines_of(text)) {
    if (line.empty() || line[0] == '#') continue;
    const std::size_t eq = line.find('=');
    if (eq != std::string::npos) kv[line.substr(0, eq)] = line.substr(eq + 1);
  }
  return kv;
}

using Result = tsp::testing::ToolResult;

class TspTune : public ::testing::Test {
 protected:
  // A shell command line, run in the test's own folder.
  Result run(const std::string& command) const { return scratch_.shell(command); }
  void simulate(const std::string& name, const std::string& args) const {
    const Result r = run(kSimulate + " " + args + " -o " + name);
    ASSERT_EQ(r.code, 0) << r.err;
  }
  std::vector<std::string> files() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_))
      names.push_back(e.path().filename());
    std::sort(names.begin(), names.end());
    return names;
  }
  tsp::testing::Scratch scratch_{"tsp-tune-test"};
  const fs::path& dir_ = scratch_.work();
};

TEST_F(TspTune, WritesAConfigThatTspFilterReadsAndATable) {
  simulate("eight.csv", "--shape gerono --duration 60 --sigma 0.5 --seed 4");
  const Result r = run(kTune + " eight.csv -o tuned.toml --table table.csv --sigma 1");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("tsp-tune: grid"), std::string::npos) << "progress on stderr";
  EXPECT_NE(r.out.find("held-out objective: starting config"), std::string::npos) << r.out;

  const std::string config = slurp(dir_ / "tuned.toml");
  EXPECT_EQ(config.rfind("# tsp-tune settings, tuned on eight.csv (1200 rows)", 0), 0u) << config;
  EXPECT_NE(config.find("# objective: likelihood"), std::string::npos);
  EXPECT_NE(config.find("held-out score (2-fold time blocks of one log)"), std::string::npos);
  const auto kv = toml_values(config);
  // The start said sigma 1 m (R = 1); the data have 0.5 m (R = 0.25). On a
  // figure of eight the circle model does not match everywhere: 20%.
  EXPECT_NEAR(std::stod(kv.at("r-ee")), 0.25, 0.05);
  EXPECT_NEAR(std::stod(kv.at("r-nn")), 0.25, 0.05);
  EXPECT_EQ(kv.at("fit-source"), "\"measurements\"");

  // The table: a start row and the candidates, one chosen, its values in the config.
  const std::vector<std::string> table = lines_of(slurp(dir_ / "table.csv"));
  ASSERT_GE(table.size(), 3u);
  EXPECT_EQ(table[0],
            "stage,window,baseline,window_samples,baseline_samples,observation_window,q_ee,q_en,"
            "q_nn,r_ee,r_en,r_nn,p0_ee,p0_nn,train,held_out,iterations,seconds,starts,start_won,"
            "at_bound,chosen,failed");
  EXPECT_EQ(split(table[1])[0], "start");
  int chosen = 0;
  double best = INFINITY, chosen_held_out = NAN;
  for (std::size_t i = 2; i < table.size(); ++i) {
    const std::vector<std::string> c = split(table[i]);
    ASSERT_EQ(c.size(), 23u) << table[i];  // the last, failed, empty
    best = std::min(best, std::stod(c[15]));
    EXPECT_EQ(c[18], "3") << "three starts";
    if (c[21] == "1") {
      ++chosen;
      chosen_held_out = std::stod(c[15]);
      EXPECT_EQ("\"" + c[1] + "\"", kv.at("fit-window"));
      EXPECT_NEAR(std::stod(c[9]), std::stod(kv.at("r-ee")), 1e-6);
    }
  }
  EXPECT_EQ(chosen, 1);
  EXPECT_EQ(chosen_held_out, best);
  EXPECT_LT(chosen_held_out, std::stod(split(table[1])[15])) << "better than the start";

  const Result f = run(kFilter + " eight.csv -o out --config tuned.toml -q");
  EXPECT_EQ(f.code, 0) << f.err;
  EXPECT_TRUE(fs::exists(dir_ / "out" / "track.csv"));
}

TEST_F(TspTune, TunesSeveralLogsAgainstTruthQuietly) {
  simulate("a.csv", "--shape gerono --duration 30 --seed 1");
  simulate("b.csv", "--shape circle --duration 30 --seed 2");
  const Result r =
      run(kTune + " a.csv b.csv -o sub/tuned.toml --objective truth-rmse -q --no-refine");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "");
  const std::string config = slurp(dir_ / "sub" / "tuned.toml");
  EXPECT_NE(config.find("leave-one-log-out over 2 logs"), std::string::npos) << config;
  EXPECT_NE(config.find("# objective: truth-rmse"), std::string::npos);
  EXPECT_EQ(run(kFilter + " b.csv -o out --config sub/tuned.toml -q").code, 0);

  // A folder stands for its logs: the same two, the same tune, the same
  // settings (the header names the logs by path, so only the settings are compared).
  fs::create_directory(dir_ / "flights");
  fs::copy_file(dir_ / "a.csv", dir_ / "flights" / "a.csv");
  fs::copy_file(dir_ / "b.csv", dir_ / "flights" / "b.csv");
  std::ofstream(dir_ / "flights" / "notes.md") << "not a log\n";
  const Result f = run(kTune + " flights -o folder.toml --objective truth-rmse -q --no-refine");
  ASSERT_EQ(f.code, 0) << f.err;
  EXPECT_EQ(toml_values(slurp(dir_ / "folder.toml")), toml_values(config));
  // --json: the same result for scripts, on stdout alone.
  const Result js = run(kTune + " a.csv b.csv -o j.toml --objective truth-rmse --no-refine --json");
  ASSERT_EQ(js.code, 0) << js.err;
  const nlohmann::json j = nlohmann::json::parse(js.out);
  const auto kv = toml_values(slurp(dir_ / "j.toml"));
  EXPECT_EQ(j.at("logs").size(), 2u);
  EXPECT_EQ(j.at("logs")[0].at("rows").get<int>(), 600);
  EXPECT_EQ(j.at("objective"), "truth-rmse");
  EXPECT_NEAR(j.at("Q")[0][0].get<double>(), std::stod(kv.at("q-ee")), 1e-12);
  // Appended, not an operator+ chain: g++ 12 warns falsely (-Wrestrict) on that.
  std::string quoted_window = "\"";
  quoted_window.append(j.at("fit_window").get<std::string>()).append("\"");
  EXPECT_EQ(quoted_window, kv.at("fit-window"));
  EXPECT_EQ(j.at("config"), "j.toml");
  EXPECT_LE(j.at("held_out").at("chosen").get<double>(),
            j.at("held_out").at("start").get<double>());
  fs::create_directory(dir_ / "empty");
  const Result e = run(kTune + " empty -o e.toml -q");
  EXPECT_EQ(e.code, 1);
  EXPECT_NE(e.err.find("empty: a folder without logs"), std::string::npos) << e.err;

  const Result p =
      run(kTune + " a.csv b.csv -o predict.toml --objective prediction --horizon 2 -q --no-refine");
  ASSERT_EQ(p.code, 0) << p.err;
  EXPECT_NE(slurp(dir_ / "predict.toml")
                .find("# objective: prediction (RMSE of the predicted "
                      "position 2 s ahead"),
            std::string::npos);
  EXPECT_EQ(run(kFilter + " a.csv -o out2 --config predict.toml -q").code, 0);
}

// --model cv on a simulated constant-velocity flight (a straight-turn-
// straight with no turn) of known noise: R within 10%, one candidate, a
// config for the same model.
TEST_F(TspTune, ModelCvRecoversTheNoiseOfAConstantVelocityLog) {
  simulate("line.csv",
           "--shape straight-turn-straight --turn-deg 0 --leg 400 --speed 6 --rate 20 "
           "--duration 60 --sigma 0.4 --seed 9");
  const Result r = run(kTune + " line.csv -o tuned.toml --table table.csv --model cv --sigma 1");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("chosen: model cv; q-accel = "), std::string::npos) << r.out;
  const std::string config = slurp(dir_ / "tuned.toml");
  EXPECT_NE(config.find("# model cv: its noise tuned, one candidate"), std::string::npos) << config;
  const auto kv = toml_values(config);
  EXPECT_EQ(kv.at("model"), "\"cv\"");
  EXPECT_NEAR(std::stod(kv.at("r-ee")), 0.16, 0.016);
  EXPECT_NEAR(std::stod(kv.at("r-nn")), 0.16, 0.016);
  EXPECT_EQ(kv.count("q-turn"), 0u) << "cv has no turn rate";
  const std::vector<std::string> table = lines_of(slurp(dir_ / "table.csv"));
  ASSERT_EQ(table.size(), 3u);
  EXPECT_EQ(table[0],
            "stage,window,baseline,window_samples,baseline_samples,observation_window,q_accel,"
            "q_turn,r_ee,r_en,r_nn,p0_ee,p0_nn,train,held_out,iterations,seconds,starts,start_won,"
            "at_bound,chosen,failed");
  EXPECT_EQ(split(table[2])[0], "tuned");
  EXPECT_NEAR(std::stod(split(table[2])[6]), std::stod(kv.at("q-accel")), 1e-6);

  const Result f = run(kFilter + " line.csv -o out --config tuned.toml -q");
  ASSERT_EQ(f.code, 0) << f.err;
  EXPECT_NE(slurp(dir_ / "out" / "track.csv").find(",cv,"), std::string::npos);
}

// The bounds are printed, a parameter the logs cannot identify is named on
// stderr even with -q, and both are in the config's header; --tune-p0 writes P0.
TEST_F(TspTune, SaysWhatBoundsItKeptAndWhatTheLogsCannotIdentify) {
  simulate("eight.csv", "--duration 60 --seed 4");
  // By default R is the log's estimate, kept, and said so: no bound on it.
  Result r = run(kTune + " eight.csv -o tuned.toml --windows 2 --baselines 0.5 --no-refine");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("  R: the logs' noise estimate ["), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("lower bound: r_ee"), std::string::npos) << r.out;
  EXPECT_NE(slurp(dir_ / "tuned.toml").find("# R: the logs' noise estimate, kept"),
            std::string::npos);
  r = run(kTune +
          " eight.csv -o tuned.toml --tune-p0 --tune-r --windows 2 --baselines 0.5 --no-refine");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("  lower bound: r_ee >= "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  lower bound: q_ee >= "), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("tsp-tune: warning: p0_ee is not identifiable from these logs"),
            std::string::npos)
      << r.err;
  const std::string config = slurp(dir_ / "tuned.toml");
  EXPECT_NE(config.find("# warning: p0_ee is not identifiable"), std::string::npos) << config;
  EXPECT_NE(config.find("# lower bound: r_ee >= "), std::string::npos) << config;
  const auto kv = toml_values(config);
  EXPECT_GT(std::stod(kv.at("p0-ee")), 0.0);
  r = run(kTune +
          " eight.csv -o tuned.toml --tune-p0 --tune-r --windows 2 --baselines 0.5 --no-refine -q");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("warning: p0_ee"), std::string::npos) << r.err;
}

TEST_F(TspTune, ErrorsSayWhatAndWriteNothing) {
  simulate("eight.csv", "--shape gerono --duration 30");
  simulate("short.csv", "--shape gerono --duration 4");
  {
    std::ofstream no_truth(dir_ / "no_truth.csv");
    no_truth << "t,pe,pn\n";
    for (int k = 0; k < 600; ++k)
      no_truth << k * 0.05 << "," << k * 0.2 << ",0\n";
  }
  const std::vector<std::string> before = files();
  struct Case {
    std::string args;
    int code;
    std::string says;
  };
  const std::vector<Case> cases = {
      {"short.csv -o t.toml --table t.csv", 1, "too short for fit-window"},
      {"no_truth.csv -o t.toml --objective truth-rmse", 2, "needs truth columns"},
      {"no_truth.csv -o t.toml --table t.csv --tune-r", 1,
       "solver failed: every candidate failed; the first: the likelihood has no maximum"},
      {"eight.csv -o t.toml --folds 1", 2, "--folds must be >= 2"},
      {"eight.csv -o t.toml --objective best", 2, "--objective"},
      {"no_truth.csv -o t.toml --objective prediction", 2, "needs truth columns"},
      {"eight.csv -o t.toml --objective prediction --horizon 0", 2, "--horizon"},
      {"eight.csv -o eight.csv", 1, "replace the input"},
      {"eight.csv -o t.toml --table t.toml", 1, "given for two outputs"},
      {"missing.csv -o t.toml", 1, "missing.csv"},
      {"missing.csv -o new/t.toml --table other/t.csv", 1, "missing.csv"},  // folders removed
      {"eight.csv -o new/t.toml --q-ee -1", 2, "q_ee"},
  };
  for (const Case& c : cases) {
    const Result r = run(kTune + " " + c.args + " -q");
    EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("tsp-tune: error: ", 0), 0u) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.args << "\n" << r.err;
    EXPECT_EQ(files(), before) << c.args;
  }
  // Without --tune-r the noiseless log's R is the estimate's floor: the tune
  // completes and says the positions look noiseless.
  const Result r = run(kTune + " no_truth.csv -o t.toml -q");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("tsp-tune: warning: the positions look noiseless"), std::string::npos)
      << r.err;
}

}  // namespace
