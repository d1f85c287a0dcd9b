#include "prediction/lap_predictor.hpp"

#include "prediction/centered_fit.hpp"

#include <algorithm>
#include <cmath>

namespace tsp {

namespace {

constexpr double kPi = 3.14159265358979323846;
// A cell's newest entries scanned per search: enough for several passages
// of a dense path, and a bound on the cost however long the memory.
constexpr std::size_t kScanPerCell = 256;
// Places looked at ahead of a follower's cursor per row: at up to 5x the
// passage's speed, enough for the rates logs come at.
constexpr std::size_t kFollowAhead = 12;
// The speed ratio to a passage is kept within these (a ratio outside them
// is a mismatch, not a faster lap).
constexpr double kMinRatio = 0.5, kMaxRatio = 2.0;
// The phase's share of the covariance: 10% of the horizon in time.
constexpr double kPhaseFraction = 0.1;
// A passage's phase rate is measured over this long, once at least half of it.
// (measured on the simulated eight and the UZH-FPV laps, scripts/bench-predict:
// 1 s and 2 s follow changes of speed sooner but are noisier; 4 s lags).
constexpr double kRateWindow = 3.0;
// Positions this old are smoothed by a quadratic through their neighbours
// this far on either side: a passage is matched and followed long after, and
// its noise goes into every prediction made along it.
// Longer cuts the sharp turns of racing laps (0.5 s: 10% worse at 3 s on UZH-FPV).
constexpr double kSmoothLag = 0.25;

bool observed(TrackStatus s) {
  return s == TrackStatus::Updated || s == TrackStatus::Reset;
}

}  // namespace

LapPredictor::LapPredictor(const PredictorSettings& s, std::unique_ptr<TrackPredictor> fallback)
    : s_(s), fallback_(std::move(fallback)), cos_heading_(std::cos(s.lap.heading_deg * kPi / 180)) {}

bool LapPredictor::ready() const {
  if (!followers_.empty()) return true;
  return fallback_ && fallback_->ready();
}

std::int64_t LapPredictor::cell_key(std::int64_t ix, std::int64_t iy) {
  return (ix << 32) ^ (iy & 0xffffffff);
}

std::int64_t LapPredictor::cell_of(const Vec2& x) const {
  return cell_key(static_cast<std::int64_t>(std::floor(x.x() / s_.lap.radius)),
                  static_cast<std::int64_t>(std::floor(x.y() / s_.lap.radius)));
}

void LapPredictor::observe(const TrackSample& s) {
  if (fallback_) fallback_->observe(s);
  if (s.status == TrackStatus::Reset) ++segment_;
  if (!observed(s.status)) {
    // A row without a fix: nothing to match until the next one.
    now_ok_ = false;
    followers_.clear();
    return;
  }
  P_ = s.P;
  add_point(s);
  evict();
  const Point& now = at(newest());
  now_ok_ = now.speed >= s_.lap.min_speed && now.dir.squaredNorm() > 0;
  if (!now_ok_) {
    followers_.clear();
    return;
  }
  follow();
  if (s.t - last_search_ >= s_.lap.search_every ||
      followers_.size() < static_cast<std::size_t>(s_.lap.passages)) {
    // Searching every row would cost the index's scan each time: every
    // `search_every` seconds, or sooner while passages are missing, but not
    // more than every tenth of that.
    if (s.t - last_search_ >= 0.1 * s_.lap.search_every) {
      search();
      last_search_ = s.t;
    }
  }
}

void LapPredictor::add_point(const TrackSample& s) {
  Point p{s.t, s.x, s.x, Vec2::Zero(), 0.0, 0.0, segment_};
  if (!pts_.empty()) {
    const Point& prev = pts_.back();
    p.arc = prev.arc + (prev.segment == segment_ ? (s.x - prev.raw).norm() : 0.0);
  }
  pts_.push_back(p);
  const std::size_t g = newest();
  // The baseline's start: the newest earlier point of this segment at least
  // a baseline ago.
  if (back_ < base_) back_ = base_;
  while (back_ + 1 < g && at(back_ + 1).t <= s.t - s_.baseline) ++back_;
  const Point& b = at(back_);
  Point& q = pts_.back();
  if (back_ < g && b.segment == segment_ && s.t - b.t >= s_.baseline) {
    const Vec2 d = q.raw - b.raw;
    const double n = d.norm();
    q.speed = n / (q.t - b.t);
    if (n > 1e-9) q.dir = d / n;
  }
  if (q.dir.squaredNorm() > 0) index(g);
  // The point half a window back now has its neighbours on both sides.
  std::size_t c = g;
  while (c > base_ && at(c).t > s.t - kSmoothLag) --c;
  if (c > base_ && c < g && at(c).t <= s.t - kSmoothLag && c != last_smoothed_) {
    for (std::size_t i = std::max(last_smoothed_ + 1, base_); i <= c; ++i)
      smooth(i);
    last_smoothed_ = c;
  }
}

void LapPredictor::smooth(std::size_t g) {
  // Over the points of its own segment within kSmoothLag; the raw position
  // stays in `raw`.
  const Point& p = at(g);
  std::size_t lo = g, hi = g;
  while (lo > base_ && at(lo - 1).segment == p.segment && at(lo - 1).t >= p.t - kSmoothLag) --lo;
  while (hi < newest() && at(hi + 1).segment == p.segment && at(hi + 1).t <= p.t + kSmoothLag) ++hi;
  const CenteredFit f = centered_fit(
      hi - lo + 1, [&](std::size_t i) { return at(lo + i).t; },
      [&](std::size_t i) { return at(lo + i).raw; }, p.t, kSmoothLag);
  if (f.ok) pts_[g - base_].x = f.x;
}

void LapPredictor::index(std::size_t g) {
  grid_[cell_of(at(g).x)].push_back(g);
  ++indexed_;
}

void LapPredictor::evict() {
  const double oldest = pts_.back().t - s_.lap.memory;
  while (pts_.size() > 1 && pts_.front().t < oldest) {
    if (pts_.front().dir.squaredNorm() > 0) ++stale_;
    pts_.pop_front();
    ++base_;
  }
  // Entries of evicted points are skipped by the searches; once they are
  // half of the index it is built again (amortised O(1) a row).
  if (stale_ > 1024 && 2 * stale_ > indexed_) rebuild_index();
}

void LapPredictor::rebuild_index() {
  grid_.clear();
  indexed_ = stale_ = 0;
  for (std::size_t g = base_; g <= newest(); ++g)
    if (at(g).dir.squaredNorm() > 0) index(g);
}

bool LapPredictor::eligible(std::size_t g) const {
  if (g < base_ || g >= newest()) return false;
  const Point& p = at(g);
  const Point& now = at(newest());
  return p.dir.squaredNorm() > 0 && now.t - p.t >= s_.lap.min_age &&
         now.arc - p.arc >= s_.lap.min_arc && p.dir.dot(now.dir) >= cos_heading_;
}

bool LapPredictor::project(std::size_t from, std::size_t to, double& f, double& dist) const {
  const Vec2& x = at(newest()).x;
  bool found = false;
  for (std::size_t i = std::max(from, base_); i <= to && i + 1 <= newest(); ++i) {
    if (!eligible(i) || !eligible(i + 1) || at(i).segment != at(i + 1).segment) continue;
    const Vec2 a = at(i).x, d = at(i + 1).x - a;
    const double len2 = d.squaredNorm();
    const double u = len2 > 0 ? std::clamp((x - a).dot(d) / len2, 0.0, 1.0) : 0.0;
    const double e = (a + u * d - x).norm();
    if (!found || e < dist) {
      found = true;
      dist = e;
      f = static_cast<double>(i) + u;
    }
  }
  return found;
}

void LapPredictor::follow() {
  std::vector<Follower> kept;
  const double now = at(newest()).t;
  for (const Follower& fw : followers_) {
    const auto i = static_cast<std::size_t>(fw.f);
    Follower next = fw;
    if (project(i, i + kFollowAhead, next.f, next.dist) && next.dist <= s_.lap.radius) {
      next.phase.emplace_back(now, time_at(next.f));
      while (next.phase.front().first < now - kRateWindow) next.phase.pop_front();
      kept.push_back(std::move(next));
    }
  }
  // Two cursors on one passage: keep the nearer.
  std::sort(kept.begin(), kept.end(), [](const Follower& a, const Follower& b) { return a.f < b.f; });
  followers_.clear();
  for (const Follower& fw : kept) {
    if (!followers_.empty() && time_at(fw.f) - time_at(followers_.back().f) < 0.5 * s_.lap.min_age) {
      if (fw.dist < followers_.back().dist) followers_.back() = fw;
      continue;
    }
    followers_.push_back(fw);
  }
}

void LapPredictor::search() {
  const Point& now = at(newest());
  const auto ix = static_cast<std::int64_t>(std::floor(now.x.x() / s_.lap.radius));
  const auto iy = static_cast<std::int64_t>(std::floor(now.x.y() / s_.lap.radius));
  std::vector<std::size_t> found;
  for (std::int64_t dx = -1; dx <= 1; ++dx)
    for (std::int64_t dy = -1; dy <= 1; ++dy) {
      const auto it = grid_.find(cell_key(ix + dx, iy + dy));
      if (it == grid_.end()) continue;
      const std::vector<std::size_t>& v = it->second;
      std::size_t scanned = 0;
      for (auto g = v.rbegin(); g != v.rend() && scanned < kScanPerCell; ++g, ++scanned) {
        if (*g < base_) break;  // older ones were evicted
        if (eligible(*g) && (at(*g).x - now.x).norm() <= s_.lap.radius) found.push_back(*g);
      }
    }
  // Passages: runs of places close in time; the nearest of each.
  std::sort(found.begin(), found.end(), std::greater<>());
  std::vector<Follower> passages;
  for (std::size_t k = 0; k < found.size();) {
    std::size_t end = k + 1;
    while (end < found.size() && at(found[end - 1]).t - at(found[end]).t < 0.5 * s_.lap.min_age)
      ++end;
    Follower best{0, 1e300, {}};
    for (std::size_t j = k; j < end; ++j) {
      Follower fw;
      if (project(found[j] > 0 ? found[j] - 1 : 0, found[j], fw.f, fw.dist) && fw.dist < best.dist)
        best = fw;
    }
    if (best.dist <= s_.lap.radius) passages.push_back(best);
    k = end;
  }
  // Newest first, joining the passages already followed.
  for (const Follower& p : passages) {
    bool known = false;
    for (const Follower& fw : followers_)
      known = known || std::abs(time_at(fw.f) - time_at(p.f)) < 0.5 * s_.lap.min_age;
    if (!known && followers_.size() < static_cast<std::size_t>(s_.lap.passages)) {
      followers_.push_back(p);
      followers_.back().phase.emplace_back(now.t, time_at(p.f));
    }
  }
}

double LapPredictor::ratio(const Follower& fw) const {
  if (fw.phase.size() >= 3 && fw.phase.back().first - fw.phase.front().first >= 0.5 * kRateWindow) {
    // Least-squares slope of the passage's time against ours.
    double st = 0, sp = 0, stt = 0, stp = 0;
    const double n = static_cast<double>(fw.phase.size());
    const double t0 = fw.phase.back().first, p0 = fw.phase.back().second;
    for (const auto& [t, p] : fw.phase) {
      st += t - t0, sp += p - p0, stt += (t - t0) * (t - t0), stp += (t - t0) * (p - p0);
    }
    const double var = stt - st * st / n;
    if (var > 0) return std::clamp((stp - st * sp / n) / var, kMinRatio, kMaxRatio);
  }
  const double v_then = speed_at(fw.f);
  return std::clamp(at(newest()).speed / v_then, kMinRatio, kMaxRatio);
}

double LapPredictor::time_at(double f) const {
  const auto i = static_cast<std::size_t>(f);
  const double u = f - static_cast<double>(i);
  if (i >= newest()) return at(newest()).t;
  return (1 - u) * at(i).t + u * at(i + 1).t;
}

double LapPredictor::speed_at(double f) const {
  const auto i = static_cast<std::size_t>(f);
  const double u = f - static_cast<double>(i);
  if (i >= newest()) return at(newest()).speed;
  return (1 - u) * at(i).speed + u * at(i + 1).speed;
}

Vec2 LapPredictor::position_at(double f) const {
  const auto i = static_cast<std::size_t>(f);
  const double u = f - static_cast<double>(i);
  if (i >= newest()) return at(newest()).x;
  return (1 - u) * at(i).x + u * at(i + 1).x;
}

bool LapPredictor::position_at_time(std::size_t g, double t, Vec2& x, Vec2& dir) const {
  // Binary search in the deque's times from g to now.
  auto lo = pts_.begin() + static_cast<std::ptrdiff_t>(g - base_);
  const auto it = std::upper_bound(lo, pts_.end(), t, [](double v, const Point& p) { return v < p.t; });
  if (it == pts_.end() || it == pts_.begin()) return false;
  const Point& b = *it;
  const Point& a = *std::prev(it);
  if (a.segment != b.segment || a.segment != at(g).segment) return false;  // across a gap
  const double u = (t - a.t) / (b.t - a.t);
  x = (1 - u) * a.x + u * b.x;
  dir = b.dir.squaredNorm() > 0 ? b.dir : a.dir;
  return true;
}

bool LapPredictor::predict(double horizon, ModelPrediction& out) const {
  if (followers_.empty()) return fallback_ && fallback_->ready() && fallback_->predict(horizon, out);
  const Point& now = at(newest());
  const double fade = std::exp(-horizon / s_.lap.offset_time);
  const double w_scale = 0.5 * s_.lap.radius;
  Vec2 sum = Vec2::Zero();
  Mat2 second = Mat2::Zero();
  double wsum = 0, along = 0;
  Vec2 dir_sum = Vec2::Zero();
  for (const Follower& fw : followers_) {
    const double v_then = speed_at(fw.f);
    if (!(v_then > 0)) continue;
    const double k = ratio(fw);
    Vec2 x, dir;
    if (!position_at_time(static_cast<std::size_t>(fw.f), time_at(fw.f) + k * horizon, x, dir))
      continue;  // this passage does not reach that far yet
    const Vec2 p = x + fade * (now.x - position_at(fw.f));
    const double w = std::exp(-0.5 * (fw.dist * fw.dist) / (w_scale * w_scale));
    sum += w * p;
    second += w * p * p.transpose();
    dir_sum += w * dir;
    along += w * k * v_then;
    wsum += w;
  }
  if (!(wsum > 0)) return fallback_ && fallback_->ready() && fallback_->predict(horizon, out);
  out.x = sum / wsum;
  Mat2 spread = second / wsum - out.x * out.x.transpose();
  spread = 0.5 * (spread + spread.transpose());
  // Along the path: where on it the target will be is known to the current
  // along-track error and to a tenth of the horizon.
  const Vec2 u = dir_sum.norm() > 1e-9 ? Vec2(dir_sum.normalized()) : now.dir;
  const double v_pred = along / wsum;
  const double sigma_t2 = now.dir.dot(P_ * now.dir) / std::max(now.speed * now.speed, 1e-6) +
                          std::pow(kPhaseFraction * horizon, 2);
  out.P = spread + (v_pred * v_pred * sigma_t2) * u * u.transpose() + P_;
  out.source = PredictorKind::Lap;
  out.heading = now.dir;
  return true;
}

}  // namespace tsp
