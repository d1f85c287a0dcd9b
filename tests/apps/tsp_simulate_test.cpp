// tsp-simulate end to end: the built tool run in a folder of its own, its
// exit codes, messages and files (the log, the video, its calibration and
// pose log) checked with code of this file's own.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "../support/test_paths.hpp"
#include "../support/tool_runner.hpp"

namespace fs = std::filesystem;

namespace {

using tsp::testing::slurp;

const std::string kTool = std::string(TSP_BINARY_DIR) + "/apps/tsp-simulate/tsp-simulate";

class Tool : public ::testing::Test {
 protected:
  void SetUp() override {
    std::random_device rd;
    dir_ = fs::temp_directory_path() /
           ("tsp-simulate-test-" + std::to_string(::getpid()) + "-" + std::to_string(rd()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs the tool in `cwd` with `args` (shell words); returns its exit status.
  int run(const std::string& args, const fs::path& cwd, std::string* err = nullptr) {
    const fs::path err_file = dir_ / "stderr.txt";
    const std::string cmd =
        "cd '" + cwd.string() + "' && '" + kTool + "' " + args + " 2> '" + err_file.string() + "'";
    const int status = std::system(cmd.c_str());
    if (err) *err = slurp(err_file);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  fs::path dir_;
};

TEST_F(Tool, SameSeedSameBytes) {
  const fs::path a = dir_ / "a", b = dir_ / "b";
  fs::create_directories(a);
  fs::create_directories(b);
  const std::string args =
      "--shape bernoulli --dropout 0.05 --jitter 0.003 --outliers 0.01 "
      "--burst-rate 0.1 --seed 42 -o out.csv";
  std::string err;
  ASSERT_EQ(run(args, a, &err), 0) << err;
  EXPECT_EQ(err.rfind("wrote out.csv: 1200 samples, ", 0), 0u) << err;
  EXPECT_NE(err.find(" outliers, 60.0 s\n"), std::string::npos) << err;
  ASSERT_EQ(run(args, b, &err), 0) << err;
  const std::string first = slurp(a / "out.csv");
  ASSERT_FALSE(first.empty());
  EXPECT_EQ(first, slurp(b / "out.csv"));
  ASSERT_EQ(run(args + " --quiet", b, &err), 0) << err;
  EXPECT_EQ(err, "");
  ASSERT_EQ(run("--seed 43 -o out.csv", b), 0);
  EXPECT_NE(first.substr(first.find('\n')), slurp(b / "out.csv").substr(first.find('\n')));
}

TEST_F(Tool, BadUsageExitsNonZeroWithOneLineAndNoFile) {
  struct Case {
    std::string args;
    int code;
  };
  const std::vector<Case> cases = {
      {"--rate -3 -o out.csv", 2},
      {"--rate abc -o out.csv", 2},
      {"--bogus -o out.csv", 2},
      {"--shape square -o out.csv", 2},
      {"--seed -1 -o out.csv", 2},
      {"--dropout 1.5 -o out.csv", 2},
      {"--duration 1e9 -o out.csv", 2},
      {"", 2},  // no -o
      {"--config missing.toml -o out.csv", 2},
      {"-o no-such-folder/out.csv", 1},
      {"--video out.avi --codec h264 -o out.csv", 2},
      {"--video out.avi --calib-out ./out.csv -o out.csv", 1},  // two outputs, one file
      {"--truth-boxes -o out.csv", 2},                          // boxes of no video
      {"--background clutter -o out.csv", 2},
      {"--video out.avi --background trees -o out.csv", 2},
      {"--video out.avi --camera-motion sweep -o out.csv", 2},
  };
  for (const Case& c : cases) {
    std::string err;
    EXPECT_EQ(run(c.args, dir_, &err), c.code) << c.args;
    EXPECT_EQ(err.rfind("tsp-simulate: error: ", 0), 0u) << c.args << ": " << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << c.args << ": " << err;
    EXPECT_FALSE(fs::exists(dir_ / "out.csv")) << c.args;
  }
  std::string err;
  run("--rate -3 -o out.csv", dir_, &err);
  EXPECT_EQ(err, "tsp-simulate: error: --rate must be > 0, got -3\n");
  // Nothing left behind in the folder either (no temporaries).
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir_))
    files += e.path().filename() != "stderr.txt";
  EXPECT_EQ(files, 0u);
}

TEST_F(Tool, AFailedRunLeavesAnExistingFileAlone) {
  { std::ofstream(dir_ / "out.csv") << "keep\n"; }
  EXPECT_EQ(run("--rate -3 -o out.csv", dir_), 2);
  EXPECT_EQ(slurp(dir_ / "out.csv"), "keep\n");
}

TEST_F(Tool, ConfigFileSetsOptionsAndIsNeverReplaced) {
  { std::ofstream(dir_ / "sim.toml") << "shape = \"circle\"\nrate = 10\nduration = 5\nseed = 3\n"; }
  ASSERT_EQ(run("--config sim.toml --sigma 0.25 -q -o out.csv", dir_), 0);
  const std::string csv = slurp(dir_ / "out.csv");
  EXPECT_NE(csv.find("# shape=circle "), std::string::npos) << csv.substr(0, 300);
  EXPECT_NE(csv.find(" rate=10 duration=5 sigma=0.25 "), std::string::npos);
  EXPECT_NE(csv.find(" seed=3\n"), std::string::npos);

  std::string err;
  EXPECT_EQ(run("--config sim.toml -o sim.toml", dir_, &err), 1) << err;
  EXPECT_EQ(slurp(dir_ / "sim.toml").rfind("shape = ", 0), 0u);

  { std::ofstream(dir_ / "typo.toml") << "burst_rate = 0.5\n"; }  // the key is burst-rate
  EXPECT_EQ(run("--config typo.toml -o out2.csv", dir_, &err), 2);
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_FALSE(fs::exists(dir_ / "out2.csv"));
}

// The names of the files in `dir`, sorted.
std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// The CSV, the video, its calibration and pose log are one set, even in
// three folders: the CSV failing at the very end (a folder in its way, which
// only its rename finds) leaves the files of the previous run as they were.
TEST_F(Tool, ACsvThatCannotBeWrittenLeavesNoVideoCalibrationOrPoseLog) {
  for (const char* sub : {"logs", "videos", "calib"})
    fs::create_directories(dir_ / sub);
  const std::string video =
      "--rate 10 --video-size 160x120 --camera-motion line --video videos/v.avi "
      "--calib-out calib/v.yaml";
  std::string err;
  ASSERT_EQ(run("--duration 2 -q -o logs/x.csv " + video, dir_, &err), 0) << err;
  const std::string avi = slurp(dir_ / "videos/v.avi"), yaml = slurp(dir_ / "calib/v.yaml"),
                    pose = slurp(dir_ / "videos/v.pose.csv");
  ASSERT_FALSE(avi.empty());
  ASSERT_FALSE(pose.empty());

  fs::create_directories(dir_ / "logs/y.csv/in-the-way");
  EXPECT_EQ(run("--duration 3 -q -o logs/y.csv " + video + " --focal 500", dir_, &err), 1);
  EXPECT_EQ(err.rfind("tsp-simulate: error: logs/y.csv: cannot move into place: ", 0), 0u) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_TRUE(avi == slurp(dir_ / "videos/v.avi"));
  EXPECT_EQ(slurp(dir_ / "calib/v.yaml"), yaml);
  EXPECT_EQ(slurp(dir_ / "videos/v.pose.csv"), pose);
  // No new file and no temporary anywhere.
  EXPECT_EQ(names_in(dir_ / "videos"), (std::vector<std::string>{"v.avi", "v.pose.csv"}));
  EXPECT_EQ(names_in(dir_ / "calib"), std::vector<std::string>{"v.yaml"});
  EXPECT_EQ(names_in(dir_ / "logs"), (std::vector<std::string>{"x.csv", "y.csv"}));
  EXPECT_EQ(names_in(dir_ / "logs/y.csv"), std::vector<std::string>{"in-the-way"});

  // Without an earlier run, nothing appears at all.
  EXPECT_EQ(run("--duration 1 -q -o logs/y.csv --rate 10 --video-size 160x120 --camera-motion "
                "orbit --video videos/w.avi",
                dir_, &err),
            1);
  EXPECT_EQ(names_in(dir_ / "videos"), (std::vector<std::string>{"v.avi", "v.pose.csv"}));
}

// --codec picks the encoder, which the container records as its FOURCC.
TEST_F(Tool, CodecChoosesTheVideoEncoding) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "FFV1"}, {"--codec ffv1", "FFV1"}, {"--codec mjpg", "MJPG"}, {"--codec mpeg4", "mp4v"}};
  for (const auto& [option, fourcc] : cases) {
    std::string err;
    ASSERT_EQ(run("--duration 1 --rate 10 --video-size 160x120 -q -o x.csv --video v.avi " + option,
                  dir_, &err),
              0)
        << option << ": " << err;
    const std::string avi = slurp(dir_ / "v.avi");
    // The AVI stream header (strh) and format (strf) sit in the first kilobytes.
    EXPECT_NE(avi.substr(0, 4096).find(fourcc), std::string::npos) << option;
    for (const char* other : {"FFV1", "MJPG", "mp4v"}) {
      if (other == fourcc) continue;
      EXPECT_EQ(avi.substr(0, 4096).find(other), std::string::npos) << option << ": " << other;
    }
  }
}

