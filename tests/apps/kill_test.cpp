// Outputs that survive a kill: each tool is SIGKILLed part way through a
// run into a folder that holds its previous complete output. The folder
// must then hold that output or the new one, byte for byte against runs of
// the same settings into folders of their own, never a mix; a folder that
// was missing is missing or complete; and the next complete run leaves no
// temporary inside the folder or beside it.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "../support/test_paths.hpp"
#include "../support/tool_runner.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kApps = std::string(TSP_BINARY_DIR) + "/apps/";
const std::string kFilter = kApps + "tsp-filter/tsp-filter";
const std::string kTune = kApps + "tsp-tune/tsp-tune";
const std::string kReport = kApps + "tsp-report/tsp-report";
const std::string kIngest = kApps + "tsp-ingest/tsp-ingest";
const std::string kSimulate = kApps + "tsp-simulate/tsp-simulate";

using Clock = std::chrono::steady_clock;
using Files = std::map<std::string, std::string>;  // path in the folder -> bytes
using Args = std::vector<std::string>;

// What differs between two runs of the same settings: the time they took
// (JSON's *seconds* and *fps* keys, a CSV's `seconds` column).
std::string without_timings(const std::string& name, std::string text) {
  const auto ends_with = [&](const std::string& tail) {
    return name.size() >= tail.size() &&
           name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
  };
  if (ends_with(".json")) {
    static const std::regex timing(R"(("[a-z_]*(seconds|fps)[a-z_]*"\s*:\s*)[-+0-9.eE]+)");
    return std::regex_replace(text, timing, "$1T");
  }
  if (!ends_with(".csv")) return text;
  const std::size_t header_end = text.find('\n');
  const std::string header = text.substr(0, header_end);
  std::size_t column = 0, at = 0;
  for (std::size_t next;; at = next + 1, ++column) {
    next = header.find(',', at);
    if (header.substr(at, next == std::string::npos ? std::string::npos : next - at) == "seconds")
      break;
    if (next == std::string::npos) return text;
  }
  std::string out = header;
  for (std::size_t line = header_end; line != std::string::npos && line + 1 < text.size();) {
    const std::size_t end = text.find('\n', line + 1);
    std::string row = text.substr(line, end == std::string::npos ? std::string::npos : end - line);
    std::size_t field = 1;  // after the '\n'
    for (std::size_t k = 0; k < column && field != std::string::npos; ++k) {
      field = row.find(',', field);
      if (field != std::string::npos) ++field;
    }
    if (field != std::string::npos) row.replace(field, row.find(',', field) - field, "T");
    out += row;
    line = end;
  }
  return out + "\n";
}

// The files a user sees in `dir` (hidden names left out), every level.
Files visible_files(const fs::path& dir) {
  Files files;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return files;
  for (auto it = fs::recursive_directory_iterator(dir, ec); it != fs::end(it); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name[0] == '.') {
      if (it->is_directory()) it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file())
      files[fs::relative(it->path(), dir).string()] =
          without_timings(name, tsp::testing::slurp(it->path()));
  }
  return files;
}

// Hidden names in `dir`, every level: temporaries, backups, journals.
std::vector<std::string> hidden_in(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return names;
  for (auto it = fs::recursive_directory_iterator(dir, ec); it != fs::end(it); it.increment(ec))
    if (it->path().filename().string()[0] == '.') names.push_back(it->path().string());
  return names;
}

// Which of the expected outputs `got` is, for the failure message.
std::string differences(const Files& got, const Files& want) {
  std::string s;
  for (const auto& [name, bytes] : want) {
    const auto it = got.find(name);
    if (it == got.end())
      s += " missing " + name + ";";
    else if (it->second != bytes)
      s += " differs " + name + ";";
  }
  for (const auto& [name, bytes] : got)
    if (!want.count(name)) s += " extra " + name + ";";
  return s.empty() ? " none" : s;
}

ino_t inode_of(const fs::path& p) {
  struct stat st {};
  return ::lstat(p.c_str(), &st) == 0 ? st.st_ino : 0;
}

