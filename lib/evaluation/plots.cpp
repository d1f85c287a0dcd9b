#include "evaluation/plots.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "core/error.hpp"
#include "io/atomic_output.hpp"
#include "io/read_file.hpp"

namespace fs = std::filesystem;

namespace tsp::eval {

namespace {

// A scratch folder for the plot script's input and output, removed on exit.
class ScratchDir {
 public:
  ScratchDir() {
    std::string tmpl = (fs::temp_directory_path() / "tsp-report.XXXXXX").string();
    if (!::mkdtemp(tmpl.data())) throw OutputError("cannot create a temporary folder");
    path_ = tmpl;
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// Runs the script on the tables in `dir`; it writes the PNGs and
// report.html beside them.
void run_plot_script(const fs::path& dir, const PlotScript& script) {
  const fs::path err = dir / "plot-report.stderr";
  const pid_t pid = ::fork();
  if (pid < 0) throw OutputError("cannot start the plot script");
  if (pid == 0) {
    const int fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, STDERR_FILENO);
      ::dup2(fd, STDOUT_FILENO);
    }
    const std::string d = dir.string();
    if (script.chart_js.empty())
      ::execl(script.python.c_str(), script.python.c_str(), script.script.c_str(), d.c_str(),
              "--no-js", static_cast<char*>(nullptr));
    else
      ::execl(script.python.c_str(), script.python.c_str(), script.script.c_str(), d.c_str(),
              "--chart-js", script.chart_js.c_str(), static_cast<char*>(nullptr));
    std::fprintf(stderr, "cannot run %s\n", script.python.c_str());
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return;
  std::string text = fs::exists(err) ? read_file(err) : std::string();
  while (!text.empty() && text.back() == '\n')
    text.pop_back();
  const std::size_t nl = text.rfind('\n');
  throw OutputError("plotting failed (" + script.script +
                    "): " + (nl == std::string::npos ? text : text.substr(nl + 1)) +
                    " (--no-plots writes the tables only)");
}

}  // namespace

const std::vector<std::string>& plot_names() {
  static const std::vector<std::string> names = {"path.png", "error_time.png", "horizons.png",
                                                 "coverage.png", "consistency.png"};
  return names;
}

std::vector<NamedFile> draw_plots(const std::vector<NamedFile>& tables,
                                  const std::vector<NamedFile>& more, const PlotScript& script) {
  ScratchDir scratch;
  for (const std::vector<NamedFile>* files : {&tables, &more})
    for (const auto& [name, text] : *files)
      write_file_atomically(scratch.path() / name, text);
  run_plot_script(scratch.path(), script);
  std::vector<NamedFile> out;
  for (const std::string& name : plot_names())
    out.emplace_back(name, read_file(scratch.path() / name));
  out.emplace_back("report.html", read_file(scratch.path() / "report.html"));
  return out;
}

}  // namespace tsp::eval