TEST_F(Tool, HelpNamesTheGroupsAndAnExample) {
  const std::string out = (dir_ / "help.txt").string();
  ASSERT_EQ(std::system(("'" + kTool + "' --help > '" + out + "'").c_str()), 0);
  const std::string help = slurp(out);
  for (const char* word : {"Path:", "Sampling:", "Corruption:", "Output:", "Video (",
                           "Example:", "[m/s]", "--burst-length", "--config", "--codec"})
    EXPECT_NE(help.find(word), std::string::npos) << word;
}

// The sample logs in data/ are remade, byte for byte, by the command each
// one records in its first line.
TEST_F(Tool, SampleLogsInDataAreRemadeByTheirRecordedCommand) {
  const fs::path data = fs::path(TSP_SOURCE_DIR) / "data";
  std::size_t checked = 0;
  if (!fs::is_directory(data)) GTEST_SKIP() << "no data/ folder";
  fs::create_directories(dir_ / "data");
  for (const auto& e : fs::directory_iterator(data)) {
    if (e.path().extension() != ".csv") continue;
    const std::string original = slurp(e.path());
    const std::string prefix = "# tsp-simulate: tsp-simulate ";
    if (original.rfind(prefix, 0) != 0) continue;
    const std::string args = original.substr(prefix.size(), original.find('\n') - prefix.size());
    ASSERT_NE(args.find("-o data/" + e.path().filename().string()), std::string::npos) << args;
    ASSERT_EQ(run(args, dir_), 0) << args;
    EXPECT_TRUE(original == slurp(dir_ / "data" / e.path().filename()))
        << e.path() << " differs: remake the sample logs (data/README.md)";
    ++checked;
  }
  EXPECT_GE(checked, 4u);
}

}  // namespace
