#include "evaluation/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <string_view>
#include <utility>

#include "core/error.hpp"
#include "io/csv_writer.hpp"

namespace tsp::eval {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const Vec2 kNoPosition(kNaN, kNaN);

// Seconds as people write them: 1.5, not 1.500000.
std::string seconds(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", t);
  return buf;
}

std::string track_name(const RunInput& in) {
  return (in.files.dir / "track.csv").string();
}

void check_track_matches_log(const RunInput& in) {
  const auto& track = in.files.track;
  const auto& rows = in.measurements;
  if (track.size() != rows.size())
    throw InputError(track_name(in), 0, 0,
                     std::to_string(track.size()) + " rows, but its log has " +
                         std::to_string(rows.size()) + ": not the log of this run");
  for (std::size_t i = 0; i < track.size(); ++i)
    if (std::abs(track[i].t - rows[i].t) > 1e-6 * std::max(1.0, std::abs(rows[i].t)))
      throw InputError(track_name(in), i + 2, 1,
                       "time differs from its log's row: not the log of this run");
  const auto& smoothed = in.files.smoothed;
  const std::string smoothed_name = (in.files.dir / kSmoothedFile).string();
  if (!smoothed.empty() && smoothed.size() != track.size())
    throw InputError(smoothed_name, 0, 0,
                     std::to_string(smoothed.size()) + " rows, but track.csv has " +
                         std::to_string(track.size()) + ": not the smoothed track of this run");
  for (std::size_t i = 0; i < smoothed.size(); ++i)
    if (std::abs(smoothed[i].t - track[i].t) > 1e-6 * std::max(1.0, std::abs(track[i].t)))
      throw InputError(smoothed_name, i + 2, 1, "time differs from track.csv's row");
}

// The smoothed track's errors at the rows of `a` (the track's association),
// beside the filtered track's at the rows where both have an estimate.
void evaluate_smoothed(const RunInput& in, const Association& a, RunReport& r) {
  const auto& track = in.files.track;
  const auto& smoothed = in.files.smoothed;
  std::vector<Vec2> est, est_truth, filtered;
  for (std::size_t k = 0; k < a.matched(); ++k) {
    const std::size_t i = a.index[k];
    if (!smoothed[i].has_estimate() || !track[i].has_estimate()) continue;
    est.push_back(smoothed[i].x);
    filtered.push_back(track[i].x);
    est_truth.push_back(a.truth[k]);
  }
  if (est.empty()) return;
  r.smoothed = position_errors(est, est_truth);
  const double forward = position_errors(filtered, est_truth).norm.rmse;
  r.smoothed_ratio = forward > 0 ? r.smoothed->norm.rmse / forward : kNaN;
}

void evaluate_track(const RunInput& in, const ReportSettings& settings, RunReport& r) {
  const auto& track = in.files.track;
  // Nearest pairs among the estimates only, as evo among the poses of its
  // trajectory: a row without an estimate would take a truth stamp from the
  // row beside it.
  const bool estimates_only = settings.association.method == AssociationMethod::Nearest;
  std::vector<double> times;
  std::vector<std::size_t> row_of;  // the track row of each time
  for (std::size_t i = 0; i < track.size(); ++i)
    if (!estimates_only || track[i].has_estimate()) {
      times.push_back(track[i].t);
      row_of.push_back(i);
    }
  Association a = associate(times, in.truth, settings.association);
  for (std::size_t& q : a.index)
    q = row_of[q];

  std::vector<Vec2> est, est_truth, raw, raw_truth;
  std::vector<double> nees_values;
  for (std::size_t k = 0; k < a.matched(); ++k) {
    const std::size_t i = a.index[k];
    StepError& s = r.steps[i];
    s.truth = a.truth[k];
    if (track[i].has_estimate()) {
      est.push_back(track[i].x);
      est_truth.push_back(a.truth[k]);
      s.nees = nees(track[i].x - a.truth[k], track[i].P);
      if (std::isfinite(s.nees)) nees_values.push_back(s.nees);
    }
    if (in.measurements[i].has_position) {
      raw.push_back(in.measurements[i].z);
      raw_truth.push_back(a.truth[k]);
    }
  }
  r.matched = est.size();
  // Rows with an estimate in no pair (nearest may pair a row twice).
  std::vector<bool> paired(track.size(), false);
  for (std::size_t i : a.index)
    paired[i] = true;
  for (std::size_t i = 0; i < track.size(); ++i)
    if (track[i].has_estimate() && !paired[i]) ++r.unmatched;
  if (est.empty() && a.matched() == 0)
    if (const std::string hint = no_match_hint(times, in.truth, settings.association);
        !hint.empty())
      throw InputError(track_name(in), 0, 0,
                       "no track row has truth within --max-dt although the spans overlap (track " +
                           seconds(track.front().t) + ".." + seconds(track.back().t) +
                           " s, truth " + seconds(in.truth.t.front()) + ".." +
                           seconds(in.truth.t.back()) + " s before the offset of " +
                           seconds(settings.association.time_offset) + " s): " + hint);
  if (est.empty())
    throw InputError(track_name(in), 0, 0,
                     "truth never overlaps the track in time (track " + seconds(track.front().t) +
                         ".." + seconds(track.back().t) + " s, truth " +
                         seconds(in.truth.t.front()) + ".." + seconds(in.truth.t.back()) +
                         " s before the offset of " + seconds(settings.association.time_offset) +
                         " s, --max-dt " + seconds(settings.association.max_dt) + " s)");
  const PositionErrors filtered = position_errors(est, est_truth);
  // A log of gap rows only has no raw error to compare with.
  r.track =
      track_errors(filtered, raw.empty() ? PositionErrors{} : position_errors(raw, raw_truth));
  if (!nees_values.empty()) r.nees = chi_square_test(nees_values, 2);
  if (!in.files.smoothed.empty()) evaluate_smoothed(in, a, r);
}

// What predictions are scored against: truth, or without it the later
// measurements, with the trace of their R.
struct Reference {
  const TimedPath* truth_path = nullptr;  // the run's truth, not a copy of it
  TimedPath measured;                     // without truth, the measurements
  std::vector<double> noise;              // trace(R) per sample, against measurements
  bool truth = true;
  const TimedPath& path() const { return truth ? *truth_path : measured; }
};

Reference prediction_reference(const RunInput& in) {
  Reference ref{&in.truth, {}, {}, !in.truth.t.empty()};
  if (!ref.truth)
    for (const Measurement& m : in.measurements)
      if (m.has_position) {
        ref.measured.t.push_back(m.t);
        ref.measured.p.push_back(m.z);
        ref.noise.push_back(m.R.trace());
      }
  return ref;
}

// Mean trace(R) of the measurements matched at `times`. Interpolation
// between two measurements averages their noise too; trace(R) of the nearer
// one is a close enough (upper) figure.
double matched_noise(const Association& a, const std::vector<double>& times, const Reference& ref) {
  const std::vector<double>& rt = ref.path().t;
  double noise = 0;
  for (std::size_t i : a.index) {
    const double t = times[i];
    std::size_t k =
        static_cast<std::size_t>(std::lower_bound(rt.begin(), rt.end(), t) - rt.begin());
    if (k == rt.size() || (k > 0 && t - rt[k - 1] < rt[k] - t)) --k;
    noise += ref.noise[k];
  }
  return noise / static_cast<double>(a.matched());
}

// The predictions `rows` at horizon h against the reference; none when no
// prediction matches it.
std::optional<HorizonScore> score_horizon(double h, const std::vector<const PredictionRow*>& rows,
                                          const Reference& ref,
                                          const AssociationSettings& association) {
  std::vector<double> times;
  times.reserve(rows.size());
  for (const PredictionRow* p : rows)
    times.push_back(p->t + h);
  Association a = associate(times, ref.path(), association);
  if (a.matched() == 0) return std::nullopt;
  HorizonScore score;
  std::vector<Vec2> predicted;
  std::vector<double> nees_values;
  predicted.reserve(a.matched());
  nees_values.reserve(a.matched());
  for (std::size_t k = 0; k < a.matched(); ++k) {
    const PredictionRow& p = *rows[a.index[k]];
    predicted.push_back(p.x);
    if (const double v = nees(p.x - a.truth[k], p.P); ref.truth && std::isfinite(v))
      nees_values.push_back(v);
  }
  // Against measurements there is no direction of travel: zero, in place.
  if (!ref.truth) {
    std::fill(a.direction.begin(), a.direction.end(), Vec2::Zero());
    score.noise = matched_noise(a, times, ref);
  }
  score.errors = horizon_errors(h, predicted, a.truth, a.direction);
  score.unmatched = a.unmatched;
  if (!nees_values.empty()) score.coverage = prediction_coverage(nees_values);
  return score;
}

void evaluate_predictions(const RunInput& in, const ReportSettings& settings, RunReport& r) {
  const Reference ref = prediction_reference(in);
  r.horizons_against_truth = ref.truth;
  // By horizon, then by predictor and horizon: each grouping counted first
  // and filled to its size, and let go before the next (4 M rows of
  // pointers grown by doubling were copied and held twice over).
  std::set<double> horizons;
  {
    std::map<double, std::vector<const PredictionRow*>> by_horizon;
    std::map<double, std::size_t> count;
    for (const PredictionRow& p : in.files.predictions)
      ++count[p.horizon];
    for (const auto& [h, n] : count)
      by_horizon[h].reserve(n);
    for (const PredictionRow& p : in.files.predictions)
      by_horizon[p.horizon].push_back(&p);
    for (const auto& [h, rows] : by_horizon) {
      horizons.insert(h);
      if (auto score = score_horizon(h, rows, ref, settings.association))
        r.horizons.push_back(std::move(*score));
    }
  }
  {
    using Key = std::pair<PredictorKind, double>;
    std::map<Key, std::vector<const PredictionRow*>> by_source;
    std::map<Key, std::size_t> count;
    for (const PredictionRow& p : in.files.predictions)
      ++count[{p.source, p.horizon}];
    for (const auto& [key, n] : count)
      by_source[key].reserve(n);
    for (const PredictionRow& p : in.files.predictions)
      by_source[{p.source, p.horizon}].push_back(&p);
    for (const auto& [key, rows] : by_source)
      if (auto score = score_horizon(key.second, rows, ref, settings.association))
        r.horizons_by_source.push_back({key.first, std::move(*score)});
  }
  if (in.files.predictions.empty()) return;
  double want = settings.intercept_horizon;
  if (std::isnan(want)) want = *horizons.rbegin();
  for (const HorizonScore& h : r.horizons)
    if (std::abs(h.errors.horizon - want) < 1e-9) r.intercept = h.errors;
  if (!r.intercept && !horizons.count(want)) {
    std::string have;
    for (const double h : horizons)
      have += (have.empty() ? "" : ", ") + seconds(h);
    throw InputError((in.files.dir / "predictions.csv").string(), 0, 0,
                     "no predictions at the interception horizon " + seconds(want) +
                         " s (the run predicts at " + have + ")");
  }
}

void evaluate_consistency(const RunInput& in, const ReportSettings& settings, RunReport& r) {
  std::vector<double> nis, e, n;
  for (const TrackRow& row : in.files.track) {
    if (std::isfinite(row.nis)) nis.push_back(row.nis);
    // Innovations of the accepted measurements, in order; rows between
    // them (predicted, gated) are skipped, so a lag counts updates.
    if (row.status == TrackStatus::Updated && row.innovation.allFinite()) {
      e.push_back(row.innovation.x());
      n.push_back(row.innovation.y());
    }
  }
  if (!nis.empty()) r.nis = chi_square_test(nis, 2);
  if (e.size() >= settings.max_lag + 2) {
    r.innovation_east = autocorrelation(e, settings.max_lag);
    r.innovation_north = autocorrelation(n, settings.max_lag);
  }
}

// The run from time `from` on: its track and log rows at t >= from and the
// predictions made then. Truth stays whole: truth at a time just after
// `from` is interpolated from the sample before it.
RunInput rows_from(const RunInput& in, double from) {
  RunInput out;
  out.name = in.name;
  out.truth = in.truth;
  out.files.dir = in.files.dir;
  const auto& track = in.files.track;
  const std::size_t first = static_cast<std::size_t>(
      std::find_if(track.begin(), track.end(), [&](const TrackRow& row) { return row.t >= from; }) -
      track.begin());
  if (first == track.size())
    throw InputError(track_name(in), 0, 0,
                     "--from-t " + seconds(from) + " s leaves no row to score (the track ends at " +
                         seconds(track.back().t) + " s)");
  out.files.track.assign(track.begin() + static_cast<std::ptrdiff_t>(first), track.end());
  out.measurements.assign(in.measurements.begin() + static_cast<std::ptrdiff_t>(first),
                          in.measurements.end());
  if (!in.files.smoothed.empty())
    out.files.smoothed.assign(in.files.smoothed.begin() + static_cast<std::ptrdiff_t>(first),
                              in.files.smoothed.end());
  for (const PredictionRow& p : in.files.predictions)
    if (p.t >= from) out.files.predictions.push_back(p);
  return out;
}

void pick_paths(const RunInput& in, const ReportSettings& settings, RunReport& r) {
  std::vector<double> instants;
  for (const PredictionRow& p : in.files.predictions)
    if (instants.empty() || p.t != instants.back()) instants.push_back(p.t);
  if (instants.empty() || settings.path_instants == 0) return;
  std::vector<double> chosen;
  for (std::size_t k = 0; k < settings.path_instants; ++k) {
    // Evenly spread, away from the ends where the fit is still filling.
    const std::size_t i = (2 * k + 1) * instants.size() / (2 * settings.path_instants);
    if (chosen.empty() || chosen.back() != instants[i]) chosen.push_back(instants[i]);
  }
  for (const PredictionRow& p : in.files.predictions)
    if (std::binary_search(chosen.begin(), chosen.end(), p.t)) r.paths.push_back(p);
}

}  // namespace

