#include "evaluation/report_json.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

namespace tsp::eval {

namespace {

using nlohmann::json;

json stats_json(const ErrorStats& s) {
  return {{"count", s.count}, {"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median},
          {"p5", s.p5},       {"p95", s.p95},   {"max", s.max}};
}

json position_json(const PositionErrors& e) {
  return {{"norm", stats_json(e.norm)},
          {"east", stats_json(e.east)},
          {"north", stats_json(e.north)},
          {"bias", {e.bias.x(), e.bias.y()}}};
}

json chi_square_json(const std::optional<ChiSquareTest>& c) {
  if (!c) return nullptr;
  return {{"count", c->count},
          {"dof", c->dof},
          {"confidence", c->confidence},
          {"mean", c->mean},
          {"interval", {c->lower, c->upper}},
          {"fraction_inside", c->fraction_inside},
          {"mean_interval", {c->mean_lower, c->mean_upper}},
          {"mean_inside", c->mean_inside}};
}

json acf_json(const std::optional<Autocorrelation>& a) {
  if (!a) return nullptr;
  return {{"n", a->n}, {"band", a->band}, {"rho", a->rho}, {"outside", a->outside}};
}

json coverage_json(const std::optional<PredictionCoverage>& c) {
  if (!c) return nullptr;
  return {{"count", c->count},
          {"ellipse_nees", c->ellipse},
          {"inside", c->inside},
          {"nees", chi_square_json(c->nees)}};
}

json horizon_json(const HorizonScore& score, bool against_truth) {
  const HorizonErrors& h = score.errors;
  json hj = {{"horizon", h.horizon},
             {"against", against_truth ? "truth" : "measurements"},
             {"count", h.norm.count},
             {"unmatched", score.unmatched},
             {"error", stats_json(h.norm)}};
  if (h.along.count) {
    hj["along_track"] = stats_json(h.along);
    hj["along_track_bias"] = h.along_bias;
    hj["cross_track"] = stats_json(h.cross);
  }
  if (!against_truth) {
    // A measurement's noise adds trace(R) to the mean squared error.
    hj["measurement_noise_ms"] = score.noise;
    hj["rmse_noise_removed"] = std::sqrt(std::max(0.0, h.norm.rmse * h.norm.rmse - score.noise));
  }
  hj["coverage"] = coverage_json(score.coverage);
  return hj;
}

json miss_json(const MissStats& m) {
  return {{"reachable", m.reachable}, {"miss", m.miss ? stats_json(*m.miss) : json(nullptr)}};
}

json interception_json(const InterceptionReport& i) {
  json j = miss_json(i.all);
  j["interceptor"] = i.interceptor;
  j["speed"] = i.speed;
  j["decisions"] = i.decisions.size();
  json by_source = json::array();
  for (const auto& [source, m] : i.by_source) {
    json sj = miss_json(m);
    sj["source"] = to_string(source);
    by_source.push_back(sj);
  }
  j["by_source"] = by_source;
  return j;
}

json run_json(const RunReport& r, const std::filesystem::path& dir, const std::string& log,
              const std::string& truth_source) {
  const StatusCounts& c = r.counts;
  json j;
  j["name"] = r.name;
  j["folder"] = dir.string();
  j["log"] = log;
  j["truth"] = truth_source.empty() ? json(nullptr) : json(truth_source);
  j["rows"] = {{"all", c.rows},    {"updated", c.updated}, {"predicted", c.predicted},
               {"gated", c.gated}, {"reset", c.reset},     {"lost", c.lost}};
  j["resets"] = {{"first-fix", c.reset_first_fix},
                 {"gap", c.reset_gap},
                 {"gated", c.reset_gated},
                 {"numerical", c.reset_numerical}};
  j["matched"] = r.matched;
  j["unmatched"] = r.unmatched;
  if (r.track) {
    j["filtered"] = position_json(r.track->filtered);
    if (r.track->raw.norm.count)
      j["raw"] = position_json(r.track->raw);
    else
      j["raw"] = nullptr;
    j["ratio"] = std::isfinite(r.track->ratio) ? json(r.track->ratio) : json(nullptr);
  }
  if (r.smoothed) {  // only for a run with smoothed.csv
    j["smoothed"] = position_json(*r.smoothed);
    j["smoothed_ratio"] = std::isfinite(r.smoothed_ratio) ? json(r.smoothed_ratio) : json(nullptr);
  }
  json horizons = json::array();
  for (const HorizonScore& h : r.horizons)
    horizons.push_back(horizon_json(h, r.horizons_against_truth));
  j["horizons"] = horizons;
  json by_source = json::array();
  for (const auto& [source, h] : r.horizons_by_source) {
    json hj = horizon_json(h, r.horizons_against_truth);
    hj["source"] = to_string(source);
    by_source.push_back(hj);
  }
  j["horizons_by_source"] = by_source;
  if (r.intercept && r.horizons_against_truth)
    j["intercept"] = {{"horizon", r.intercept->horizon}, {"error", stats_json(r.intercept->norm)}};
  else
    j["intercept"] = nullptr;
  j["nees"] = chi_square_json(r.nees);
  j["nis"] = chi_square_json(r.nis);
  j["innovation_autocorrelation"] = {{"east", acf_json(r.innovation_east)},
                                     {"north", acf_json(r.innovation_north)}};
  j["scored_from_t"] = std::isfinite(r.scored_from) ? json(r.scored_from) : json(nullptr);
  j["rows_before_from_t"] = r.rows_before_from;
  j["interception"] = r.interception ? interception_json(*r.interception) : json(nullptr);
  return j;
}

}  // namespace

std::string report_json(const std::vector<RunReport>& runs, const std::vector<RunSource>& sources,
                        const ReportSettings& settings, const std::vector<std::string>& outputs) {
  json list = json::array();
  for (std::size_t k = 0; k < runs.size(); ++k)
    list.push_back(run_json(runs[k], sources[k].folder, sources[k].log, sources[k].truth_source));
  json report = {{"tool", "tsp-report"},
                 {"time_offset", settings.association.time_offset},
                 {"max_dt", settings.association.max_dt},
                 {"association", to_string(settings.association.method)},
                 {"from_t", std::isfinite(settings.from_t) ? json(settings.from_t) : json(nullptr)},
                 {"runs", list}};
  if (!outputs.empty()) report["outputs"] = outputs;
  return report.dump(2) + "\n";
}

}  // namespace tsp::eval
