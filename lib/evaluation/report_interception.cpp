// The interception of a run: an aim point per decision time (intercept())
// and its miss against truth.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "core/error.hpp"
#include "evaluation/report.hpp"

namespace tsp::eval {

namespace {

// Times closer than this are the same row (both files round t to 1 us).
constexpr double kSameTime = 1e-9;

std::string seconds(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", t);
  return buf;
}

// The predictions made at one time, by increasing horizon.
struct Decision {
  double t = 0;
  std::vector<const PredictionRow*> predictions;
};

std::vector<Decision> decisions_of(const std::vector<PredictionRow>& predictions) {
  std::vector<Decision> out;
  for (const PredictionRow& p : predictions) {
    if (out.empty() || std::abs(p.t - out.back().t) > kSameTime) out.push_back({p.t, {}});
    out.back().predictions.push_back(&p);
  }
  for (Decision& d : out)
    std::sort(
        d.predictions.begin(), d.predictions.end(),
        [](const PredictionRow* a, const PredictionRow* b) { return a->horizon < b->horizon; });
  return out;
}

void check_log_covers(const Interceptor& interceptor, const std::vector<Decision>& decisions,
                      const std::string& run) {
  if (interceptor.log.t.empty() || decisions.empty()) return;
  const double first = decisions.front().t, last = decisions.back().t;
  if (interceptor.at(first) && interceptor.at(last)) return;
  throw InputError(interceptor.log_name, 0, 0,
                   "covers " + seconds(interceptor.log.t.front()) + ".." +
                       seconds(interceptor.log.t.back()) + " s, but run '" + run +
                       "' decides from " + seconds(first) + " to " + seconds(last) +
                       " s: the interceptor's log must cover every decision time");
}

// The predicted path at a decision: the filtered position now, then the
// predictions. `at` is a cursor into the track, moving forward only.
std::vector<PathPoint> path_of(const Decision& d, const RunInput& in, std::size_t& at) {
  const std::vector<TrackRow>& track = in.files.track;
  while (at < track.size() && track[at].t < d.t - kSameTime)
    ++at;
  if (at == track.size() || std::abs(track[at].t - d.t) > kSameTime || !track[at].has_estimate())
    throw InputError((in.files.dir / kPredictionsFile).string(), 0, 0,
                     "predictions at t = " + seconds(d.t) +
                         " s, but track.csv has no estimate then: not the predictions of this "
                         "track");
  std::vector<PathPoint> path = {{0.0, track[at].x}};
  for (const PredictionRow* p : d.predictions)
    path.push_back({p->horizon, p->x});
  return path;
}

MissStats miss_stats(const std::vector<double>& misses, std::size_t reachable) {
  MissStats m;
  m.reachable = reachable;
  if (!misses.empty()) m.miss = error_stats(misses);
  return m;
}

// The miss of every reachable decision against truth at t + h*.
void score_misses(InterceptionReport& report, const TimedPath& truth,
                  const AssociationSettings& association) {
  std::vector<InterceptDecision*> reached;
  std::vector<double> times;
  for (InterceptDecision& d : report.decisions)
    if (d.hit) {
      reached.push_back(&d);
      times.push_back(d.t + d.hit->h);
    }
  const Association a = associate(times, truth, association);
  for (std::size_t k = 0; k < a.matched(); ++k) {
    InterceptDecision& d = *reached[a.index[k]];
    d.miss = (a.truth[k] - d.hit->aim).norm();
  }
  std::vector<double> all;
  std::map<PredictorKind, std::pair<std::vector<double>, std::size_t>> by_source;
  for (const InterceptDecision* d : reached) {
    auto& [misses, count] = by_source[d->source];
    ++count;
    if (std::isfinite(d->miss)) {
      misses.push_back(d->miss);
      all.push_back(d->miss);
    }
  }
  report.all = miss_stats(all, reached.size());
  for (const auto& [source, misses] : by_source)
    report.by_source.emplace_back(source, miss_stats(misses.first, misses.second));
}

}  // namespace

InterceptionReport evaluate_interception(const RunInput& in, const Interceptor& interceptor,
                                         const AssociationSettings& association) {
  const std::vector<Decision> decisions = decisions_of(in.files.predictions);
  check_log_covers(interceptor, decisions, in.name);
  InterceptionReport report;
  report.speed = interceptor.speed;
  if (interceptor.log.t.empty()) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "at (%g, %g) m", interceptor.fixed.x(), interceptor.fixed.y());
    report.interceptor = buf;
  } else {
    report.interceptor = "along " + interceptor.log_name;
  }
  std::size_t at = 0;
  for (const Decision& d : decisions) {
    const std::vector<PathPoint> path = path_of(d, in, at);
    InterceptDecision out;
    out.t = d.t;
    try {
      out.hit = intercept(path, *interceptor.at(d.t), interceptor.speed);
    } catch (const std::invalid_argument& e) {
      throw InputError((in.files.dir / kPredictionsFile).string(), 0, 0,
                       "at t = " + seconds(d.t) + " s: " + e.what() +
                           " (horizons must be positive and distinct)");
    }
    if (out.hit) out.source = d.predictions[out.hit->piece]->source;
    report.decisions.push_back(out);
  }
  score_misses(report, in.truth, association);
  return report;
}

}  // namespace tsp::eval