RunReport evaluate_run(const RunInput& whole, const ReportSettings& settings) {
  check_track_matches_log(whole);
  std::optional<RunInput> later;
  if (settings.from_t > -std::numeric_limits<double>::infinity())
    later = rows_from(whole, settings.from_t);
  const RunInput& in = later ? *later : whole;
  RunReport r;
  r.name = in.name;
  r.scored_from = settings.from_t;
  r.rows_before_from = whole.files.track.size() - in.files.track.size();
  std::vector<TrackStatus> status;
  std::vector<ResetCause> reset;
  for (const TrackRow& row : in.files.track) {
    status.push_back(row.status);
    reset.push_back(row.reset);
  }
  try {
    r.counts = count_statuses(status, reset);
  } catch (const std::invalid_argument& e) {
    throw InputError(track_name(in), 0, 0, e.what());
  }
  r.steps.resize(in.files.track.size());
  for (std::size_t i = 0; i < r.steps.size(); ++i) {
    const TrackRow& row = in.files.track[i];
    const Measurement& m = in.measurements[i];
    r.steps[i] = {row.t,
                  row.status,
                  row.has_estimate() ? row.x : kNoPosition,
                  kNoPosition,
                  m.has_position ? m.z : kNoPosition,
                  kNaN,
                  row.nis};
  }
  r.has_truth = !in.truth.t.empty();
  if (r.has_truth) evaluate_track(in, settings, r);
  evaluate_predictions(in, settings, r);
  evaluate_consistency(in, settings, r);
  pick_paths(in, settings, r);
  if (settings.interceptor)
    r.interception = evaluate_interception(in, *settings.interceptor, settings.association);
  return r;
}

