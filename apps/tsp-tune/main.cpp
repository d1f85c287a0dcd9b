// tsp-tune: Q, R and the rotation fit's spans from position logs, written as
// a config that tsp-filter reads (--config), with the tuning table.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "filter_options.hpp"
#include "io/atomic_output.hpp"
#include "io/position_log_reader.hpp"
#include "tuning/tuner.hpp"

namespace {

namespace fs = std::filesystem;
using tsp::tuning::Candidate;
using tsp::tuning::Objective;

const char* kDescription =
    "tsp-tune: the filter's noise (Q, R) and the rotation fit's window and baseline from\n"
    "position logs, written as a config that `tsp-filter --config` reads.\n"
    "\n"
    "For each fit-window and baseline of a coarse grid (then midpoints around the best),\n"
    "Ceres minimises the objective over Q and R (automatic differentiation through the\n"
    "whole EKF run), and scores the result on data it was not tuned on: leave one log\n"
    "out with several logs, k-fold over time blocks with one. The best held-out row is\n"
    "chosen. Objectives (lower is better):\n"
    "  likelihood   1/2 mean(v' S^-1 v + log det S) over the innovations; no truth needed\n"
    "  truth-rmse   filtered RMSE against the log's truth columns [m]; Q is tuned, R stays\n"
    "               as given (the track depends on Q relative to R only)\n"
    "  prediction   RMSE of the predictor --horizon seconds ahead against the truth [m];\n"
    "               Q is tuned, R stays as given\n"
    "While tuning, the fit uses measurements and the gate is off, so that the objective is\n"
    "smooth in Q and R (METHOD.md item 4); the config keeps fit-source measurements.\n"
    "Every tsp-filter setting (flags or --config) is the starting config, the first row\n"
    "of the table (its fit-window and baseline too; the search uses --windows, --baselines).\n"
    "\n"
    "Example: tsp-tune data/eight_gerono_20hz.csv -o tuned.toml --table tuning.csv\n"
    "         tsp-filter data/eight_gerono_20hz.csv -o out/tuned --config tuned.toml\n";

const char* kTuning = "Tuning";

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string matrix_text(const tsp::Mat2& M) {
  return "[" + fmt("%.4g", M(0, 0)) + " " + fmt("%.4g", M(0, 1)) + "; " + fmt("%.4g", M(1, 0)) +
         " " + fmt("%.4g", M(1, 1)) + "]";
}

std::string objective_words(Objective o, double horizon) {
  switch (o) {
    case Objective::Likelihood:
      return "likelihood (mean negative log-likelihood of the innovations per updated row, "
             "1/2 (v' S^-1 v + log det S))";
    case Objective::TruthRmse:
      return "truth-rmse (filtered position RMSE against the log's truth [m]; R as given)";
    case Objective::Prediction:
      break;
  }
  return "prediction (RMSE of the predicted position " + fmt("%g", horizon) +
         " s ahead against the log's truth [m]; R as given)";
}

std::string table_csv(const tsp::tuning::TuneResult& r) {
  std::string t =
      "stage,window,baseline,window_samples,baseline_samples,q_ee,q_en,q_nn,r_ee,r_en,r_nn,"
      "train,held_out,iterations,seconds,chosen\n";
  for (std::size_t i = 0; i < r.table.size(); ++i) {
    const Candidate& c = r.table[i];
    const tsp::Mat2 &Q = c.settings.Q, &R = c.settings.R;
    // Appends, not operator+ chains: g++ 12 warns falsely (-Wrestrict) on those.
    t.append(c.stage).append(",").append(c.window.str()).append(",").append(c.baseline.str());
    t.append(",").append(std::to_string(c.window_samples));
    t.append(",").append(std::to_string(c.baseline_samples));
    for (double v : {Q(0, 0), Q(0, 1), Q(1, 1), R(0, 0), R(0, 1), R(1, 1), c.train, c.held_out})
      t.append(",").append(fmt("%.9g", v));
    t.append(",").append(std::to_string(c.iterations)).append(",").append(fmt("%.3f", c.seconds));
    t.append(i == r.chosen ? ",1\n" : ",0\n");
  }
  return t;
}

// Output files land together or not at all: one staged set per folder.
class Outputs {
 public:
  Outputs(const std::vector<fs::path>& files, const std::vector<fs::path>& inputs) {
    for (std::size_t i = 0; i < files.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (tsp::same_file(files[i], files[j]))
          throw tsp::OutputError(files[i].string() + ": given for two outputs");
    for (const fs::path& f : files) {
      if (f.filename().empty()) throw tsp::OutputError(f.string() + ": expected a file path");
      for (const fs::path& in : inputs)
        if (tsp::same_file(f, in))
          throw tsp::OutputError(f.string() + ": output would replace the input " + in.string());
      const fs::path dir = f.parent_path().empty() ? fs::path(".") : f.parent_path();
      std::error_code ec;
      if (fs::is_directory(f, ec))
        throw tsp::OutputError(f.string() + ": is a folder; expected a file path");
      Set* set = nullptr;
      for (Set& s : sets_)
        if (tsp::same_file(s.dir, dir)) set = &s;
      if (!set) {
        sets_.push_back({dir, std::make_unique<tsp::OutputSet>(dir, inputs)});
        set = &sets_.back();
      }
      where_.push_back({f, set->out.get()});
    }
  }
  void stage(const fs::path& file, const std::string& text) {
    for (auto& [f, out] : where_)
      if (f == file) out->stage(f.filename().string(), text);
  }
  void commit() {
    for (Set& s : sets_)
      s.out->commit();
  }

 private:
  struct Set {
    fs::path dir;
    std::unique_ptr<tsp::OutputSet> out;
  };
  std::vector<Set> sets_;
  std::vector<std::pair<fs::path, tsp::OutputSet*>> where_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(kDescription, "tsp-tune");
  app.get_formatter()->column_width(34);
  std::vector<std::string> log_paths;
  std::string config_path, table_path, objective_name = "likelihood";
  bool quiet = false, no_refine = false;
  tsp::tuning::TuneOptions tuning;
  app.add_option("LOG", log_paths, "position logs (CSV: t,pe,pn[,...], see README), tuned jointly")
      ->required()
      ->configurable(false);
  app.add_option("-o,--output", config_path, "config file to write (TOML, for tsp-filter --config)")
      ->required()
      ->configurable(false);
  app.add_option("--table", table_path, "tuning table to write (CSV, one row per candidate)")
      ->configurable(false);
  app.add_flag("-q,--quiet", quiet, "print nothing but errors")->configurable(false);
  app.add_option("--objective", objective_name, "what is minimised")
      ->check(CLI::IsMember({"likelihood", "truth-rmse", "prediction"}))
      ->capture_default_str()
      ->group(kTuning)
      ->configurable(false);
  app.add_option("--horizon", tuning.horizon, "prediction horizon of --objective prediction [s]")
      ->capture_default_str()
      ->group(kTuning)
      ->configurable(false);
  app.add_option("--windows", tuning.windows, "fit-window grid [s], comma separated")
      ->delimiter(',')
      ->capture_default_str()
      ->group(kTuning)
      ->configurable(false);
  app.add_option("--baselines", tuning.baselines, "baseline grid [s], comma separated")
      ->delimiter(',')
      ->capture_default_str()
      ->group(kTuning)
      ->configurable(false);
  app.add_flag("--no-refine", no_refine, "the coarse grid only, no midpoints around its best")
      ->group(kTuning)
      ->configurable(false);
  app.add_option("--folds", tuning.folds, "time blocks for the held-out score of a single log")
      ->capture_default_str()
      ->group(kTuning)
      ->configurable(false);
  app.add_flag("--full-covariance", tuning.full_covariance,
               "tune full 2x2 Q and R (Cholesky factors), not diagonal ones")
      ->group(kTuning)
      ->configurable(false);
  app.add_option("--max-iterations", tuning.max_iterations, "per Ceres solve")
      ->capture_default_str()
      ->group(kTuning)
      ->configurable(false);
  app.set_config("--config", "", "starting settings from a TOML file (tsp-filter's config.toml)");
  tsp::cli::FilterOptions options(app);
  app.allow_config_extras(false);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::fprintf(stderr, "tsp-tune: error: %s (see --help)\n", e.what());
    return 2;
  }

