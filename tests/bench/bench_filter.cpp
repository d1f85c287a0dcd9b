// Throughput of the filter's pieces on a 1,000,000-sample log (items/s =
// samples or rows per second). Not a test: nothing here passes or fails.
//
//   build-bench/tests/bench/bench_filter                 # 5 repetitions, medians
//   build-bench/tests/bench/bench_filter --benchmark_repetitions=1 --benchmark_filter=Core
//
// The log is simulated once, in memory, the way
//   tsp-simulate --rate 20 --duration 50000 --sigma 0.5 --dropout 0.01
// makes it (Gerono figure of eight), then written to CSV text and parsed back
// exactly as tsp-filter would read it. scripts/bench runs this and the
// end-to-end timing of tsp-filter.
//
// BM_TrackerCore_UzhFpv runs only when the real-data file named by the
// compile definition TSP_BENCH_UZH_FPV_CSV exists (it lives outside the
// checkout); otherwise it is not registered and a note says so.

#include <benchmark/benchmark.h>
#include <ceres/jet.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "core/measurement.hpp"
#include "filter/model_bank.hpp"
#include "filter/process_noise.hpp"
#include "filter/settings.hpp"
#include "filter/tracker.hpp"
#include "io/position_log_reader.hpp"
#include "models/circle_fit.hpp"
#include "pipeline/filter_run.hpp"
#include "prediction/predictor.hpp"
#include "run/run_writer.hpp"
#include "simulate/scenario.hpp"
#include "tuning/replay.hpp"

#ifndef TSP_BENCH_UZH_FPV_CSV
#define TSP_BENCH_UZH_FPV_CSV ""
#endif

namespace {

constexpr double kSamples = 1'000'000;

/// The simulated log, made once and shared by every benchmark.
struct SimLog {
  std::string csv;
  tsp::PositionLog log;
  tsp::FilterSettings settings;  // the defaults tsp-filter uses
  tsp::ResolvedSettings resolved;
};

const SimLog& sim_log() {
  static const SimLog data = [] {
    tsp::sim::Scenario s;
    s.shape = tsp::sim::Shape::Gerono;
    s.rate = 20.0;
    s.duration = kSamples / s.rate;  // 50,000 s
    s.sigma = 0.5;
    s.dropout = 0.01;
    s.seed = 1;
    SimLog d;
    d.csv = tsp::sim::to_csv(s, tsp::sim::simulate(s), "bench_filter");
    d.log = tsp::parse_position_log(d.csv, "bench_filter (simulated)");
    d.resolved = tsp::resolve(d.settings, d.log);
    return d;
  }();
  return data;
}

/// The real trajectory tiled up to about 1M samples, noise added.
struct RealLog {
  tsp::PositionLog log;
  tsp::ResolvedSettings resolved;
};

const RealLog& uzh_fpv_log() {
  static const RealLog data = [] {
    tsp::ColumnMap map;  // std::string(...): GCC 12 warns falsely on assigning short literals
    map.pe = std::string("tx");
    map.pn = std::string("ty");
    map.pu = std::string("tz");
    map.ignore = {"qx", "qy", "qz", "qw"};
    const tsp::PositionLog one = tsp::read_position_log(TSP_BENCH_UZH_FPV_CSV, map);
    const std::vector<tsp::Measurement>& src = one.rows;
    // Copies alternate forward and backward in space (time always runs
    // forward), so the tiles join without a jump in position.
    const double span = src.back().t - src.front().t;
    const double step = span / static_cast<double>(src.size() - 1);
    std::mt19937_64 rng(20240611);
    std::normal_distribution<double> noise(0.0, 0.3);  // [m] per axis
    RealLog d;
    d.log.path = "uzh-fpv tiled";
    d.log.rows.reserve(static_cast<std::size_t>(kSamples) + src.size());
    for (std::size_t tile = 0; d.log.rows.size() < static_cast<std::size_t>(kSamples); ++tile) {
      const double t0 = static_cast<double>(tile) * (span + step);
      for (std::size_t i = 0; i < src.size(); ++i) {
        const std::size_t j = tile % 2 == 0 ? i : src.size() - 1 - i;
        tsp::Measurement m;
        // Backward tiles reuse the forward intervals, mirrored.
        m.t = t0 + (tile % 2 == 0 ? src[i].t - src.front().t : src.back().t - src[j].t);
        const double ne = noise(rng), nn = noise(rng);  // in this order, every compiler
        m.z = src[j].z + tsp::Vec2(ne, nn);
        d.log.rows.push_back(m);
      }
    }
    d.resolved = tsp::resolve(tsp::FilterSettings{}, d.log);
    return d;
  }();
  return data;
}

void set_items(benchmark::State& state, std::size_t per_iteration) {
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(per_iteration));
}