// ------------------------------------------------------------------ tables

namespace {

constexpr int kDecimals = 6;

void stats_header(std::string& h, const std::string& prefix, bool with_mean = true) {
  for (const char* s : {"rmse", "mean", "median", "p95", "max"}) {
    if (!with_mean && std::string_view(s) == "mean") continue;
    h += "," + prefix + s;
  }
}

void stats_cells(CsvWriter& w, const std::optional<ErrorStats>& s, bool with_mean = true) {
  if (!s || s->count == 0) {
    for (int i = 0; i < (with_mean ? 5 : 4); ++i)
      w.exact(kNaN);
    return;
  }
  w.fixed(s->rmse, kDecimals);
  if (with_mean) w.fixed(s->mean, kDecimals);
  w.fixed(s->median, kDecimals);
  w.fixed(s->p95, kDecimals);
  w.fixed(s->max, kDecimals);
}

void number_or_empty(CsvWriter& w, const std::optional<double>& v) {
  w.fixed(v ? *v : kNaN, kDecimals);
}

void coverage_cells(CsvWriter& w, const std::optional<PredictionCoverage>& c) {
  for (double v : {c ? c->inside : kNaN, c ? c->nees.mean : kNaN, c ? c->nees.mean_lower : kNaN,
                   c ? c->nees.mean_upper : kNaN})
    w.fixed(v, kDecimals);
}

const char* against(const RunReport& r) {
  return r.horizons_against_truth ? "truth" : "measurements";
}

// reachable, miss_count, miss_mean, miss_median, miss_p95; empty without
// an interception.
void miss_cells(CsvWriter& w, const std::optional<MissStats>& m) {
  if (m)
    w.integer(static_cast<std::int64_t>(m->reachable));
  else
    w.exact(kNaN);
  const std::optional<ErrorStats> s = m ? m->miss : std::nullopt;
  if (s)
    w.integer(static_cast<std::int64_t>(s->count));
  else if (m)
    w.integer(0);
  else
    w.exact(kNaN);
  for (double v : {s ? s->mean : kNaN, s ? s->median : kNaN, s ? s->p95 : kNaN})
    w.fixed(v, kDecimals);
}

}  // namespace