  try {
    const auto start_time = std::chrono::steady_clock::now();
    const tsp::FilterSettings start = options.settings();
    tuning.objective = tsp::tuning::parse_objective(objective_name);
    tuning.refine = !no_refine;
    if (const std::string p = tuning.problem(); !p.empty()) throw tsp::ConfigError(p);

    std::vector<fs::path> inputs(log_paths.begin(), log_paths.end());
    if (auto* c = app.get_config_ptr(); c && c->count() > 0)
      inputs.emplace_back(c->as<std::string>());
    std::vector<fs::path> files{config_path};
    if (!table_path.empty()) files.emplace_back(table_path);
    Outputs out(files, inputs);  // a bad output path fails before the work

    std::vector<tsp::PositionLog> logs;
    std::size_t rows = 0;
    for (const std::string& path : log_paths) {
      logs.push_back(tsp::read_position_log(path, options.columns()));
      rows += logs.back().rows.size();
    }
    if (!quiet)
      tuning.progress = [&](const Candidate& c) {
        std::fprintf(stderr,
                     "tsp-tune: %-6s window %-5s baseline %-5s  Q %s  R %s  train %.5g  held-out "
                     "%.5g  (%d iterations, %.2f s)\n",
                     c.stage.c_str(), c.window.str().c_str(), c.baseline.str().c_str(),
                     matrix_text(c.settings.Q).c_str(), matrix_text(c.settings.R).c_str(), c.train,
                     c.held_out, c.iterations, c.seconds);
      };
    const tsp::tuning::TuneResult r = tsp::tuning::tune(logs, start, tuning);
    const Candidate& chosen = r.table[r.chosen];
    const Candidate& first = r.table.front();

    std::string data = "tuned on";
    for (std::size_t i = 0; i < logs.size(); ++i)
      data +=
          (i ? ", " : " ") + log_paths[i] + " (" + std::to_string(logs[i].rows.size()) + " rows)";
    const std::string header =
        "tsp-tune settings, " + data +
        "\nobjective: " + objective_words(tuning.objective, tuning.horizon) + "\nheld-out score (" +
        r.held_out_scheme + "): starting config " + fmt("%.6g", first.held_out) + ", tuned " +
        fmt("%.6g", chosen.held_out) + "; train " + fmt("%.6g", chosen.train) +
        "\nchosen: fit-window " + chosen.window.str() + ", baseline " + chosen.baseline.str() +
        ", the best held-out of " + std::to_string(r.table.size() - 1) +
        " candidates\ntuned with the fit on measurements and no gate (a smooth objective, "
        "METHOD.md item 4); the gate below is the one given\nuse it with: tsp-filter LOG -o "
        "OUTDIR --config " +
        fs::path(config_path).filename().string();
    out.stage(config_path,
              tsp::config_toml({r.settings, options.columns()}, header));
    if (!table_path.empty()) out.stage(table_path, table_csv(r));
    out.commit();

    if (!quiet) {
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
      std::printf("tsp-tune: %zu log%s, %zu rows; objective %s; held-out: %s\n", logs.size(),
                  logs.size() == 1 ? "" : "s", rows, tsp::tuning::to_string(tuning.objective),
                  r.held_out_scheme.c_str());
      std::printf("  chosen: fit-window %s, baseline %s; Q = %s m^2/s, R = %s m^2\n",
                  chosen.window.str().c_str(), chosen.baseline.str().c_str(),
                  matrix_text(r.settings.Q).c_str(), matrix_text(r.settings.R).c_str());
      std::printf("  held-out objective: starting config %.5g, tuned %.5g (%+.5g); train %.5g\n",
                  first.held_out, chosen.held_out, chosen.held_out - first.held_out, chosen.train);
      if (std::isfinite(r.start_truth_rmse))
        std::printf("  filtered RMSE vs truth, all data: starting config %.4f m, tuned %.4f m\n",
                    r.start_truth_rmse, r.chosen_truth_rmse);
      std::printf("  %zu candidates tuned", r.table.size() - 1);
      if (r.skipped) std::printf(", %zu skipped (fit-window too long for the data)", r.skipped);
      std::printf(" in %.2f s; tuned with fit-source measurements and no gate\n", seconds);
      std::printf("  wrote %s%s%s\n", config_path.c_str(), table_path.empty() ? "" : ", ",
                  table_path.c_str());
    }
    return 0;
  } catch (const tsp::ConfigError& e) {
    std::fprintf(stderr, "tsp-tune: error: %s\n", e.what());
    return 2;
  } catch (const tsp::tuning::SolverError& e) {
    std::fprintf(stderr, "tsp-tune: error: solver failed: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tsp-tune: error: %s\n", e.what());
    return 1;
  }
}
