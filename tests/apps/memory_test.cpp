// Bounded memory: tsp-filter's peak resident memory on a log of a million
// rows, and with settings that resolve to huge counts, stays under the
// README's statement: kBase + kBytesPerRow a row (*Memory*), with a margin.

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

#include "../support/test_paths.hpp"
#include "../support/tool_runner.hpp"

namespace {

const std::string kFilter = std::string(TSP_BINARY_DIR) + "/apps/tsp-filter/tsp-filter";
const std::string kSimulate = std::string(TSP_BINARY_DIR) + "/apps/tsp-simulate/tsp-simulate";

// The README's statement (*Memory*), measured on tsp-simulate's logs.
constexpr double kBase = 64.0 * 1024 * 1024;
constexpr double kBytesPerRow = 200;
constexpr double kMargin = 1.25;

double stated_limit(double rows) {
  return kMargin * (kBase + kBytesPerRow * rows);
}

// Peak resident memory [bytes] of one run of tsp-filter in `cwd`, and its exit code.
struct Peak {
  double bytes = 0;
  int code = -1;
};

Peak filter_peak(const std::filesystem::path& cwd, std::vector<std::string> args) {
  args.insert(args.begin(), kFilter);
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (::chdir(cwd.c_str()) != 0) ::_exit(126);
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    std::vector<char*> argv;
    for (std::string& a : args)
      argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  int status = 0;
  struct rusage usage {};
  ::wait4(pid, &status, 0, &usage);
  return {static_cast<double>(usage.ru_maxrss) * 1024,  // KiB on Linux
          WIFEXITED(status) ? WEXITSTATUS(status) : -1};
}

class Memory : public ::testing::Test {
 protected:
  void simulate(const std::string& args) {
    const auto r = scratch_.shell(kSimulate + " -q " + args);
    ASSERT_EQ(r.code, 0) << r;
  }
  void expect_within(const std::vector<std::string>& args, double rows) {
    const Peak p = filter_peak(scratch_.work(), args);
    ASSERT_EQ(p.code, 0) << args[0];
    std::string shown;
    for (const std::string& a : args)
      shown.append(" ").append(a.substr(0, 40));
    std::printf("[ %8.0f rows: peak %6.1f MiB, limit %6.1f MiB:%s ]\n", rows, p.bytes / 1048576,
                stated_limit(rows) / 1048576, shown.c_str());
    EXPECT_LE(p.bytes, stated_limit(rows)) << shown;
  }
  tsp::testing::Scratch scratch_{"tsp-memory-test"};
};

TEST_F(Memory, AMillionRowsStayUnderTheStatedBytesPerRow) {
  simulate("--duration 50000 --seed 3 -o million.csv");  // 20 Hz: 1,000,000 rows
  expect_within({"million.csv", "-o", "out", "-q"}, 1e6);
}

// Spans far longer than the log, windows of two billion samples, memories
// of forever: bounded by the log's rows all the same.
TEST_F(Memory, SettingsThatResolveToHugeCountsAreBoundedByTheLog) {
  simulate("--duration 5000 --seed 3 -o long.csv");  // 100,000 rows
  expect_within({"long.csv", "-o", "a", "-q", "--baseline", "10000000", "--predictor-baseline",
                 "10000000", "--gate-window", "2000000000"},
                1e5);
  expect_within({"long.csv", "-o", "b", "-q", "--fit-window", "1e9s", "--observation-window",
                 "1e9s", "--lap-memory", "1e15", "--lap-passages", "2000000000", "--min-pairs",
                 "2000000000", "--max-gap", "1e300", "--max-gated", "1e300"},
                1e5);
}

// Many horizons make many predictions a row: held a batch at a time, not
// a batch of rows' worth (500 horizons over 2,000 rows held 1 M predictions).
TEST_F(Memory, ManyHorizonsAreBoundedByTheLog) {
  simulate("--duration 100 --seed 3 -o short.csv");  // 2,000 rows
  std::string horizons;
  for (int k = 1; k <= 500; ++k)
    horizons.append(k > 1 ? "," : "").append(std::to_string(0.02 * k));
  expect_within({"short.csv", "-o", "c", "-q", "--horizons", horizons}, 2000);
}

}  // namespace