std::string summary_csv(const std::vector<RunReport>& runs) {
  std::string h = "run,rows,matched,unmatched";
  for (const char* which : {"filtered_", "raw_"}) {
    stats_header(h, which);
    stats_header(h, std::string(which) + "e_");
    stats_header(h, std::string(which) + "n_");
  }
  h += ",ratio,nees_mean,nees_inside,nees_mean_inside,nis_mean,nis_inside,nis_mean_inside";
  h += ",acf_e_outside,acf_n_outside,intercept_horizon,intercept_count";
  stats_header(h, "intercept_");
  h += ",updated,predicted,gated,reset,lost";
  h += ",intercept_decisions,intercept_reachable,miss_count,miss_mean,miss_median,miss_p95";
  // Runs with a smoothed.csv add its errors at the end; without, the table
  // is as it was.
  const bool any_smoothed =
      std::any_of(runs.begin(), runs.end(), [](const RunReport& r) { return r.smoothed; });
  if (any_smoothed) {
    stats_header(h, "smoothed_");
    h += ",smoothed_ratio";
  }
  CsvWriter w;
  w.header(h);
  for (const RunReport& r : runs) {
    w.text(r.name);
    w.integer(static_cast<std::int64_t>(r.counts.rows));
    w.integer(static_cast<std::int64_t>(r.matched));
    w.integer(static_cast<std::int64_t>(r.unmatched));
    for (int k = 0; k < 2; ++k) {
      std::optional<PositionErrors> e;
      if (r.track) e = k == 0 ? r.track->filtered : r.track->raw;
      stats_cells(w, e ? std::optional(e->norm) : std::nullopt);
      stats_cells(w, e ? std::optional(e->east) : std::nullopt);
      stats_cells(w, e ? std::optional(e->north) : std::nullopt);
    }
    number_or_empty(w, r.track ? std::optional(r.track->ratio) : std::nullopt);
    for (const auto* c : {&r.nees, &r.nis}) {
      number_or_empty(w, *c ? std::optional((*c)->mean) : std::nullopt);
      number_or_empty(w, *c ? std::optional((*c)->fraction_inside) : std::nullopt);
      if (*c)
        w.integer((*c)->mean_inside ? 1 : 0);
      else
        w.exact(kNaN);
    }
    for (const auto* a : {&r.innovation_east, &r.innovation_north}) {
      if (*a)
        w.integer(static_cast<std::int64_t>((*a)->outside));
      else
        w.exact(kNaN);
    }
    // Final-point error at the interception horizon, against truth only:
    // against measurements it would mix in their noise.
    const bool intercept = r.intercept && r.horizons_against_truth;
    w.exact(intercept ? r.intercept->horizon : kNaN);
    if (intercept)
      w.integer(static_cast<std::int64_t>(r.intercept->norm.count));
    else
      w.exact(kNaN);
    stats_cells(w, intercept ? std::optional(r.intercept->norm) : std::nullopt);
    for (std::size_t c :
         {r.counts.updated, r.counts.predicted, r.counts.gated, r.counts.reset, r.counts.lost})
      w.integer(static_cast<std::int64_t>(c));
    if (r.interception)
      w.integer(static_cast<std::int64_t>(r.interception->decisions.size()));
    else
      w.exact(kNaN);
    miss_cells(w, r.interception ? std::optional(r.interception->all) : std::nullopt);
    if (any_smoothed) {
      stats_cells(w, r.smoothed ? std::optional(r.smoothed->norm) : std::nullopt);
      w.fixed(r.smoothed_ratio, kDecimals);
    }
    w.end_row();
  }
  return std::move(w.str());
}