// The rotation fit alone: push + input for every measured position.
void BM_CircleFit(benchmark::State& state) {
  const SimLog& d = sim_log();
  std::size_t pushed = 0;
  for (auto _ : state) {
    tsp::CircleFit<double> fit(d.resolved.fit);
    pushed = 0;
    for (const tsp::Measurement& m : d.log.rows) {
      if (!m.has_position) continue;
      fit.push(m.t, m.z);
      tsp::MotionInput<double> u = fit.input();
      benchmark::DoNotOptimize(u);
      ++pushed;
    }
  }
  set_items(state, pushed);
}

// The core loop: Tracker::step (EKF + rotation fit) over every row.
void BM_TrackerCore_on(benchmark::State& state, const tsp::PositionLog& log,
                       const tsp::ResolvedSettings& rs) {
  tsp::TrackStats stats;
  for (auto _ : state) {
    tsp::Tracker<double> tracker(rs, tsp::NoiseModel<double>::from(rs.settings));
    for (const tsp::Measurement& m : log.rows) {
      const tsp::TrackPoint<double>& p = tracker.step(m);
      benchmark::DoNotOptimize(p.belief.x.x());
    }
    stats = tracker.stats();
  }
  set_items(state, log.rows.size());
  // What the run did, to tell a fast run from one that lost the track.
  const double rows = static_cast<double>(stats.rows);
  state.counters["updated"] = static_cast<double>(stats.updated) / rows;
  state.counters["circle"] = static_cast<double>(stats.circle) / rows;
  state.counters["resets"] = static_cast<double>(stats.resets_first + stats.resets_gap +
                                                 stats.resets_gated + stats.resets_numerical);
}

void BM_TrackerCore(benchmark::State& state) {
  const SimLog& d = sim_log();
  BM_TrackerCore_on(state, d.log, d.resolved);
}

void BM_TrackerCore_UzhFpv(benchmark::State& state) {
  const RealLog& d = uzh_fpv_log();
  BM_TrackerCore_on(state, d.log, d.resolved);
}

// The model bank's Tracker over the same rows (tsp-filter --model cv, ctrv, imm).
void BM_ModelBank(benchmark::State& state, tsp::FilterModel model) {
  const SimLog& d = sim_log();
  tsp::ResolvedSettings rs = d.resolved;
  rs.settings.model = model;
  for (auto _ : state)
    tsp::with_tracker(rs, tsp::NoiseModel<double>::from(rs.settings), [&](auto& tracker) {
      for (const tsp::Measurement& m : d.log.rows)
        benchmark::DoNotOptimize(tracker.step(m).belief.x.x());
    });
  set_items(state, d.log.rows.size());
}

// Tracker + the paper's predictor at the default horizons, without the
// other predictors of auto, their record of errors, or any text.
void BM_TrackerPlusPredictor(benchmark::State& state) {
  const SimLog& d = sim_log();
  const tsp::ResolvedSettings& rs = d.resolved;
  const tsp::FilterSettings& s = rs.settings;
  const auto every = static_cast<std::size_t>(s.predict_every);
  std::size_t predictions = 0;
  for (auto _ : state) {
    tsp::Tracker<double> tracker(rs, tsp::NoiseModel<double>::from(s));
    tsp::Predictor<double> predictor(rs.observer);
    std::size_t updates_seen = 0;
    predictions = 0;
    for (const tsp::Measurement& m : d.log.rows) {
      const tsp::TrackPoint<double>& p = tracker.step(m);
      if (p.status == tsp::TrackStatus::Reset) predictor.reset();
      if (p.status != tsp::TrackStatus::Updated && p.status != tsp::TrackStatus::Reset) continue;
      predictor.observe(p.t, p.belief.x);
      const tsp::MotionInput<double> u = predictor.input();
      if (u.kind != tsp::MotionKind::Still && updates_seen++ % every == 0) {
        for (double h : s.horizons) {
          tsp::Vec2 x = predictor.predict(u, h);
          benchmark::DoNotOptimize(x);
          ++predictions;
        }
      }
    }
  }
  set_items(state, d.log.rows.size());
  state.counters["predictions"] = static_cast<double>(predictions);
}

// Everything tsp-filter does but reading and writing files: the run and the
// text of track.csv and predictions.csv.
void BM_RunFilter(benchmark::State& state, tsp::RunThreads threads) {
  const SimLog& d = sim_log();
  std::size_t bytes = 0;
  // Sinks that only count: the text is made in 1 MB chunks as tsp-filter
  // makes it, without the file writes.
  for (auto _ : state) {
    bytes = 0;
    tsp::RunCsvWriter files([&](std::string_view t) { bytes += t.size(); },
                            [&](std::string_view t) { bytes += t.size(); });
    tsp::FilterRun run = tsp::run_filter(d.log, d.settings, &files, {}, threads);
    files.finish();
    benchmark::DoNotOptimize(run.predictions);
  }
  set_items(state, d.log.rows.size());
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(bytes));  // bytes of text made
}

