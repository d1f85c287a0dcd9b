#pragma once
// tsp-report's plots and HTML page, drawn by scripts/plot-report
// (matplotlib, Agg) from the tables tsp-report writes: the tables go to a
// scratch folder, the script runs there, its files are read back.

#include <string>
#include <utility>
#include <vector>

namespace tsp::eval {

/// A file by name and content.
using NamedFile = std::pair<std::string, std::string>;

/// The interpreter and the script (the build compiles their paths in), and
/// Chart.js for the page's interactive plots (empty: the PNGs only).
struct PlotScript {
  std::string python, script, chart_js;
};

/// The PNGs the script draws, in the order report.json lists them.
const std::vector<std::string>& plot_names();

/// Runs `script` on `tables` and `more` (paths.csv, report.json: two lists,
/// so that the tables need no copy to add them) and returns the plots (plot_names()) and
/// report.html. Throws OutputError with the script's last line of stderr when it fails.
std::vector<NamedFile> draw_plots(const std::vector<NamedFile>& tables,
                                  const std::vector<NamedFile>& more, const PlotScript& script);

}  // namespace tsp::eval
