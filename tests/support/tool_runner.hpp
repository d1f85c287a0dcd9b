#pragma once
// What the end-to-end tests share: running a built tool in a folder of its
// own and reading back what it printed and wrote.

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace tsp::testing {

namespace fs = std::filesystem;

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

inline void spit(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

/// `s` in single quotes for /bin/sh.
inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s)
    q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// Exit code and output of one run.
struct ToolResult {
  int code = -1;
  std::string out, err;
};

inline std::ostream& operator<<(std::ostream& os, const ToolResult& r) {
  return os << "exit " << r.code << "\n--- stdout\n" << r.out << "--- stderr\n" << r.err;
}

/// A fresh folder (`root`, with the tools' working folder `work` inside it),
/// removed with everything in it when it goes.
class Scratch {
 public:
  explicit Scratch(const std::string& prefix) {
    static std::atomic<unsigned> counter{0};
    root_ = fs::temp_directory_path() /
            (prefix + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + "-" +
             std::to_string(std::random_device{}()));
    work_ = root_ / "work";
    fs::create_directories(work_);
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;

  const fs::path& root() const { return root_; }
  const fs::path& work() const { return work_; }

  /// Runs `command` (a shell command line) in work(), without stdin.
  ToolResult shell(const std::string& command) const {
    // Appends, not `"literal" + std::string`: g++ 12 warns falsely (-Wrestrict) on those.
    std::string cmd = "cd ";
    cmd.append(shell_quote(work_.string())).append(" && ").append(command);
    cmd.append(" </dev/null >").append(shell_quote((root_ / "stdout").string()));
    cmd.append(" 2>").append(shell_quote((root_ / "stderr").string()));
    const int status = std::system(cmd.c_str());
    ToolResult r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(root_ / "stdout");
    r.err = slurp(root_ / "stderr");
    return r;
  }
  /// Runs `tool` with `args`, each quoted, in work().
  ToolResult run(const std::string& tool, const std::vector<std::string>& args) const {
    std::string cmd = shell_quote(tool);
    for (const auto& a : args)
      cmd.append(" ").append(shell_quote(a));
    return shell(cmd);
  }

 private:
  fs::path root_, work_;
};

}  // namespace tsp::testing
