#include "tuning/tuner.hpp"

#include "filter/measurement_noise.hpp"
#include "filter/process_noise.hpp"

#include <ceres/autodiff_first_order_function.h>
#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>
#include <ceres/numeric_diff_first_order_function.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <memory>
#include <numeric>
#include <thread>

#include "core/error.hpp"
#include "pipeline/filter_run.hpp"

namespace tsp::tuning {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Q (or q-accel) matched to the logs (the default, process-noise auto) is
// where the tune starts: the mean of the logs' matches, then as given, as
// the tuned value will be.
FilterSettings with_process_noise_given(const std::vector<const PositionLog*>& logs,
                                        FilterSettings s) {
  if (!s.process_noise_from_log) return s;
  s.process_noise_from_log = false;
  double sum = 0;
  int n = 0;
  for (const PositionLog* log : logs) {
    const ProcessNoiseMatch m = match_process_noise(*log, resolve(s, *log));  // R as it will be
    if (m.ok) sum += m.q, ++n;
  }
  if (n > 0) apply_process_noise(s, sum / n);
  return s;
}
// Logs of fewer rows than this in all replay on one thread (TuningProblem).
constexpr std::size_t kRowsWorthThreads = 10000;
// A held-out block shorter than this many fit windows is mostly start-up.
constexpr int kWindowsPerBlock = 3;
// A measurement standard deviation below this is no noise at all [m]: the
// likelihood then has no maximum (it grows as R goes to zero).
constexpr double kMinSigma = 1e-4;

// Runs job(i) for i in [0, n) on up to `threads` threads; rethrows the first error.
template <typename Job>
void parallel_for(std::size_t n, int threads, const Job& job) {
  const std::size_t workers =
      std::min<std::size_t>(n, static_cast<std::size_t>(std::max(1, threads)));
  if (workers <= 1) {
    for (std::size_t i = 0; i < n; ++i)
      job(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::vector<std::exception_ptr> errors(n);
  std::vector<std::thread> pool;
  for (std::size_t w = 0; w < workers; ++w)
    pool.emplace_back([&] {
      for (std::size_t i; (i = next++) < n;)
        try {
          job(i);
        } catch (...) {
          errors[i] = std::current_exception();
        }
    });
  for (std::thread& t : pool)
    t.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

template <typename T>
RunScores<T> run_scores(const TuningProblem::Data& data, std::size_t i,
                        const NoiseModel<T>& noise) {
  const bool truth = data.objective == Objective::TruthRmse;
  const PredictionTarget* target =
      data.objective == Objective::Prediction ? &data.targets[i] : nullptr;
  if (data.model != FilterModel::Circle)
    return replay_model(*data.logs[i], data.resolved[i], noise, truth, target);
  return replay(*data.logs[i], data.traces[i], noise, truth, target);
}

// What the objective sums and how many terms: updated rows, rows with an
// estimate and truth, or predictions with truth.
template <typename T>
T term_sum(Objective o, const RunScores<T>& s) {
  return o == Objective::Likelihood  ? s.nll
         : o == Objective::TruthRmse ? s.squared_error
                                     : s.prediction_error;
}
template <typename T>
std::size_t term_count(Objective o, const RunScores<T>& s) {
  return o == Objective::Likelihood  ? s.updated
         : o == Objective::TruthRmse ? s.compared
                                     : s.predictions;
}

// Free parameters held at a value (their lower bound) while the solver
// moves the others; empty: none held.
struct Pins {
  std::vector<bool> held;     ///< per free parameter
  std::vector<double> value;  ///< its value where held

  int moving(int count) const {
    int n = count;
    for (bool h : held)
      n -= h;
    return n;
  }
  /// All `count` free parameters from the `moving` ones (`n` of them).
  template <typename T>
  std::array<T, kSlots> expand(int count, const T* moving, int n) const {
    std::array<T, kSlots> all;
    all.fill(T(0));
    for (int j = 0, k = 0; j < count; ++j)
      if (!held.empty() && held[j])
        all[j] = T(value[j]);
      else if (k < n)
        all[j] = moving[k++];
    return all;
  }
};

template <typename T>
NoiseModel<T> noise_of(const TuningProblem::Data& data, const Pins& pins, const T* theta) {
  const int count = data.parameters.count();
  const std::array<T, kSlots> all = pins.expand(count, theta, pins.moving(count));
  NoiseModel<T> noise = noise_model(data.parameters, data.fixed, all.data());
  if (!data.parameters.tunes_p0()) noise.P0 = data.P0.cast<T>();  // as given
  return noise;
}

// The objective of the logs `which` as a Ceres functor on N moving parameters:
// the mean negative log-likelihood per updated row, or the RMSE against truth.
template <int N>
struct RunObjective {
  const TuningProblem::Data* data;
  std::vector<std::size_t> which;
  int threads = 1;  ///< logs replayed in parallel
  Pins pins;

  template <typename T>
  bool operator()(const T* theta, T* cost) const {
    using std::isfinite;
    using std::sqrt;
    const NoiseModel<T> noise = noise_of(*data, pins, theta);
    std::vector<RunScores<T>> runs(which.size());
    parallel_for(which.size(), threads,
                 [&](std::size_t k) { runs[k] = run_scores(*data, which[k], noise); });
    T sum = T(0);
    std::size_t terms = 0;
    for (const RunScores<T>& s : runs) {
      if (!s.ok) return false;  // S not positive definite: Ceres backs off
      sum += term_sum(data->objective, s);
      terms += term_count(data->objective, s);
    }
    if (terms == 0) return false;
    if (data->objective == Objective::Likelihood)
      *cost = sum / T(static_cast<double>(terms));
    else
      *cost = sqrt(sum / T(static_cast<double>(terms)));
    return isfinite(*cost);
  }
};

// The prediction objective of `which` through tsp-filter's own run (the
// pooled RMSE at the one horizon), for predictors not written for Jets.
struct WholeRunObjective {
  const TuningProblem::Data* data;
  std::vector<std::size_t> which;
  int threads = 1;
  Pins pins;

  bool operator()(const double* theta, double* cost) const {
    const NoiseModel<double> noise = noise_of(*data, pins, theta);
    FilterSettings s = data->settings;
    s.Q = noise.Q;
    s.R = noise.R;
    s.P0 = noise.P0;
    std::vector<TruthErrors> runs(which.size());
    // Logs side by side take the cores already: each run on one thread.
    const RunThreads per_run = threads > 1 && which.size() > 1 ? RunThreads::One : RunThreads::Auto;
    parallel_for(which.size(), threads, [&](std::size_t k) {
      runs[k] = run_filter(*data->logs[which[k]], s, nullptr, {}, per_run).truth;
    });
    double sum = 0;
    std::size_t terms = 0;
    for (const TruthErrors& e : runs) {
      sum += e.prediction_rmse[0] * e.prediction_rmse[0] * double(e.prediction_count[0]);
      terms += e.prediction_count[0];
    }
    if (terms == 0) return false;
    *cost = std::sqrt(sum / double(terms));
    return std::isfinite(*cost);
  }
};

template <int N>
ceres::FirstOrderFunction* make(const TuningProblem::Data* data, std::vector<std::size_t> which,
                                int threads, Pins pins) {
  if (data->whole_run)
    return new ceres::NumericDiffFirstOrderFunction<WholeRunObjective, ceres::CENTRAL, N>(
        new WholeRunObjective{data, std::move(which), threads, std::move(pins)});
  return new ceres::AutoDiffFirstOrderFunction<RunObjective<N>, N>(
      new RunObjective<N>{data, std::move(which), threads, std::move(pins)});
}

// Ceres sizes its Jets at compile time: one instantiation per count of moving slots.
ceres::FirstOrderFunction* make_function(const TuningProblem::Data* data,
                                         std::vector<std::size_t> which, int threads = 1,
                                         Pins pins = {}) {
  switch (pins.moving(data->parameters.count())) {
    case 1:
      return make<1>(data, std::move(which), threads, std::move(pins));
    case 2:
      return make<2>(data, std::move(which), threads, std::move(pins));
    case 3:
      return make<3>(data, std::move(which), threads, std::move(pins));
    case 4:
      return make<4>(data, std::move(which), threads, std::move(pins));
    case 5:
      return make<5>(data, std::move(which), threads, std::move(pins));
    case 6:
      return make<6>(data, std::move(which), threads, std::move(pins));
  }
  throw std::invalid_argument("tuning: between 1 and 6 free noise parameters");
}

std::vector<std::size_t> all_of(std::size_t n) {
  std::vector<std::size_t> v(n);
  std::iota(v.begin(), v.end(), std::size_t{0});
  return v;
}

std::string seconds_text(double s) {
  return SampleSpan{s, true}.str();
}

}  // namespace

const char* to_string(Objective o) {
  return o == Objective::Likelihood  ? "likelihood"
         : o == Objective::TruthRmse ? "truth-rmse"
                                     : "prediction";
}

Objective parse_objective(const std::string& name) {
  if (name == "likelihood") return Objective::Likelihood;
  if (name == "truth-rmse") return Objective::TruthRmse;
  if (name == "prediction") return Objective::Prediction;
  throw ConfigError("--objective: expected likelihood, truth-rmse or prediction, got '" + name +
                    "'");
}

// ---------------------------------------------------------------- TuningProblem

TuningProblem::TuningProblem(const std::vector<const PositionLog*>& logs,
                             const FilterSettings& settings, Objective objective,
                             const NoiseParameters& parameters, double horizon, bool robust,
                             int threads)
    : logs_(logs),
      settings_(with_process_noise_given(logs, settings)),
      parameters_(parameters),
      threads_(threads) {
  // Threads for logs worth them: a thread started per evaluation costs more
  // than it saves on a few thousand rows (a 1,200-row tune took 0.13 s on
  // one and 0.22 s so on a loaded machine).
  std::size_t rows = 0;
  for (const PositionLog* log : logs_)
    rows += log->rows.size();
  if (rows < kRowsWorthThreads) threads_ = 1;
  settings_.fit_source = FitSource::Measurements;  // the smooth objective (METHOD.md item 4)
  // The bank's Tracker on Jets would gate at each trial noise (tuner.hpp).
  if (settings_.model != FilterModel::Circle) settings_.gate = GateSettings::off();
  if (settings_.noise_from_log) {
    // R from the logs' own positions (the default): the mean of their
    // estimates is where R starts (or stays, when it is not tuned), and the
    // config written gives it, as it gives a tuned Q.
    Mat2 sum = Mat2::Zero();
    int n = 0;
    for (const PositionLog* log : logs_) {
      const NoiseEstimate e = log->has_noise ? NoiseEstimate{} : estimate_noise(*log);
      if (e.ok) sum += e.R, ++n;
    }
    if (n > 0) settings_.R = sum / n;
    settings_.noise_from_log = false;
  }
  data_.logs = logs_;
  data_.objective = objective;
  data_.parameters = parameters_;
  data_.fixed = all_slots(settings_);
  data_.P0 = settings_.P0;
  data_.model = settings_.model;
  const auto fails_at_start = [](const PositionLog& log) {
    return SolverError(log.path +
                       ": the filter fails at the starting Q and R (innovation covariance not "
                       "positive definite); start from other values");
  };
  if (objective == Objective::Prediction && settings_.predictor != "paper") {
    data_.whole_run = true;
    data_.settings = settings_;
    data_.settings.horizons = {horizon};
  }
  // Each log's trace, outliers and terms on its own (a fifth of a tune ran
  // here, one log after the other); the results go by index, so they are
  // the same on any number of threads.
  const std::size_t n = logs_.size();
  const bool circle = data_.model == FilterModel::Circle;
  if (circle)
    data_.traces.resize(n);
  else
    data_.resolved.resize(n);
  if (objective == Objective::Prediction) data_.targets.resize(n);
  data_.terms.assign(n, 0);
  std::vector<std::size_t> outliers(n, 0);
  // The terms do not depend on Q and R: count them once, at the start.
  const NoiseModel<double> start = NoiseModel<double>::from(settings_);
  parallel_for(n, threads_, [&](std::size_t i) {
    const PositionLog& log = *logs_[i];
    const ResolvedSettings rs = resolve(settings_, log);
    if (!circle) {
      data_.resolved[i] = rs;
    } else {
      try {
        data_.traces[i] = record_motion(log, rs);
      } catch (const std::invalid_argument&) {
        throw fails_at_start(log);
      }
    }
    if (objective == Objective::Prediction) data_.targets[i] = prediction_target(log, rs, horizon);
    if (robust && objective == Objective::Likelihood && circle)
      outliers[i] = mark_outliers(log, data_.traces[i], start);
    if (data_.whole_run) {
      data_.terms[i] = run_filter(log, data_.settings).truth.prediction_count[0];
      return;
    }
    const RunScores<double> scores = run_scores(data_, i, start);
    if (!scores.ok) throw fails_at_start(log);
    data_.terms[i] = term_count(objective, scores);
  });
  for (std::size_t k : outliers)
    outliers_ += k;
  set_lower_bounds();
}

// The bounds below which the logs cannot tell a parameter from less of it.
//
// R: the likelihood on real laps prefers an R far below the positions' own
// noise (the motion model's mismatch passes for less noise), so R is held
// at or above the noise estimate's lower 95% limit (measurement_noise.hpp):
// sigma = 1.4826 median |d4| has relative standard error 1.17 / sqrt(n)
// (the MAD's 37% efficiency at the normal) for n independent differences;
// overlapping fourth differences are correlated (lag 1: -0.8), so n is
// taken as N / 5, the runs of five that do not overlap (conservative), and
// sigma_low = (1 - 1.96 x 1.17 / sqrt(N / 5)) sigma, at least half of it.
//
// Q (and the model bank's q-accel): a process noise whose variance
// accumulated over the fit window W is 1% of R, q W = 0.01 R (q-accel:
// q W^3 / 3 = 0.01 R), is below what a window's positions resolve (their
// mean alone has variance R / n, n <= 100 samples), so no less is sought.
void TuningProblem::set_lower_bounds() {
  lower_.fill(-std::numeric_limits<double>::infinity());
  const auto log_sd = [](double variance) { return 0.5 * std::log(variance); };
  const bool tunes_r = parameters_.free[kRee] || parameters_.free[kRnn];
  if (tunes_r) {
    Vec2 factor = Vec2::Zero();
    Mat2 R = Mat2::Zero();
    std::size_t n = 0, differences = 0;
    for (const PositionLog* log : logs_) {
      if (log->has_noise) continue;
      const NoiseEstimate e = estimate_noise(*log);
      if (!e.ok) continue;
      const double f =
          std::max(0.5, 1 - 1.96 * 1.17 / std::sqrt(static_cast<double>(e.differences) / 5));
      factor += Vec2(f, f);
      R += e.R;
      differences += e.differences;
      ++n;
      noiseless_ = noiseless_ || e.sigma.minCoeff() <= 1.001 * kMinSigma;
    }
    Mat2 R_low = Mat2::Identity() * kMinSigma * kMinSigma;
    if (n > 0) {
      const Mat2 D = (factor / double(n)).asDiagonal();
      R_low = D * (R / double(n)) * D;
      if (!parameters_.free[kRen]) R_low(0, 1) = R_low(1, 0) = 0;  // diagonal: per axis
    }
    const auto r = cholesky_slots(R_low, kMinSigma * kMinSigma);
    lower_[kRee] = std::max(r[0], std::log(kMinSigma));
    lower_[kRnn] = std::max(r[1], std::log(kMinSigma));
    const std::string why = n > 0 ? "the noise estimate's 95% lower limit, " +
                                        std::to_string(differences) + " fourth differences"
                                  : "no noise estimate: 0.1 mm, no noise at all";
    lower_why_[kRee] = lower_why_[kRnn] = why;
  }
  // The fit window in seconds on the first log (the model bank: the start's).
  const ResolvedSettings rs = resolve(settings_, *logs_.front());
  const double W = settings_.fit_window.seconds ? settings_.fit_window.value
                                                : settings_.fit_window.value * rs.median_dt;
  const double r_ee = settings_.R(0, 0), r_nn = settings_.R(1, 1);
  const std::string why =
      "accumulates 1% of R over the " + SampleSpan{W, true}.str() + " fit window";
  if (data_.model == FilterModel::Circle) {
    // q I: the bound of the mean of the axes' R.
    lower_[kQee] = log_sd(0.01 * (parameters_.isotropic_q ? 0.5 * (r_ee + r_nn) : r_ee) / W);
    lower_[kQnn] = log_sd(0.01 * r_nn / W);
    lower_why_[kQee] = lower_why_[kQnn] = why;
  } else {
    lower_[kQaccel] = log_sd(3 * 0.01 * 0.5 * (r_ee + r_nn) / (W * W * W));
    lower_why_[kQaccel] = why;
  }
}

std::vector<double> TuningProblem::initial() const {
  return initial_parameters(parameters_, settings_);
}

FilterSettings TuningProblem::settings_for(const std::vector<double>& theta) const {
  return with_noise(parameters_, settings_, theta);
}

double TuningProblem::evaluate(const std::vector<double>& theta,
                               std::vector<double>* gradient) const {
  const std::unique_ptr<ceres::FirstOrderFunction> f(
      make_function(&data_, all_of(size()), threads_));
  double cost = kNaN;
  if (gradient) gradient->assign(theta.size(), kNaN);
  if (!f->Evaluate(theta.data(), &cost, gradient ? gradient->data() : nullptr)) return kNaN;
  return cost;
}

double TuningProblem::evaluate_on(const std::vector<std::size_t>& which,
                                  const std::vector<double>& theta) const {
  const std::unique_ptr<ceres::FirstOrderFunction> f(make_function(&data_, which));
  double cost = kNaN;
  if (!f->Evaluate(theta.data(), &cost, nullptr)) return kNaN;
  return cost;
}

TuningProblem::Solution TuningProblem::solve(std::vector<double> start, int max_iterations,
                                             int threads) const {
  return solve_on(all_of(size()), std::move(start), max_iterations, threads);
}

namespace {

// One Ceres run over the moving parameters `theta` (the others held by `pins`).
TuningProblem::Solution ceres_solve(const TuningProblem::Data& data,
                                    const std::vector<std::size_t>& which, const Pins& pins,
                                    std::vector<double> theta, int max_iterations, int threads) {
  ceres::GradientProblem problem(make_function(&data, which, threads, pins));  // takes ownership
  ceres::GradientProblemSolver::Options options;
  options.max_num_iterations = max_iterations;
  options.logging_type = ceres::SILENT;
  // The objective is a mean per row, of order 0.1 and possibly near 0, and
  // slightly rough where the near-centre guard switches a step's model: a
  // tight tolerance only buys line-search failures (measured on 20,000 rows:
  // 1e-9 and 20 steps, 633 gradient evaluations; these, 301; same optimum to
  // 4 digits).
  options.function_tolerance = 1e-7;
  options.gradient_tolerance = 1e-5;
  options.parameter_tolerance = 1e-6;
  options.max_num_line_search_step_size_iterations = 6;
  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(options, problem, theta.data(), &summary);
  if (summary.termination_type == ceres::FAILURE ||
      summary.termination_type == ceres::USER_FAILURE || !std::isfinite(summary.final_cost))
    throw SolverError("Ceres stopped: " + summary.message);
  return {std::move(theta), summary.final_cost, static_cast<int>(summary.iterations.size()), {}};
}

}  // namespace

TuningProblem::Solution TuningProblem::solve_on(const std::vector<std::size_t>& which,
                                                std::vector<double> start, int max_iterations,
                                                int threads) const {
  const int n = parameters_.count();
  std::vector<int> slot;  // of each free parameter
  for (int i = 0; i < kSlots; ++i)
    if (parameters_.free[i]) slot.push_back(i);
  for (int j = 0; j < n; ++j)
    start[j] = std::max(start[j], lower_[slot[j]]);
  Pins pins{std::vector<bool>(n, false), std::vector<double>(n, 0.0)};
  Solution out{start, kNaN, 0, {}};
  // The active set: hold what ran below its bound, solve the rest again;
  // release a held one whose gradient points back inside. Each round holds
  // or releases one at least, so 2n + 1 rounds end it.
  for (int round = 0; round <= 2 * n; ++round) {
    std::vector<double> moving;
    for (int j = 0; j < n; ++j)
      if (!pins.held[j]) moving.push_back(out.theta[j]);
    if (!moving.empty()) {
      const Solution s = ceres_solve(data_, which, pins, moving, max_iterations, threads);
      out.iterations += s.iterations;
      out.cost = s.cost;
      const std::array<double, kSlots> all =
          pins.expand(n, s.theta.data(), static_cast<int>(s.theta.size()));
      out.theta.assign(all.begin(), all.begin() + n);
    }
    bool changed = false;
    for (int j = 0; j < n; ++j)
      if (!pins.held[j] && out.theta[j] < lower_[slot[j]]) {
        pins.held[j] = changed = true;
        out.theta[j] = pins.value[j] = lower_[slot[j]];
      }
    if (changed) continue;
    if (std::none_of(pins.held.begin(), pins.held.end(), [](bool h) { return h; })) break;
    std::vector<double> gradient(n, kNaN);
    {
      const std::unique_ptr<ceres::FirstOrderFunction> f(make_function(&data_, which));
      if (!f->Evaluate(out.theta.data(), &out.cost, gradient.data()))
        throw SolverError("the filter fails at the solution");
    }
    for (int j = 0; j < n; ++j)
      if (pins.held[j] && gradient[j] < 0) {
        pins.held[j] = false;
        changed = true;
      }
    if (!changed) break;
  }
  for (int j = 0; j < n; ++j)
    if (pins.held[j]) out.at_bound.push_back(slot[j]);
  for (int i : out.at_bound)
    if ((i == kRee || i == kRnn) && noiseless_)
      throw SolverError(
          "the likelihood has no maximum: R goes to zero (the measurements look noiseless); "
          "give R (--sigma) and tune Q with --objective truth-rmse");
  return out;
}

// ---------------------------------------------------------------- tune

std::string TuneOptions::problem() const {
  const auto positive = [](const std::vector<double>& v) {
    if (v.empty()) return false;
    for (double x : v)
      if (!(x > 0) || !std::isfinite(x)) return false;
    return true;
  };
  if (!positive(baselines)) return "--baselines: give one or more spans in seconds > 0";
  if (!positive(windows)) return "--windows: give one or more spans in seconds > 0";
  if (folds < 2) return "--folds must be >= 2";
  if (max_iterations < 1) return "--max-iterations must be >= 1";
  if (!(horizon > 0) || !std::isfinite(horizon)) return "--horizon must be a number of seconds > 0";
  if (!positive(observation_windows))
    return "--observation-windows: give one or more spans in seconds > 0";
  if (starts < 1 || starts > 3) return "--starts must be 1, 2 or 3";
  if (tune_p0 && full_covariance)
    return "--tune-p0 with --full-covariance: at most 6 free parameters (P0 is diagonal; tune "
           "it with diagonal Q and R)";
  return "";
}

std::vector<PositionLog> time_blocks(const PositionLog& log, int k) {
  std::vector<PositionLog> blocks;
  const std::size_t n = log.rows.size(), kk = static_cast<std::size_t>(k);
  for (std::size_t b = 0; b < kk; ++b) {
    const std::size_t begin = n * b / kk, end = n * (b + 1) / kk;
    PositionLog piece;
    piece.path = log.path + " (block " + std::to_string(b + 1) + " of " + std::to_string(k) + ")";
    piece.has_speed = log.has_speed;
    piece.has_noise = log.has_noise;
    const auto cut = [&](const auto& from, auto& to) {
      if (!from.empty()) to.assign(from.begin() + begin, from.begin() + end);
    };
    cut(log.rows, piece.rows);
    cut(log.line, piece.line);
    cut(log.truth, piece.truth);
    cut(log.up, piece.up);
    blocks.push_back(std::move(piece));
  }
  return blocks;
}

namespace {

struct Search {
  const std::vector<PositionLog>& logs;
  const TuneOptions& options;
  NoiseParameters parameters;
  FilterSettings base;
  std::vector<PositionLog> segments;
  std::vector<const PositionLog*> pieces;
  std::vector<std::size_t> fold;  // per segment
  std::size_t folds = 0;
  bool r_from_estimate = false;  // R is the logs' noise estimate, not tuned
  bool noiseless = false;        // some log's noise estimate is at its floor

  FilterSettings with_spans(double window, double baseline) const {
    FilterSettings s = base;
    s.fit_window = {window, true};
    s.baseline = {baseline, true};
    return s;
  }

  // Window and baseline as given (not stretched), and room for it in every piece.
  enum class Fits { Yes, Invalid, TooShort };
  struct Fit {
    Fits fits = Fits::Yes;
    const PositionLog* piece = nullptr;  // the first piece too short for it
    int span = 0;                        // its fit-window there [samples]
  };
  Fit fits(const FilterSettings& s) const {
    for (const PositionLog* p : pieces) {
      const ResolvedSettings rs = resolve(s, *p);
      const int span = s.fit_window.samples(rs.median_dt);
      if (span < 2 * rs.fit.baseline + 2) return {Fits::Invalid, p, span};
      if (p->rows.size() < static_cast<std::size_t>(kWindowsPerBlock * span))
        return {Fits::TooShort, p, span};
    }
    return {};
  }

  // Pooled terms of the objective on `which` (they do not depend on Q and R).
  static double pooled(double a, std::size_t na, double b, std::size_t nb, Objective o) {
    if (na + nb == 0) return kNaN;
    const double wa = static_cast<double>(na), wb = static_cast<double>(nb);
    if (o != Objective::Likelihood) return std::sqrt((a * a * wa + b * b * wb) / (wa + wb));
    return (a * wa + b * wb) / (wa + wb);
  }

  /// A table row for settings `s`: its stage and spans, nothing scored yet.
  Candidate row(const std::string& stage, const FilterSettings& s) const {
    Candidate c;
    c.stage = stage;
    c.window = s.fit_window;
    c.baseline = s.baseline;
    c.observation_window = s.observation_window;
    const ResolvedSettings rs = resolve(s, logs.front());
    c.window_samples = s.fit_window.samples(rs.median_dt);
    c.baseline_samples = rs.fit.baseline;
    return c;
  }

  Candidate run(const std::string& stage, const FilterSettings& s, const std::vector<double>& warm,
                std::vector<double>* theta_out) const {
    const auto t0 = std::chrono::steady_clock::now();
    Candidate c = row(stage, s);
    const TuningProblem problem(pieces, s, options.objective, parameters, options.horizon, true,
                                options.threads);
    c.outliers = problem.outliers();
    std::vector<double> theta;
    if (stage == "start") {
      theta = problem.initial();
      c.train = c.held_out = problem.evaluate(theta);
      if (!std::isfinite(c.train))
        throw SolverError("the filter fails at the starting Q and R; start from other values");
    } else {
      const TuningProblem::Solution full = solve_from_starts(problem, warm, c);
      theta = full.theta;
      c.train = full.cost;
      c.iterations = full.iterations;
      c.at_bound = full.at_bound;
      // Each fold: tuned on the other pieces from the all-data optimum, scored on its own.
      std::vector<double> score(folds, kNaN);
      std::vector<std::size_t> count(folds, 0);
      std::vector<int> iterations(folds, 0);
      parallel_for(folds, options.threads, [&](std::size_t f) {
        std::vector<std::size_t> train, test;
        for (std::size_t i = 0; i < pieces.size(); ++i)
          (fold[i] == f ? test : train).push_back(i);
        const TuningProblem::Solution sol =
            problem.solve_on(train, full.theta, options.max_iterations);
        score[f] = problem.evaluate_on(test, sol.theta);
        iterations[f] = sol.iterations;
        for (std::size_t i : test)
          count[f] += problem.terms(i);
      });
      double held = kNaN;
      std::size_t n = 0;
      for (std::size_t f = 0; f < folds; ++f) {
        if (!std::isfinite(score[f]))
          throw SolverError(pieces[f]->path + ": held-out score failed");
        held = n == 0 ? score[f] : pooled(held, n, score[f], count[f], options.objective);
        n += count[f];
        c.iterations += iterations[f];
      }
      c.held_out = held;
      describe_bounds(problem, c);
      warn_where_flat(problem, theta, c);
    }
    c.settings = problem.settings_for(theta);
    c.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (theta_out) *theta_out = theta;
    return c;
  }

  // The all-data solve from several starts: `warm`, then its process noise
  // x0.1 and x10 (variances, so the log-sd slots move by log(factor) / 2);
  // the best training objective wins. Starts run side by side.
  TuningProblem::Solution solve_from_starts(const TuningProblem& problem,
                                            const std::vector<double>& warm, Candidate& c) const {
    static const char* const kNames[] = {"warm", "Qx0.1", "Qx10"};
    std::vector<std::vector<double>> starts{warm};
    for (double factor : {0.1, 10.0}) {
      if (static_cast<int>(starts.size()) >= options.starts) break;
      std::vector<double> t = warm;
      for (int i = 0, k = 0; i < kSlots; ++i) {
        if (!parameters.free[i]) continue;
        if (is_process_noise(i) && is_log_sd(i)) t[k] += 0.5 * std::log(factor);
        ++k;
      }
      starts.push_back(std::move(t));
    }
    std::vector<TuningProblem::Solution> solutions(starts.size());
    std::vector<std::string> errors(starts.size());
    const auto solve = [&](std::size_t k, int threads) {
      try {
        solutions[k] = problem.solve(starts[k], options.max_iterations, threads);
      } catch (const SolverError& e) {
        errors[k] = e.what();
        solutions[k].cost = kNaN;
      }
    };
    // As many starts side by side as there are threads, one thread each;
    // the starts left over (the third of three on two cores) with every
    // thread on their pieces, rather than one core idle while it runs.
    const std::size_t threads = static_cast<std::size_t>(std::max(1, options.threads));
    const std::size_t together = starts.size() / threads * threads;
    parallel_for(together, options.threads, [&](std::size_t k) { solve(k, 1); });
    for (std::size_t k = together; k < starts.size(); ++k)
      solve(k, problem.threads());
    std::size_t best = starts.size();
    int iterations = 0;
    for (std::size_t k = 0; k < starts.size(); ++k) {
      iterations += solutions[k].iterations;
      if (std::isfinite(solutions[k].cost) &&
          (best == starts.size() || solutions[k].cost < solutions[best].cost))
        best = k;
    }
    if (best == starts.size()) throw SolverError(errors.front());
    c.starts = static_cast<int>(starts.size());
    c.start_won = kNames[best];
    solutions[best].iterations = iterations;
    return solutions[best];
  }

  static const char* unit(int slot) {
    return slot == kQaccel          ? "m^2/s^3"
           : slot == kQturn         ? "rad^2/s^3"
           : is_process_noise(slot) ? "m^2/s"
                                    : "m^2";
  }
  static std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v);
    return buf;
  }

  // The bounds of the free slots, one line per reason, and a warning per
  // slot that ended on its bound.
  void describe_bounds(const TuningProblem& problem, Candidate& c) const {
    std::vector<std::string> whys;
    for (int i = 0; i < kSlots; ++i) {
      if (!parameters.free[i] || problem.lower_why(i).empty()) continue;
      const std::string& why = problem.lower_why(i);
      if (std::find(whys.begin(), whys.end(), why) != whys.end()) continue;
      whys.push_back(why);
      std::string line;
      int last = i;
      for (int j = i; j < kSlots; ++j)
        if (parameters.free[j] && problem.lower_why(j) == why) {
          line.append(line.empty() ? "" : ", ").append(slot_name(j)).append(" >= ");
          line.append(number(problem.lower_variance(j)));
          last = j;
        }
      c.bounds.push_back(line + " " + unit(last) + " (" + why + ")");
    }
    for (int i : c.at_bound)
      c.warnings.push_back(
          std::string(slot_name(i)) + " is not identifiable from these logs: at its lower bound " +
          number(problem.lower_variance(i)) + " " + unit(i) + " (" + problem.lower_why(i) + ")");
  }

  // A slot the objective is flat in: a factor 2 either way on its variance
  // changes the objective by less than the likelihood-ratio test's 95%
  // threshold (2 N dJ < 3.84 for N terms of a mean negative log-likelihood
  // J), or by less than 0.1% of an RMSE.
  void warn_where_flat(const TuningProblem& problem, const std::vector<double>& theta,
                       Candidate& c) const {
    const double f0 = problem.evaluate(theta);
    if (!std::isfinite(f0)) return;
    std::size_t terms = 0;
    for (std::size_t i = 0; i < problem.size(); ++i)
      terms += problem.terms(i);
    const bool likelihood = options.objective == Objective::Likelihood;
    const double threshold =
        likelihood ? 1.92 / static_cast<double>(std::max<std::size_t>(terms, 1)) : 1e-3 * f0;
    for (int i = 0, k = 0; i < kSlots; ++i) {
      if (!parameters.free[i]) continue;
      const int at = k++;
      if (!is_log_sd(i) || std::find(c.at_bound.begin(), c.at_bound.end(), i) != c.at_bound.end())
        continue;
      double change = 0;
      for (double step : {0.5 * std::log(2.0), -0.5 * std::log(2.0)}) {
        std::vector<double> t = theta;
        t[at] += step;
        if (t[at] < problem.lower(i)) continue;
        const double f = problem.evaluate(t);
        change = std::max(change, std::isfinite(f) ? std::abs(f - f0) : HUGE_VAL);
      }
      if (change < threshold)
        c.warnings.push_back(
            std::string(slot_name(i)) +
            " is not identifiable from these logs: the objective is flat in it (a factor 2 "
            "changes it by " +
            number(change) + ", below " + number(threshold) +
            (likelihood ? ", the 95% likelihood-ratio threshold 1.92 / " + std::to_string(terms) +
                              " terms)"
                        : ", 0.1% of the RMSE)"));
    }
  }

  /// A row for a candidate whose solve failed: its spans and why.
  Candidate failed(const std::string& stage, const FilterSettings& s,
                   const std::string& why) const {
    Candidate c = row(stage, s);
    c.settings = s;
    c.train = c.held_out = kNaN;
    c.failed = why;
    return c;
  }
};

}  // namespace

std::size_t TuningProblem::terms(std::size_t i) const {
  return data_.terms[i];
}

namespace {

// Midpoints to the grid neighbours of vs[i]; past an end, a step outward.
std::vector<double> around(std::vector<double> vs, double best) {
  std::sort(vs.begin(), vs.end());
  vs.erase(std::unique(vs.begin(), vs.end()), vs.end());
  const std::size_t i =
      static_cast<std::size_t>(std::find(vs.begin(), vs.end(), best) - vs.begin());
  const double lower = i > 0 ? 0.5 * (vs[i - 1] + vs[i]) : 0.75 * vs[i];
  const double upper = i + 1 < vs.size() ? 0.5 * (vs[i] + vs[i + 1]) : 1.5 * vs[i];
  return {lower, upper};
}
}  // namespace

namespace {

void check_tune_inputs(const std::vector<PositionLog>& logs, const FilterSettings& start,
                       const TuneOptions& options) {
  if (const std::string p = options.problem(); !p.empty()) throw ConfigError(p);
  if (logs.empty()) throw ConfigError("give at least one log");
  start.validate();
  if (options.objective != Objective::Likelihood)
    for (const PositionLog& log : logs)
      if (!log.has_truth())
        throw ConfigError(log.path + ": --objective " + to_string(options.objective) +
                          " needs truth columns (truth_pe, truth_pn), and this log has none; use "
                          "--objective likelihood");
}

// The search's parameters and its held-out pieces: the logs themselves
// (leave one out) or time blocks of the one log; `scheme` says which.
void set_up_search(Search& search, std::string& scheme) {
  const std::vector<PositionLog>& logs = search.logs;
  const TuneOptions& options = search.options;
  search.base.fit_source = FitSource::Measurements;
  bool r_used = false;  // some row without its own noise: R matters
  for (const PositionLog& log : logs)
    for (const Measurement& m : log.rows)
      r_used = r_used || (m.has_position && !m.has_noise);
  // R estimated from the logs (the default) stays: the estimate is what
  // the positions identify, and the likelihood's own R is biased low on
  // real motion (issue 10; README, "tsp-tune").
  const bool tune_r = options.objective == Objective::Likelihood && r_used &&
                      (options.tune_r || !search.base.noise_from_log);
  if (search.base.noise_from_log) {
    // The estimate of the whole logs, not of each held-out piece: the R
    // every candidate starts from (and keeps, unless tune_r).
    Mat2 sum = Mat2::Zero();
    int n = 0;
    for (const PositionLog& log : logs) {
      const NoiseEstimate e = log.has_noise ? NoiseEstimate{} : estimate_noise(log);
      if (e.ok) sum += e.R, ++n;
      search.noiseless = search.noiseless || (e.ok && e.sigma.minCoeff() <= 1.001 * kMinSigma);
    }
    if (n > 0) {
      search.base.R = sum / n;
      search.base.noise_from_log = false;
      search.r_from_estimate = r_used && !tune_r;
    }
  }
  search.parameters =
      NoiseParameters::for_model(search.base.model, true, tune_r, options.full_covariance);
  if (!options.q_per_axis && !options.full_covariance)
    search.parameters = search.parameters.with_isotropic_q();
  if (options.tune_p0) search.parameters = search.parameters.with_p0();
  if (logs.size() >= 2) {
    for (const PositionLog& log : logs)
      search.segments.push_back(log);
    scheme = "leave-one-log-out over " + std::to_string(logs.size()) + " logs";
  } else {
    search.segments = time_blocks(logs.front(), options.folds);
    scheme = std::to_string(options.folds) + "-fold time blocks of one log";
  }
  for (std::size_t i = 0; i < search.segments.size(); ++i) {
    search.pieces.push_back(&search.segments[i]);
    search.fold.push_back(i);
  }
  search.folds = search.segments.size();
}

// Why no candidate of the grid was tuned: the spans never fit, or the
// shortest window that does is too long for a piece.
[[noreturn]] void throw_nothing_fits(const Search& search, std::size_t skipped, double shortest,
                                     const Search::Fit& short_fit) {
  const std::vector<PositionLog>& logs = search.logs;
  if (skipped == 0)
    throw ConfigError("--windows, --baselines: no fit-window spans 2 baselines + 2 samples on " +
                      logs.front().path + " (median interval " +
                      std::to_string(resolve(search.base, logs.front()).median_dt) +
                      " s); give longer --windows or shorter --baselines");
  const PositionLog& p = *short_fit.piece;
  const std::string what = logs.size() >= 2 ? "the log has "
                                            : "a held-out block (the log cut into " +
                                                  std::to_string(search.options.folds) + ") has ";
  throw InputError(logs.size() >= 2 ? p.path : logs.front().path, 0, 0,
                   what + std::to_string(p.rows.size()) + " rows: too short for fit-window " +
                       seconds_text(shortest) + " (" + std::to_string(short_fit.span) +
                       " samples), which needs " + std::to_string(kWindowsPerBlock) + " x " +
                       std::to_string(short_fit.span) +
                       " rows; give a longer log or shorter --windows");
}

// The filtered RMSE against truth of the whole logs, at the start and at the
// chosen settings; NaN unless every log has truth.
void truth_rmse(const std::vector<PositionLog>& logs, const FilterSettings& start,
                const FilterSettings& chosen, TuneResult& result) {
  result.start_truth_rmse = result.chosen_truth_rmse = kNaN;
  if (!std::all_of(logs.begin(), logs.end(), [](const PositionLog& l) { return l.has_truth(); }))
    return;
  std::vector<const PositionLog*> whole;
  for (const PositionLog& log : logs)
    whole.push_back(&log);
  const NoiseParameters q_only = NoiseParameters::for_model(start.model, true, false, false);
  const TuningProblem at_start(whole, start, Objective::TruthRmse, q_only);
  result.start_truth_rmse = at_start.evaluate(at_start.initial());
  const TuningProblem at_chosen(whole, chosen, Objective::TruthRmse, q_only);
  result.chosen_truth_rmse = at_chosen.evaluate(at_chosen.initial());
}

}  // namespace

TuneResult tune(const std::vector<PositionLog>& logs, const FilterSettings& start,
                const TuneOptions& options) {
  check_tune_inputs(logs, start, options);
  std::vector<const PositionLog*> all;
  for (const PositionLog& log : logs)
    all.push_back(&log);
  Search search{logs, options, {}, with_process_noise_given(all, start), {}, {}, {}, 0};
  TuneResult result;
  set_up_search(search, result.held_out_scheme);

  const auto add = [&](Candidate c) {
    if (options.progress) options.progress(c);
    result.table.push_back(std::move(c));
  };
  std::vector<double> theta;
  add(search.run("start", search.base, {}, &theta));

  // The coarse grid, then midpoints around its best; warm starts from the best so far.
  std::vector<double> best_theta = theta;
  double best = kNaN;
  std::size_t best_row = 0;
  // Why nothing fitted, for the message: the shortest window too long for a piece.
  double shortest = std::numeric_limits<double>::infinity();
  Search::Fit short_fit;
  const auto consider = [&](const std::string& stage, double w, double b, SampleSpan observe) {
    FilterSettings s = search.with_spans(w, b);
    s.observation_window = observe;
    const ResolvedSettings rs = resolve(s, logs.front());
    const int window_samples = s.fit_window.samples(rs.median_dt);
    const int observe_samples = observe.samples(rs.median_dt);
    for (const Candidate& c : result.table)  // the same spans in samples: done already
      if (c.stage != "start" && c.window_samples == window_samples &&
          c.baseline_samples == rs.fit.baseline &&
          c.observation_window.samples(rs.median_dt) == observe_samples)
        return;
    const Search::Fit fit = search.fits(s);
    switch (fit.fits) {
      case Search::Fits::Invalid:
        return;
      case Search::Fits::TooShort:
        ++result.skipped;
        if (w < shortest) shortest = w, short_fit = fit;
        return;
      case Search::Fits::Yes:
        break;
    }
    std::vector<double> t;
    try {
      add(search.run(stage, s, best_theta, &t));
    } catch (const SolverError& e) {
      // One candidate's failure is not the tune's: kept with its reason, skipped.
      add(search.failed(stage, s, e.what()));
      return;
    }
    const double h = result.table.back().held_out;
    if (std::isfinite(h) && (best_row == 0 || h < best)) {
      best = h;
      best_row = result.table.size() - 1;
      best_theta = t;
    }
  };
  if (start.model != FilterModel::Circle) {
    // No fit, no grid: the model's noise at the start's spans.
    std::vector<double> tuned;
    add(search.run("tuned", search.base, theta, &tuned));
    best_row = 1;
  } else {
    for (double b : options.baselines)
      for (double w : options.windows)
        consider("grid", w, b, start.observation_window);
    if (best_row == 0) {
      // The tune fails only when every candidate did.
      for (const Candidate& c : result.table)
        if (!c.failed.empty()) throw SolverError("every candidate failed; the first: " + c.failed);
      throw_nothing_fits(search, result.skipped, shortest, short_fit);
    }
  }
  if (options.refine && start.model == FilterModel::Circle) {
    const double w0 = result.table[best_row].window.value,
                 b0 = result.table[best_row].baseline.value;
    for (double w : around(options.windows, w0))
      consider("refine", w, b0, start.observation_window);
    for (double b : around(options.baselines, b0))
      consider("refine", w0, b, start.observation_window);
  }
  if (options.objective == Objective::Prediction && start.model == FilterModel::Circle) {
    // The predictor's observation window at the best spans: it does not
    // change the filter, only what the objective scores.
    const double w0 = result.table[best_row].window.value,
                 b0 = result.table[best_row].baseline.value;
    for (double o : options.observation_windows)
      consider("observe", w0, b0, SampleSpan{o, true});
  }

  // The starting config was scored on the same held-out pieces (untuned, so
  // its score there is its score on all of them): a tune that does not beat
  // it writes the start, not a worse config.
  const Candidate& best_tuned = result.table[best_row];
  result.bounds = best_tuned.bounds;
  result.warnings = best_tuned.warnings;
  result.best = best_row;
  // With the likelihood, by more than chance: the likelihood-ratio test's
  // 95% threshold, 1.92 per the pieces' rows (a mean per row). Measured on
  // 16 simulated eights held out: the two tunes that won by less than that
  // were 1.6% and 2.1% worse than the start, and now keep it (README).
  double margin = 0;
  if (options.objective == Objective::Likelihood) {
    std::size_t rows = 0;
    for (const PositionLog* p : search.pieces)
      rows += p->rows.size();
    margin = 1.92 / static_cast<double>(std::max<std::size_t>(rows, 1));
  }
  result.kept_start = !(best_tuned.held_out < result.table[0].held_out - margin);
  result.chosen = result.kept_start ? 0 : best_row;
  if (result.kept_start) {
    result.settings = start;
    result.settings.fit_source = FitSource::Measurements;  // as it was scored
  } else {
    result.settings = best_tuned.settings;
    result.settings.gate = start.gate;  // the bank tuned without it; kept as the user set it
  }

  result.r_from_estimate = search.r_from_estimate;
  if (search.r_from_estimate && search.noiseless)
    result.warnings.push_back(
        "the positions look noiseless: a log's noise estimate is at its floor (0.1 mm), so R "
        "is that floor and the filter follows the positions; give R (--sigma) if they are not");
  truth_rmse(logs, search.base, result.table[result.chosen].settings, result);
  return result;
}

}  // namespace tsp::tuning
