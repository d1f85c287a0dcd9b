#include "run/run_writer.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>
#include <utility>

#include "run/predictions_csv.hpp"
#include "run/track_csv.hpp"

namespace tsp {

namespace {
constexpr std::size_t kChunk = 1 << 20;
constexpr std::size_t kBatch = 1 << 13;  // rows handed over at a time
}  // namespace

RunCsvWriter::RunCsvWriter(Sink track, Sink predictions, FilterModel model)
    : track_sink_(std::move(track)),
      predictions_sink_(std::move(predictions)),
      track_(kChunk + 4096),
      predictions_(kChunk + 4096) {
  track_.header(track_header(model));
  predictions_.header(kPredictionColumns);
  filling_.track.reserve(kBatch);
  filling_.predictions.reserve(4 * kBatch);
  worker_ = std::thread([this] { work(); });
}

RunCsvWriter::~RunCsvWriter() {
  {
    std::unique_lock<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  worker_.join();
}

void RunCsvWriter::track(const TrackPoint<double>& p) {
  filling_.track.push_back(p);
  if (filling_.track.size() >= kBatch) hand_over(false);
}

void RunCsvWriter::prediction(const Prediction& p) {
  filling_.predictions.push_back(p);
  // Many horizons make many predictions a row: the batch is bounded by them
  // too, so that memory follows the rows, not the horizons (1000 horizons
  // held 8192 rows' 8 M predictions, 2 GB).
  if (filling_.predictions.size() >= 4 * kBatch) hand_over(false);
}

void RunCsvWriter::hand_over(bool last) {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait(lock, [this] { return !busy_; });
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  std::swap(filling_, working_);
  filling_.track.clear();
  filling_.predictions.clear();
  busy_ = true;
  last_ = last;
  lock.unlock();
  cv_.notify_all();
}

void RunCsvWriter::finish() {
  hand_over(true);
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait(lock, [this] { return !busy_; });
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

void RunCsvWriter::work() {
  for (;;) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [this] { return busy_ || stop_; });
    if (!busy_) return;  // stopped
    const bool last = last_;
    lock.unlock();
    try {
      for (const TrackPoint<double>& p : working_.track) {
        write_track_row(track_, p);
        if (track_.size() > kChunk) {
          track_sink_(track_.view());
          track_.clear();
        }
      }
      for (const Prediction& p : working_.predictions) {
        write_prediction_row(predictions_, p);
        if (predictions_.size() > kChunk) {
          predictions_sink_(predictions_.view());
          predictions_.clear();
        }
      }
      if (last) {
        track_sink_(track_.view());
        predictions_sink_(predictions_.view());
        track_.clear();
        predictions_.clear();
      }
    } catch (...) {
      lock.lock();
      error_ = std::current_exception();
      lock.unlock();
    }
    lock.lock();
    busy_ = false;
    lock.unlock();
    cv_.notify_all();
  }
}

RunText run_filter_text(const PositionLog& log, const FilterSettings& settings,
                        RunThreads threads) {
  RunText r;
  RunCsvWriter files([&](std::string_view t) { r.track_csv += t; },
                     [&](std::string_view t) { r.predictions_csv += t; }, settings.model);
  r.run = run_filter(log, settings, &files, {}, threads);
  files.finish();
  return r;
}

std::string summary_json(const std::string& log_path, const PositionLog& log, const FilterRun& run,
                         double seconds) {
  using nlohmann::json;
  const TrackStats& st = run.stats;
  const ResolvedSettings& rs = run.resolved;
  json j;
  j["tool"] = "tsp-filter";
  // Absolute, so that tsp-report finds the log from any folder.
  j["input"] = std::filesystem::absolute(log_path).lexically_normal().string();
  j["rows"] = log.rows.size();
  // What the reader said of the log (its format, unit, turn, dropped rows):
  // the same lines tsp-filter prints, for scripts that read this instead.
  j["reading"] = log.notes;
  // A latitude/longitude log's local frame, so that the track's metres convert back.
  if (log.geodetic_origin.size() == 3)
    j["origin"] = {{"lat", log.geodetic_origin[0]},
                   {"lon", log.geodetic_origin[1]},
                   {"alt", log.geodetic_origin[2]},
                   {"frame", "local east-north-up, WGS84 (GeographicLib LocalCartesian)"}};
  j["time"] = {{"start", log.rows.front().t},
               {"end", log.rows.back().t},
               {"median_interval", rs.median_dt},
               {"longest_interval", run.longest_gap}};
  j["gaps"] = {{"rows_without_measurement", run.gap_rows},
               {"intervals_over_1.5x_median", run.time_gaps}};
  j["status"] = {
      {"updated", st.updated},
      {"predicted", st.predicted},
      {"gated", st.gated},
      {"lost", st.lost},
      {"reset", st.resets_first + st.resets_gap + st.resets_gated + st.resets_numerical}};
  j["resets"] = {{"first-fix", st.resets_first},
                 {"gap", st.resets_gap},
                 {"gated", st.resets_gated},
                 {"numerical", st.resets_numerical}};
  {
    // The gates as the run applied them, and the fixes each rejected.
    const GateSettings& g = rs.settings.gate;
    json gates = {
        {"nis_threshold", g.threshold()},
        {"probability", g.nis > 0 ? 0.0 : g.probability},
        {"widened_by_median_of", g.widens() ? g.window : 0},
        {"max_speed", g.max_speed},
        {"rejected",
         {{"nis", st.rejected_nis}, {"speed", st.rejected_speed}, {"fence", st.rejected_fence}}}};
    gates["geofence"] =
        g.fence.on ? json{g.fence.min.x(), g.fence.min.y(), g.fence.max.x(), g.fence.max.y()}
                   : json(nullptr);
    j["gates"] = gates;
  }
  switch (rs.settings.model) {
    case FilterModel::Circle:
      j["model_use"] = {{"circle", st.circle}, {"straight", st.straight}, {"still", st.still}};
      break;
    case FilterModel::Cv:
      j["model_use"] = {{"cv", st.cv}};
      break;
    case FilterModel::Ctrv:
      j["model_use"] = {{"ctrv", st.ctrv}};
      break;
    case FilterModel::Imm:  // the more probable mode after each step
      j["model_use"] = {{"cv", st.cv}, {"ct", st.ct}};
      break;
  }
  if (rs.settings.model != FilterModel::Circle) j["model"] = to_string(rs.settings.model);
  j["resolved"] = {{"fit_window_pairs", rs.fit.window},
                   {"baseline_samples", rs.fit.baseline},
                   {"observation_window_pairs", rs.observer.window},
                   {"predictor_baseline_samples", rs.observer.baseline},
                   {"speed_from_column", rs.speed_from_column}};
  {
    // Where R came from, and what the log's positions say of their noise.
    json noise = {{"source", to_string(rs.noise_source)},
                  {"r_ee", rs.settings.R(0, 0)},
                  {"r_en", rs.settings.R(0, 1)},
                  {"r_nn", rs.settings.R(1, 1)}};
    if (rs.noise_source == NoiseSource::Estimated || rs.noise_source == NoiseSource::Default) {
      noise["estimate"] = {{"sigma_e", rs.noise.sigma.x()},
                           {"sigma_n", rs.noise.sigma.y()},
                           {"differences", rs.noise.differences}};
    }
    j["measurement_noise"] = noise;
    // Where Q (or q-accel) came from, and how the match went.
    json process = {{"source", to_string(rs.process_noise_source)}};
    if (rs.settings.model == FilterModel::Circle) {
      process["q_ee"] = rs.settings.Q(0, 0);
      process["q_en"] = rs.settings.Q(0, 1);
      process["q_nn"] = rs.settings.Q(1, 1);
    } else {
      process["q_accel"] = rs.settings.q_accel;
    }
    if (rs.process_noise_source == ProcessNoiseSource::Matched)
      process["match"] = {{"median_nis", rs.process_noise.median_nis},
                          {"innovations", rs.process_noise.innovations},
                          {"passes", rs.process_noise.passes},
                          {"at_bound", rs.process_noise.at_bound < 0   ? "lower"
                                       : rs.process_noise.at_bound > 0 ? "upper"
                                                                       : "none"}};
    j["process_noise"] = process;
  }
  j["warnings"] = rs.warnings;
  j["predictions"] = run.predictions;
  j["predictor"] = rs.settings.predictor;
  json by_source = json::array();
  for (std::size_t k = 0; k < rs.settings.horizons.size(); ++k) {
    json counts = json::object();
    for (std::size_t s = 0; s < 4; ++s)
      if (const std::size_t c = run.predictions_by_source[k][s])
        counts[to_string(static_cast<PredictorKind>(s))] = c;
    by_source.push_back({{"horizon", rs.settings.horizons[k]}, {"rows", counts}});
  }
  j["predictions_by_source"] = by_source;
  if (run.has_truth) {
    j["truth"] = {{"filtered_rmse", run.truth.filtered_rmse},
                  {"raw_rmse", run.truth.raw_rmse},
                  {"ratio", run.truth.ratio()},
                  {"filtered_count", run.truth.filtered_count},
                  {"raw_count", run.truth.raw_count}};
    json horizons = json::array();
    for (std::size_t k = 0; k < rs.settings.horizons.size(); ++k)
      horizons.push_back({{"horizon", rs.settings.horizons[k]},
                          {"rmse", run.truth.prediction_rmse[k]},
                          {"count", run.truth.prediction_count[k]}});
    j["truth"]["predictions"] = horizons;
  } else {
    j["truth"] = nullptr;
  }
  j["outputs"] = {"track.csv", "predictions.csv", "summary.json", "config.toml"};
  j["elapsed_seconds"] = seconds;
  return j.dump(2) + "\n";
}

}  // namespace tsp