std::string horizons_csv(const std::vector<RunReport>& runs) {
  CsvWriter w;
  w.header(
      "run,against,horizon,count,unmatched,rmse,mean,median,p5,p95,max,along_rmse,along_median,"
      "along_p95,along_bias,cross_rmse,cross_median,cross_p95,noise_ms,rmse_noise_removed,"
      "inside95,nees_mean,nees_lower,nees_upper");
  for (const RunReport& r : runs)
    for (const HorizonScore& score : r.horizons) {
      const HorizonErrors& h = score.errors;
      w.text(r.name);
      w.text(against(r));
      w.exact(h.horizon);
      w.integer(static_cast<std::int64_t>(h.norm.count));
      w.integer(static_cast<std::int64_t>(score.unmatched));
      for (double v : {h.norm.rmse, h.norm.mean, h.norm.median, h.norm.p5, h.norm.p95, h.norm.max})
        w.fixed(v, kDecimals);
      const bool split = h.along.count > 0;
      for (double v : {h.along.rmse, h.along.median, h.along.p95, h.along_bias, h.cross.rmse,
                       h.cross.median, h.cross.p95})
        w.fixed(split ? v : kNaN, kDecimals);
      if (r.horizons_against_truth) {
        w.exact(kNaN);
        w.exact(kNaN);
      } else {
        w.fixed(score.noise, kDecimals);
        w.fixed(std::sqrt(std::max(0.0, h.norm.rmse * h.norm.rmse - score.noise)), kDecimals);
      }
      coverage_cells(w, score.coverage);
      w.end_row();
    }
  return std::move(w.str());
}