// One run of a tool in `cwd`, as a child process.
class Child {
 public:
  Child(const std::string& tool, const Args& args, const fs::path& cwd, bool pause_in_commit) {
    std::vector<std::string> argv{tool};
    argv.insert(argv.end(), args.begin(), args.end());
    std::fflush(nullptr);  // else the child's freopen writes the parent's buffer again
    pid_ = ::fork();
    if (pid_ == 0) {
      if (::chdir(cwd.c_str()) != 0) ::_exit(126);
      if (pause_in_commit) ::setenv("TSP_TEST_PAUSE_IN_COMMIT", "0.5", 1);
      const std::string log = (cwd.parent_path() / "child.err").string();
      std::freopen("/dev/null", "r", stdin);
      std::freopen("/dev/null", "w", stdout);
      std::freopen(log.c_str(), "w", stderr);
      std::vector<char*> c;
      for (std::string& a : argv)
        c.push_back(a.data());
      c.push_back(nullptr);
      ::execv(c[0], c.data());
      ::_exit(127);
    }
  }
  ~Child() {
    if (pid_ > 0 && !reaped_) kill();
  }
  /// SIGKILL (a no-op on a child that has ended), then reaped.
  void kill() {
    ::kill(pid_, SIGKILL);
    wait();
  }
  /// The exit code; -1 when killed.
  int wait() {
    if (!reaped_) {
      ::waitpid(pid_, &status_, 0);
      reaped_ = true;
    }
    return WIFEXITED(status_) ? WEXITSTATUS(status_) : -1;
  }
  bool running() {
    if (reaped_) return false;
    if (::waitpid(pid_, &status_, WNOHANG) == pid_) reaped_ = true;
    return !reaped_;
  }

 private:
  pid_t pid_ = -1;
  int status_ = 0;
  bool reaped_ = false;
};