// The process-noise match of the default run (`--q auto`): a few filter
// passes over 8 blocks of the log (items/s = the log's rows per second of
// matching, so the figure compares with BM_RunFilter's directly).
void BM_MatchProcessNoise(benchmark::State& state) {
  const SimLog& d = sim_log();
  tsp::ProcessNoiseMatch m;
  for (auto _ : state) {
    m = tsp::match_process_noise(d.log, d.resolved);
    benchmark::DoNotOptimize(m.q);
  }
  set_items(state, d.log.rows.size());
  state.counters["passes"] = m.passes;
}

// tsp-tune's inner loop: the EKF replayed over a recorded trace (the fit's
// decisions fixed), in double and on the one-slot Jet of the default tune
// (isotropic Q); rows/s.
template <typename T>
void BM_Replay(benchmark::State& state) {
  const SimLog& d = sim_log();
  static const tsp::tuning::MotionTrace trace = [&] {
    tsp::ResolvedSettings rs = d.resolved;
    rs.settings.fit_source = tsp::FitSource::Measurements;
    return tsp::tuning::record_motion(d.log, rs);
  }();
  tsp::NoiseModel<T> noise = tsp::NoiseModel<T>::from(d.settings);
  if constexpr (!std::is_same_v<T, double>) noise.Q(0, 0).v[0] = noise.Q(1, 1).v[0] = 1.0;
  for (auto _ : state) {
    const tsp::tuning::RunScores<T> s = tsp::tuning::replay(d.log, trace, noise);
    benchmark::DoNotOptimize(s.nll);
  }
  set_items(state, d.log.rows.size());
}

// Parsing the log's CSV text (rows/s; bytes/s of input).
void BM_ParseLog(benchmark::State& state) {
  const SimLog& d = sim_log();
  for (auto _ : state) {
    tsp::PositionLog log = tsp::parse_position_log(d.csv, "bench_filter (simulated)");
    benchmark::DoNotOptimize(log.rows.data());
  }
  set_items(state, d.log.rows.size());
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(d.csv.size()));
}

void register_all() {
  for (auto* b : {
           benchmark::RegisterBenchmark("BM_CircleFit", BM_CircleFit),
           benchmark::RegisterBenchmark("BM_TrackerCore", BM_TrackerCore),
           benchmark::RegisterBenchmark("BM_ModelBank/cv", BM_ModelBank, tsp::FilterModel::Cv),
           benchmark::RegisterBenchmark("BM_ModelBank/ctrv", BM_ModelBank, tsp::FilterModel::Ctrv),
           benchmark::RegisterBenchmark("BM_ModelBank/imm", BM_ModelBank, tsp::FilterModel::Imm),
           benchmark::RegisterBenchmark("BM_TrackerPlusPredictor", BM_TrackerPlusPredictor),
           benchmark::RegisterBenchmark("BM_MatchProcessNoise", BM_MatchProcessNoise),
           benchmark::RegisterBenchmark("BM_Replay/double", BM_Replay<double>),
           benchmark::RegisterBenchmark("BM_Replay/jet1", BM_Replay<ceres::Jet<double, 1>>),
       })
    b->Unit(benchmark::kMillisecond);
  // On more than one thread: rates by the wall clock, not the caller's CPU.
  for (auto* b : {
           benchmark::RegisterBenchmark("BM_RunFilter", BM_RunFilter, tsp::RunThreads::Auto),
           benchmark::RegisterBenchmark("BM_RunFilter/one_thread", BM_RunFilter,
                                        tsp::RunThreads::One),
           benchmark::RegisterBenchmark("BM_ParseLog", BM_ParseLog),
       })
    b->Unit(benchmark::kMillisecond)->UseRealTime();

  const std::string real = TSP_BENCH_UZH_FPV_CSV;
  std::error_code ec;
  if (!real.empty() && std::filesystem::is_regular_file(real, ec)) {
    benchmark::RegisterBenchmark("BM_TrackerCore_UzhFpv", BM_TrackerCore_UzhFpv)
        ->Unit(benchmark::kMillisecond);
  } else {
    std::fprintf(stderr, "bench_filter: BM_TrackerCore_UzhFpv skipped: no file %s\n",
                 real.empty() ? "(none configured)" : real.c_str());
  }
}

}  // namespace

// Medians by default: 5 repetitions, aggregates only. Flags given on the
// command line come later and so win (e.g. --benchmark_repetitions=1).
int main(int argc, char** argv) {
  std::vector<char*> args{argv[0]};
  std::string reps = "--benchmark_repetitions=5";
  std::string aggregates = "--benchmark_report_aggregates_only=true";
  args.push_back(reps.data());
  args.push_back(aggregates.data());
  for (int i = 1; i < argc; ++i)
    args.push_back(argv[i]);
  int n = static_cast<int>(args.size());
  args.push_back(nullptr);

  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
  register_all();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