std::string horizons_by_source_csv(const std::vector<RunReport>& runs) {
  CsvWriter w;
  w.header(
      "run,against,source,horizon,count,unmatched,rmse,median,p95,inside95,nees_mean,nees_lower,"
      "nees_upper");
  for (const RunReport& r : runs)
    for (const auto& [source, score] : r.horizons_by_source) {
      const ErrorStats& e = score.errors.norm;
      w.text(r.name);
      w.text(against(r));
      w.text(to_string(source));
      w.exact(score.errors.horizon);
      w.integer(static_cast<std::int64_t>(e.count));
      w.integer(static_cast<std::int64_t>(score.unmatched));
      for (double v : {e.rmse, e.median, e.p95})
        w.fixed(v, kDecimals);
      coverage_cells(w, score.coverage);
      w.end_row();
    }
  return std::move(w.str());
}

std::string interception_csv(const std::vector<RunReport>& runs) {
  CsvWriter w;
  w.header("run,t,h_star,aim_e,aim_n,miss,reachable,source");
  for (const RunReport& r : runs) {
    if (!r.interception) continue;
    for (const InterceptDecision& d : r.interception->decisions) {
      w.text(r.name);
      w.fixed(d.t, 6);
      for (double v : {d.hit ? d.hit->h : kNaN, d.hit ? d.hit->aim.x() : kNaN,
                       d.hit ? d.hit->aim.y() : kNaN, d.miss})
        w.fixed(v, kDecimals);
      w.integer(d.hit ? 1 : 0);
      w.text(d.hit ? to_string(d.source) : "");
      w.end_row();
    }
  }
  return std::move(w.str());
}