// Waits until `ready()` or the child ends or `seconds` pass; true when ready.
bool wait_until(Child& child, double seconds, const std::function<bool()>& ready) {
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < end) {
    if (ready()) return true;
    if (!child.running()) return ready();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

// A tool and the two runs the test makes of it: `previous` and `next`,
// each given the output (OUT is replaced by it), differing in settings.
struct Case {
  std::string tool;
  Args previous, next;
  /// A run into the same output that fails after opening it (a bad input).
  Args failing;
  /// The outputs are files named by their own paths (tsp-tune), in OUT.
  bool files_by_path = false;
  /// A tool and its arguments that read an output (tsp-filter --config
  /// OUT/tuned.toml): after a kill between two renames it sees the next
  /// output whole, before any writer ran again.
  std::string reader;
  Args reading;
};

Args with_output(const Args& args, const std::string& out) {
  Args a;
  for (const std::string& s : args) {
    std::string t = s;
    for (std::size_t at; (at = t.find("OUT")) != std::string::npos;)
      t.replace(at, 3, out);
    a.push_back(t);
  }
  return a;
}

class KillTest : public ::testing::Test {
 protected:
  tsp::testing::Scratch scratch_{"tsp-kill-test"};
  const fs::path& work_ = scratch_.work();

  void simulate(const std::string& args) {
    const auto r = scratch_.shell(kSimulate + " -q " + args);
    ASSERT_EQ(r.code, 0) << r;
  }
  // A run to its end; its seconds.
  double run_whole(const Case& c, const Args& args, const std::string& out) {
    const auto start = Clock::now();
    Child child(c.tool, with_output(args, out), work_, false);
    const int code = child.wait();
    EXPECT_EQ(code, 0) << c.tool << " into " << out << ": "
                       << tsp::testing::slurp(scratch_.root() / "child.err");
    return std::chrono::duration<double>(Clock::now() - start).count();
  }
  // The folder holds exactly `a` or exactly `b`; which, or "mix".
  std::string which(const fs::path& dir, const Files& previous, const Files& next) const {
    const Files got = visible_files(dir);
    if (got == previous) return "previous";
    if (got == next) return "next";
    ADD_FAILURE() << dir << " holds a mix: against the previous output"
                  << differences(got, previous) << "; against the next" << differences(got, next);
    return "mix";
  }

  // The whole check for one tool (see the top of the file).
  void check(const Case& c) {
    const auto t0 = Clock::now();
    const auto phase = [&](const char* what) {
      std::printf("[ %6.1f s: %s ]\n", std::chrono::duration<double>(Clock::now() - t0).count(),
                  what);
    };
    const double seconds = run_whole(c, c.next, "ref_next");
    run_whole(c, c.previous, "ref_previous");
    const Files previous = visible_files(work_ / "ref_previous");
    const Files next = visible_files(work_ / "ref_next");
    ASSERT_FALSE(next.empty());
    ASSERT_NE(previous, next) << "the two settings must give different outputs";
    std::printf("[ %s: a whole run %.2f s, %zu files ]\n", c.tool.c_str(), seconds, next.size());

    const fs::path out = work_ / "out";
    run_whole(c, c.previous, "out");
    ASSERT_TRUE(visible_files(out) == previous) << differences(visible_files(out), previous);
    std::size_t landed_next = 0;
    for (const double at : {0.05, 0.3, 0.6, 0.9}) {
      Child child(c.tool, with_output(c.next, "out"), work_, false);
      std::this_thread::sleep_for(std::chrono::duration<double>(at * seconds));
      child.kill();
      const std::string held = which(out, previous, next);
      std::printf("[ killed at %2.0f%%: the folder holds the %s output ]\n", 100 * at,
                  held.c_str());
      if (held == "next") {
        ++landed_next;
        // The previous output again, for the next kill (into an empty folder:
        // a run keeps the files it does not write, as overlay.avi).
        fs::remove_all(out);
        run_whole(c, c.previous, "out");
      }
    }

    phase("timed kills done");
    if (!c.files_by_path) {
      // Killed in the commit: before the staged folder is swapped in (it
      // waits there half a second), then after (it waits there too).
      {
        Child child(c.tool, with_output(c.next, "out"), work_, true);
        const bool staged = wait_until(child, 10 * seconds + 10, [&] {
          for (const auto& e : fs::directory_iterator(work_))
            if (e.path().filename().string().rfind(".out.tmp-", 0) == 0) {
              for (const auto& [name, bytes] : next)
                if (!fs::exists(e.path() / name)) return false;
              return true;
            }
          return false;
        });
        child.kill();
        EXPECT_TRUE(staged) << "the staged folder never held every file";
        EXPECT_EQ(which(out, previous, next), "previous");
      }
      phase("killed before the swap");
      {
        const ino_t before = inode_of(out);
        Child child(c.tool, with_output(c.next, "out"), work_, true);
        const bool swapped =
            wait_until(child, 10 * seconds + 10, [&] { return inode_of(out) != before; });
        child.kill();
        EXPECT_TRUE(swapped) << "the folder was never swapped";
        EXPECT_EQ(which(out, previous, next), "next");
        run_whole(c, c.next, "out");  // removes the old folder left beside it
        fs::remove_all(out);
        run_whole(c, c.previous, "out");
      }
      phase("killed after the swap");
      // Into a folder that did not exist: missing, or complete.
      for (const double at : {0.3, 0.9}) {
        Child child(c.tool, with_output(c.next, "fresh"), work_, false);
        std::this_thread::sleep_for(std::chrono::duration<double>(at * seconds));
        child.kill();
        if (fs::exists(work_ / "fresh")) {
          EXPECT_TRUE(visible_files(work_ / "fresh") == next)
              << "fresh:" << differences(visible_files(work_ / "fresh"), next);
          fs::remove_all(work_ / "fresh");
        }
      }
      // A run into a fresh folder cleans what the killed ones left beside it.
      run_whole(c, c.next, "fresh");
      EXPECT_TRUE(visible_files(work_ / "fresh") == next)
          << differences(visible_files(work_ / "fresh"), next);
      fs::remove_all(work_ / "fresh");
    }

    phase("fresh folder done");
    // Files renamed in one by one under a journal: tsp-tune's always, a
    // folder tool's when the folder holds a folder. Killed between two
    // renames, the next run into the folder (here one that fails on a bad
    // input) completes the commit before anything else.
    Files previous_here = previous, next_here = next;
    if (!c.files_by_path) {
      fs::create_directories(out / "notes");
      tsp::testing::spit(out / "notes" / "mine.txt", "kept");
      previous_here["notes/mine.txt"] = next_here["notes/mine.txt"] = "kept";
    }
    {
      std::map<std::string, ino_t> before;
      for (const auto& [name, bytes] : next)
        before[name] = inode_of(out / name);
      Child child(c.tool, with_output(c.next, "out"), work_, true);
      const bool moved = wait_until(child, 10 * seconds + 30, [&] {
        for (const auto& [name, inode] : before) {
          const ino_t now = inode_of(out / name);
          if (now != 0 && now != inode) return true;
        }
        return false;
      });
      child.kill();
      ASSERT_TRUE(moved) << "no file was ever moved in";
      bool journal = false;
      for (const auto& e : fs::directory_iterator(out))
        journal |= e.path().filename().string().rfind(".tsp-commit-", 0) == 0;
      const Files got = visible_files(out);
      std::printf("[ killed between two renames: %s, journal %s ]\n",
                  got == next_here ? "the next output" : "a mix", journal ? "left" : "none");
      EXPECT_TRUE(journal || got == next_here) << "killed between renames without a journal";
      if (!c.reader.empty()) {
        Child reader(c.reader, with_output(c.reading, "out"), work_, false);
        EXPECT_EQ(reader.wait(), 0);
        EXPECT_TRUE(visible_files(out) == next_here)
            << "after a reader:" << differences(visible_files(out), next_here);
      }
      Child failing(c.tool, with_output(c.failing, "out"), work_, false);
      EXPECT_NE(failing.wait(), 0);
      EXPECT_TRUE(visible_files(out) == next_here) << differences(visible_files(out), next_here);
      fs::remove_all(out / "notes");
    }

    phase("journal done");
    run_whole(c, c.next, "out");
    EXPECT_TRUE(visible_files(out) == next) << differences(visible_files(out), next);
    // No temporary, backup or journal, in the folder or beside it.
    EXPECT_EQ(hidden_in(out), std::vector<std::string>{});
    EXPECT_EQ(hidden_in(work_), std::vector<std::string>{});
    std::printf("[ %zu of 4 timed kills came after the run had ended ]\n", landed_next);
  }
};

TEST_F(KillTest, TspFilterLeavesThePreviousOutputOrTheNew) {
  simulate("--duration 5000 --seed 3 -o long.csv");  // 100,000 rows
  tsp::testing::spit(work_ / "bad.csv", "t,pe,pn\n0,1,x\n");
  check({kFilter,
         {"long.csv", "-o", "OUT", "-q"},
         {"long.csv", "-o", "OUT", "-q", "--smooth"},
         {"bad.csv", "-o", "OUT", "-q"}});
}

TEST_F(KillTest, TspReportLeavesThePreviousOutputOrTheNew) {
  simulate("--duration 5000 --seed 3 -o long.csv");
  ASSERT_EQ(scratch_.run(kFilter, {"long.csv", "-o", "run", "-q"}).code, 0);
  tsp::testing::spit(work_ / "bad.csv", "t,pe,pn\n0,1,x\n");
  check({kReport,
         {"run", "-o", "OUT", "-q", "--no-plots"},
         {"run", "-o", "OUT", "-q", "--no-plots", "--from-t", "100"},
         {"run", "-o", "OUT", "-q", "--no-plots", "--truth", "bad.csv"}});
}

TEST_F(KillTest, TspIngestLeavesThePreviousOutputOrTheNew) {
  simulate("--shape gerono --rate 25 --duration 24 --sigma 0 -o sim.csv --video sim.avi");
  tsp::testing::spit(work_ / "bad.avi", "not a video");
  check({kIngest,
         {"sim.avi", "-o", "OUT", "-q"},
         {"sim.avi", "-o", "OUT", "-q", "--overlay"},
         {"bad.avi", "-o", "OUT", "-q"}});
}

// tsp-tune's files are named by their own paths: each lands whole by one
// rename, the two under a journal.
TEST_F(KillTest, TspTuneLeavesThePreviousOutputOrTheNew) {
  simulate("--duration 600 --seed 3 -o log.csv");
  tsp::testing::spit(work_ / "bad.csv", "t,pe,pn\n0,1,x\n");
  fs::create_directories(work_ / "out");
  const Args files{"-o", "OUT/tuned.toml", "--table", "OUT/tuning.csv", "-q"};
  const auto with = [&](Args a, const Args& more) {
    a.insert(a.end(), more.begin(), more.end());
    return a;
  };
  check({kTune, with({"log.csv"}, files),
         with(with({"log.csv"}, files), {"--objective", "truth-rmse"}), with({"bad.csv"}, files),
         true, kFilter, Args{"log.csv", "--config", "OUT/tuned.toml", "-o", "filtered", "-q"}});
}

}  // namespace