std::string interception_by_source_csv(const std::vector<RunReport>& runs) {
  CsvWriter w;
  w.header("run,source,reachable,miss_count,miss_mean,miss_median,miss_p95");
  for (const RunReport& r : runs) {
    if (!r.interception) continue;
    for (const auto& [source, m] : r.interception->by_source) {
      w.text(r.name);
      w.text(to_string(source));
      miss_cells(w, m);
      w.end_row();
    }
  }
  return std::move(w.str());
}

std::string errors_csv(const std::vector<RunReport>& runs) {
  // Room for the rows up front (~140 bytes each): grown by doubling, the
  // text was copied and zeroed again at every step.
  std::size_t bytes = 256;
  for (const RunReport& r : runs)
    bytes += r.steps.size() * (150 + r.name.size());
  CsvWriter w(bytes);
  w.header("run,t,status,pe,pn,truth_pe,truth_pn,err_e,err_n,err,raw_pe,raw_pn,raw_err,nees,nis");
  for (const RunReport& r : runs)
    for (const StepError& s : r.steps) {
      const Vec2 e = s.estimate - s.truth;
      w.text(r.name);
      w.fixed(s.t, 6);
      w.text(to_string(s.status));
      for (double v :
           {s.estimate.x(), s.estimate.y(), s.truth.x(), s.truth.y(), e.x(), e.y(), e.norm(),
            s.measurement.x(), s.measurement.y(), (s.measurement - s.truth).norm(), s.nees, s.nis})
        w.fixed(v, kDecimals);
      w.end_row();
    }
  // Moved out: str() is the writer's own buffer, and a copy of it was 140 MB at 1 M rows.
  return std::move(w.str());
}

std::string consistency_csv(const std::vector<RunReport>& runs) {
  CsvWriter w;
  w.header(
      "run,statistic,count,dof,confidence,mean,lower,upper,fraction_inside,mean_lower,mean_upper,"
      "mean_inside");
  for (const RunReport& r : runs)
    for (const auto& [name, c] : {std::pair{"nees", &r.nees}, std::pair{"nis", &r.nis}}) {
      if (!*c) continue;
      const ChiSquareTest& t = **c;
      w.text(r.name);
      w.text(name);
      w.integer(static_cast<std::int64_t>(t.count));
      w.exact(t.dof);
      w.exact(t.confidence);
      for (double v : {t.mean, t.lower, t.upper, t.fraction_inside, t.mean_lower, t.mean_upper})
        w.fixed(v, kDecimals);
      w.integer(t.mean_inside ? 1 : 0);
      w.end_row();
    }
  return std::move(w.str());
}

std::string autocorrelation_csv(const std::vector<RunReport>& runs) {
  CsvWriter w;
  w.header("run,axis,lag,rho,band,n");
  for (const RunReport& r : runs)
    for (const auto& [axis, a] :
         {std::pair{"east", &r.innovation_east}, std::pair{"north", &r.innovation_north}}) {
      if (!*a) continue;
      for (std::size_t k = 0; k < (*a)->rho.size(); ++k) {
        w.text(r.name);
        w.text(axis);
        w.integer(static_cast<std::int64_t>(k + 1));
        w.fixed((*a)->rho[k], kDecimals);
        w.fixed((*a)->band, kDecimals);
        w.integer(static_cast<std::int64_t>((*a)->n));
        w.end_row();
      }
    }
  return std::move(w.str());
}

namespace {
// printf into a string: the console summary's lines.
template <typename... Args>
void appendf(std::string& s, const char* format, Args... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, format, args...);
  s += buf;
}

// The predicted covariances against truth, a line per horizon.
void coverage_lines(std::string& s, const RunReport& r) {
  bool any = false;
  for (const HorizonScore& h : r.horizons)
    any = any || h.coverage;
  if (!any) return;
  s += "  predictions against truth: horizon, RMSE, truths inside the 95% ellipse, mean NEES (its "
       "95% interval; 2 expected)\n";
  for (const HorizonScore& h : r.horizons) {
    if (!h.coverage) continue;
    const PredictionCoverage& c = *h.coverage;
    appendf(s, "    %5g s  %7.3f m  %5.1f%%  %6.2f (%.2f..%.2f)\n", h.errors.horizon,
            h.errors.norm.rmse, 100 * c.inside, c.nees.mean, c.nees.mean_lower, c.nees.mean_upper);
  }
}

void interception_lines(std::string& s, const InterceptionReport& i) {
  const MissStats& m = i.all;
  appendf(s,
          "  interception (interceptor %s, %g m/s): %zu decisions, %zu reachable within the "
          "longest horizon\n",
          i.interceptor.c_str(), i.speed, i.decisions.size(), m.reachable);
  if (m.miss)
    appendf(s,
            "  miss at the aim point: %.3f m median, %.3f m p95, %.3f m mean (%zu against truth)\n",
            m.miss->median, m.miss->p95, m.miss->mean, m.miss->count);
  else if (m.reachable > 0)
    s += "  miss at the aim point: no truth at the meeting times\n";
}

}  // namespace

std::string console_summary(const std::vector<RunReport>& runs) {
  std::string s;
  for (const RunReport& r : runs) {
    appendf(
        s,
        "tsp-report: %s: %zu rows (%zu updated, %zu predicted, %zu gated, %zu reset, %zu lost)\n",
        r.name.c_str(), r.counts.rows, r.counts.updated, r.counts.predicted, r.counts.gated,
        r.counts.reset, r.counts.lost);
    if (std::isfinite(r.scored_from))
      appendf(s, "  scored from t = %g s: the %zu rows before it left out\n", r.scored_from,
              r.rows_before_from);
    if (r.track) {
      appendf(s, "  matched %zu estimates to truth, %zu unmatched\n", r.matched, r.unmatched);
      appendf(s, "  error: filtered %.3f m RMSE, raw %.3f m (filtered/raw %.2f)\n",
              r.track->filtered.norm.rmse, r.track->raw.norm.rmse, r.track->ratio);
      if (r.smoothed)
        appendf(s, "  smoothed (smoothed.csv): %.3f m RMSE (smoothed/filtered %.2f)\n",
                r.smoothed->norm.rmse, r.smoothed_ratio);
    } else {
      s += "  no truth: consistency from NIS only, predictions against measurements\n";
    }
    if (r.intercept && r.horizons_against_truth)
      appendf(s, "  final-point error at %g s: %.3f m RMSE, %.3f m median (%zu scored)\n",
              r.intercept->horizon, r.intercept->norm.rmse, r.intercept->norm.median,
              r.intercept->norm.count);
    for (const auto& [name, c] : {std::pair{"NEES", &r.nees}, std::pair{"NIS", &r.nis}})
      if (*c)
        appendf(s, "  %s mean %.2f (run interval %.2f..%.2f), %.1f%% inside %.3f..%.2f\n", name,
                (*c)->mean, (*c)->mean_lower, (*c)->mean_upper, 100 * (*c)->fraction_inside,
                (*c)->lower, (*c)->upper);
    coverage_lines(s, r);
    if (r.interception) interception_lines(s, *r.interception);
  }
  return s;
}

std::string paths_csv(const std::vector<RunReport>& runs) {
  CsvWriter w;
  // The covariance draws each prediction's 95% ellipse on the page (empty
  // for an old predictions.csv without one).
  w.header("run,t,horizon,pe,pn,p_ee,p_en,p_nn,source");
  for (const RunReport& r : runs)
    for (const PredictionRow& p : r.paths) {
      w.text(r.name);
      w.fixed(p.t, 6);
      w.exact(p.horizon);
      w.fixed(p.x.x(), 6);
      w.fixed(p.x.y(), 6);
      w.fixed(p.P(0, 0), 6);
      w.fixed(p.P(0, 1), 6);
      w.fixed(p.P(1, 1), 6);
      w.text(to_string(p.source));
      w.end_row();
    }
  return std::move(w.str());
}

}  // namespace tsp::eval
