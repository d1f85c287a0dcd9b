#include "prediction/lap_predictor.hpp"

#include <algorithm>
#include <cmath>

namespace tsp {

namespace {

constexpr double kPi = 3.14159265358979323846;
// A cell's newest entries scanned per search: enough for several passages
// of a dense path, and a bound on the cost however long the memory.
constexpr std::size_t kScanPerCell = 64;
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
// The memory keeps a point at most this often [s].
constexpr double kStoreSpacing = 0.04;

bool observed(TrackStatus s) {
  return s == TrackStatus::Updated || s == TrackStatus::Reset;
}

}  // namespace

LapPredictor::LapPredictor(const PredictorSettings& s, std::unique_ptr<TrackPredictor> fallback)
    : s_(s),
      fallback_(std::move(fallback)),
      cos_heading_(std::cos(s.lap.heading_deg * kPi / 180)) {}

bool LapPredictor::ready() const {
  if (!followers_.empty()) return true;
  return fallback_ && fallback_->ready();
}

std::int64_t LapPredictor::cell_key(std::int64_t ix, std::int64_t iy) {
  return (ix << 32) ^ (iy & 0xffffffff);
}

namespace {
// The grid cell of one coordinate, clamped so that the cast is defined and a
// neighbour's index +-1 cannot overflow (a log 1e20 m out did both, found by
// scripts/sanitize). Cells that far out share keys; search() checks the true
// distance of every point it finds.
std::int64_t cell_index(double v, double radius) {
  constexpr double kMax = 4e18;  // below 2^62
  const double c = std::floor(v / radius);
  return static_cast<std::int64_t>(c > kMax ? kMax : c >= -kMax ? c : -kMax);  // NaN: -kMax
}
}  // namespace

std::int64_t LapPredictor::cell_of(const Vec2& x) const {
  return cell_key(cell_index(x.x(), s_.lap.radius), cell_index(x.y(), s_.lap.radius));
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
  now_ok_ = now_.speed >= s_.lap.min_speed && now_.dir.squaredNorm() > 0;
  if (!now_ok_) {
    followers_.clear();
    return;
  }
  follow();
  // Searching every row would cost the index's scan each time: every
  // `search_every` seconds, or four times as often while no passage is
  // followed (a lap that begins to repeat is found within a fraction of a
  // second).
  const double every = followers_.empty() ? 0.25 * s_.lap.search_every : s_.lap.search_every;
  if (s.t - last_search_ >= every) {
    // With every place taken a search could add nothing: skipped (on a
    // repeated path that is most of them, each a scan of nine cells).
    if (followers_.size() < static_cast<std::size_t>(s_.lap.passages)) search();
    last_search_ = s.t;
  }
}

void LapPredictor::add_point(const TrackSample& s) {
  // The current point: its arc from the previous row, its heading and speed
  // from the stored point a baseline back in its own segment.
  Point p{s.t, s.x, s.x, Vec2::Zero(), 0.0, 0.0, segment_};
  if (have_now_) p.arc = now_.arc + (now_.segment == segment_ ? (s.x - now_.raw).norm() : 0.0);
  if (!pts_.empty()) {
    if (back_ < base_) back_ = base_;
    while (back_ + 1 <= newest() && at(back_ + 1).t <= s.t - s_.baseline)
      ++back_;
    const Point& b = at(back_);
    if (b.segment == segment_ && s.t - b.t >= s_.baseline) {
      const Vec2 d = p.raw - b.raw;
      const double n = d.norm();
      p.speed = n / (p.t - b.t);
      if (n > 1e-9) p.dir = d / n;
    }
  }
  now_ = p;
  have_now_ = true;
  // Stored at most every kStoreSpacing: a 100 Hz log keeps the memory (and
  // the cache lines each follower walks) of a 25 Hz one.
  if (!pts_.empty() && pts_.back().segment == segment_ && s.t - pts_.back().t < kStoreSpacing)
    return;
  pts_.push_back(p);
  times_.push_back(p.t);
  const std::size_t g = newest();
  if (p.dir.squaredNorm() > 0) index(g);
  // The points half a window back now have their neighbours on both sides.
  if (last_smoothed_ < base_) last_smoothed_ = base_;
  while (last_smoothed_ + 1 <= g && at(last_smoothed_ + 1).t <= s.t - kSmoothLag)
    smooth(++last_smoothed_);
}

void LapPredictor::smooth(std::size_t g) {
  // A quadratic through the points of its own segment within kSmoothLag, in
  // sums that slide along with g; the raw position stays in `raw`.
  const Point& p = at(g);
  if (!smooth_open_ || smooth_lo_ < base_ || at(smooth_lo_).segment != p.segment ||
      ++smooth_steps_ >= 64) {
    // A new segment, or now and then against rounding: summed afresh.
    smooth_sums_.rebase(p.t);
    smooth_lo_ = g;
    while (smooth_lo_ > base_ && at(smooth_lo_ - 1).segment == p.segment &&
           at(smooth_lo_ - 1).t >= p.t - kSmoothLag)
      --smooth_lo_;
    for (std::size_t i = smooth_lo_; i < g; ++i)
      smooth_sums_.add(at(i).t, at(i).raw);
    smooth_hi_ = g - 1;
    smooth_open_ = true;
    smooth_steps_ = 0;
  }
  while (smooth_hi_ + 1 <= newest() && at(smooth_hi_ + 1).segment == p.segment &&
         at(smooth_hi_ + 1).t <= p.t + kSmoothLag) {
    ++smooth_hi_;
    smooth_sums_.add(at(smooth_hi_).t, at(smooth_hi_).raw);
  }
  while (smooth_lo_ < g && at(smooth_lo_).t < p.t - kSmoothLag) {
    smooth_sums_.remove(at(smooth_lo_).t, at(smooth_lo_).raw);
    ++smooth_lo_;
  }
  const QuadraticFit f = smooth_sums_.solve(p.t, 2, QuadraticSums::Inverse::None);
  if (f.ok && f.samples >= 5) pts_.at(g).x = f.b[0];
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
    times_.pop_front();
    base_ = pts_.first();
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
  if (g < base_ || g > newest()) return false;
  const Point& p = at(g);
  const Point& now = now_;
  return p.dir.squaredNorm() > 0 && now.t - p.t >= s_.lap.min_age &&
         now.arc - p.arc >= s_.lap.min_arc && p.dir.dot(now.dir) >= cos_heading_;
}

bool LapPredictor::project(std::size_t from, std::size_t to, double& f, double& dist) const {
  const Point& now = now_;
  // Whether segment [i, i+1] belongs to an earlier passage the current point
  // can be matched on: both ends with a heading like ours, one segment, old enough.
  const auto usable = [&](std::size_t i) {
    if (i < base_ || i + 1 > newest()) return false;
    const Point& a = at(i);
    const Point& b = at(i + 1);
    return now.t - b.t >= s_.lap.min_age && now.arc - b.arc >= s_.lap.min_arc &&
           a.segment == b.segment && a.dir.squaredNorm() > 0 && b.dir.squaredNorm() > 0 &&
           a.dir.dot(now.dir) >= cos_heading_ && b.dir.dot(now.dir) >= cos_heading_;
  };
  bool found = false;
  double best_u = 0;
  std::size_t best_i = 0;
  for (std::size_t i = std::max(from, base_); i <= to && i + 1 <= newest(); ++i) {
    // Too recent to be an earlier lap: so are all after it.
    if (now.t - at(i + 1).t < s_.lap.min_age || now.arc - at(i + 1).arc < s_.lap.min_arc) break;
    if (!usable(i)) continue;
    const Point& a = at(i);
    const Vec2 d = at(i + 1).x - a.x;
    const double len2 = d.squaredNorm();
    const double u = len2 > 0 ? std::clamp((now.x - a.x).dot(d) / len2, 0.0, 1.0) : 0.0;
    const double e = (a.x + u * d - now.x).norm();
    if (!found || e < dist) {
      found = true;
      dist = e;
      best_u = u;
      best_i = i;
    } else {
      break;  // moving away along the passage: the nearest place is behind
    }
  }
  if (!found) return false;
  // Nearest at the start of the range: it may lie further back.
  while (best_u == 0.0 && best_i > base_ && usable(best_i - 1)) {
    const Point& a = at(best_i - 1);
    const Vec2 d = at(best_i).x - a.x;
    const double len2 = d.squaredNorm();
    const double u = len2 > 0 ? std::clamp((now.x - a.x).dot(d) / len2, 0.0, 1.0) : 0.0;
    const double e = (a.x + u * d - now.x).norm();
    if (!(e < dist)) break;
    dist = e;
    best_u = u;
    --best_i;
  }
  // Nearest at the very start of the passage's track (a restart, or where
  // its heading began to be known): the current point lies before it, not
  // on it. (A heading a little off at the next segment is noise, not an end.)
  const auto begun = [&](std::size_t i) {
    return i >= base_ && i + 1 <= newest() && at(i).segment == at(i + 1).segment &&
           at(i).dir.squaredNorm() > 0;
  };
  if (best_u == 0.0 && (best_i == 0 || !begun(best_i - 1))) return false;
  f = static_cast<double>(best_i) + best_u;
  return true;
}

void LapPredictor::Follower::add_phase(double t, double p) {
  if (phase.empty()) t0 = t, p0 = p, st = sp = stt = stp = 0;
  phase.emplace_back(t, p);
  st += t - t0, sp += p - p0, stt += (t - t0) * (t - t0), stp += (t - t0) * (p - p0);
}

void LapPredictor::Follower::drop_phase() {
  const auto [t, p] = phase.front();
  st -= t - t0, sp -= p - p0, stt -= (t - t0) * (t - t0), stp -= (t - t0) * (p - p0);
  phase.pop_front();
}

void LapPredictor::follow() {
  const double now = now_.t;
  std::size_t n = 0;  // followers kept, moved to the front in place
  for (std::size_t j = 0; j < followers_.size(); ++j) {
    Follower& fw = followers_[j];
    const auto i = static_cast<std::size_t>(fw.f);
    double f = 0, dist = 0;
    // From a segment back: a target behind the cursor (slower, or before the
    // passage began) shows as such, not as a place stuck at the cursor.
    if (!project(i > 0 ? i - 1 : 0, i + kFollowAhead, f, dist) || dist > s_.lap.radius) continue;
    fw.f = f;
    fw.dist = dist;
    fw.add_phase(now, time_at(f));
    while (fw.phase.front().first < now - kRateWindow)
      fw.drop_phase();
    settle(fw);
    if (n != j) followers_[n] = std::move(fw);
    ++n;
  }
  followers_.resize(n);
  // Two cursors on one passage: keep the nearer. (They are nearly always in
  // order already, and sorting moves each Follower twice even then.)
  const auto by_place = [](const Follower& a, const Follower& b) { return a.f < b.f; };
  if (!std::is_sorted(followers_.begin(), followers_.end(), by_place))
    std::sort(followers_.begin(), followers_.end(), by_place);
  std::size_t m = 0;
  for (std::size_t j = 0; j < followers_.size(); ++j) {
    if (m > 0 && time_at(followers_[j].f) - time_at(followers_[m - 1].f) < 0.5 * s_.lap.min_age) {
      if (followers_[j].dist < followers_[m - 1].dist) followers_[m - 1] = std::move(followers_[j]);
      continue;
    }
    if (m != j) followers_[m] = std::move(followers_[j]);
    ++m;
  }
  followers_.resize(m);
}

void LapPredictor::search() {
  const Point& now = now_;
  const std::int64_t ix = cell_index(now.x.x(), s_.lap.radius);
  const std::int64_t iy = cell_index(now.x.y(), s_.lap.radius);
  std::vector<std::size_t>& found = found_;
  found.clear();
  for (std::int64_t dx = -1; dx <= 1; ++dx)
    for (std::int64_t dy = -1; dy <= 1; ++dy) {
      const auto it = grid_.find(cell_key(ix + dx, iy + dy));
      if (it == grid_.end()) continue;
      const std::vector<std::size_t>& v = it->second;
      // Newest first, until a few more passages than are followed.
      std::size_t scanned = 0, groups = 0;
      double t_group = 1e300;
      for (auto g = v.rbegin(); g != v.rend() && scanned < kScanPerCell; ++g, ++scanned) {
        if (*g < base_) break;  // older ones were evicted
        if (!eligible(*g) || (at(*g).x - now.x).squaredNorm() > s_.lap.radius * s_.lap.radius)
          continue;
        found.push_back(*g);
        if (t_group - at(*g).t > 0.5 * s_.lap.min_age &&
            ++groups > static_cast<std::size_t>(s_.lap.passages))
          break;
        t_group = at(*g).t;
      }
    }
  // Passages: runs of places close in time; the nearest of each.
  std::sort(found.begin(), found.end(), std::greater<>());
  // (Places, not Followers: a Follower's phase record allocates.)
  std::vector<Place>& passages = places_;
  passages.clear();
  for (std::size_t k = 0; k < found.size();) {
    std::size_t end = k + 1;
    while (end < found.size() && at(found[end - 1]).t - at(found[end]).t < 0.5 * s_.lap.min_age)
      ++end;
    Place best{0, 1e300};
    for (std::size_t j = k; j < end; ++j) {
      Place c{};
      if (project(found[j] > 0 ? found[j] - 1 : 0, found[j], c.f, c.dist) && c.dist < best.dist)
        best = c;
    }
    if (best.dist <= s_.lap.radius) passages.push_back(best);
    k = end;
  }
  // Newest first, joining the passages already followed.
  for (const Place& p : passages) {
    bool known = false;
    for (const Follower& fw : followers_)
      known = known || std::abs(time_at(fw.f) - time_at(p.f)) < 0.5 * s_.lap.min_age;
    if (!known && followers_.size() < static_cast<std::size_t>(s_.lap.passages)) {
      Follower& fw = followers_.emplace_back();
      fw.f = p.f;
      fw.dist = p.dist;
      fw.add_phase(now.t, time_at(p.f));
      settle(fw);
    }
  }
}

void LapPredictor::settle(Follower& fw) const {
  fw.t_then = time_at(fw.f);
  fw.x_then = position_at(fw.f);
  fw.v_then = speed_at(fw.f);
  fw.k = ratio(fw);
  const double scale = 0.5 * s_.lap.radius;
  fw.weight = std::exp(-0.5 * (fw.dist * fw.dist) / (scale * scale));
}

double LapPredictor::ratio(const Follower& fw) const {
  const double n = static_cast<double>(fw.phase.size());
  if (fw.phase.size() >= 3 && fw.phase.back().first - fw.phase.front().first >= 0.5 * kRateWindow) {
    // Least-squares slope of the passage's time against ours.
    const double var = fw.stt - fw.st * fw.st / n;
    if (var > 0) return std::clamp((fw.stp - fw.st * fw.sp / n) / var, kMinRatio, kMaxRatio);
  }
  const double v_then = speed_at(fw.f);
  return std::clamp(now_.speed / v_then, kMinRatio, kMaxRatio);
}

double LapPredictor::time_at(double f) const {
  const auto i = static_cast<std::size_t>(f);
  const double u = f - static_cast<double>(i);
  if (i >= newest()) return time(newest());
  return (1 - u) * time(i) + u * time(i + 1);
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

bool LapPredictor::position_at_time(std::size_t g, std::size_t& hint, double t, Vec2& x,
                                    Vec2& dir) const {
  // The first point after t, walking on from the hint (the target moves on
  // with the row, a point or two: sequential, where a search from the match
  // would touch a dozen cache lines far apart), galloping if it is far; in
  // the times alone, a cache line holding eight of them.
  std::size_t lo = std::max(hint, g), step = 1;
  if (lo > newest() || time(lo) > t) lo = g;
  std::size_t hi = lo + 1;
  while (hi <= newest() && time(hi) <= t) {
    lo = hi;
    step *= 2;
    hi = std::min(hi + step, newest() + 1);
  }
  while (lo + 1 < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (time(mid) <= t)
      lo = mid;
    else
      hi = mid;
  }
  hint = lo;
  if (hi > newest() || hi <= base_ || time(lo) > t) return false;
  const Point& b = at(hi);
  const Point& a = at(lo);
  if (a.segment != b.segment || a.segment != at(g).segment) return false;  // across a gap
  const double u = (t - a.t) / (b.t - a.t);
  x = (1 - u) * a.x + u * b.x;
  dir = b.dir.squaredNorm() > 0 ? b.dir : a.dir;
  return true;
}

bool LapPredictor::predict(double horizon, ModelPrediction& out) const {
  if (followers_.empty())
    return fallback_ && fallback_->ready() && fallback_->predict(horizon, out);
  const Point& now = now_;
  const double fade = std::exp(-horizon / s_.lap.offset_time);
  Vec2 sum = Vec2::Zero();
  Mat2 second = Mat2::Zero();
  double wsum = 0, along = 0;
  Vec2 dir_sum = Vec2::Zero();
  for (const Follower& fw : followers_) {
    const double v_then = fw.v_then;
    if (!(v_then > 0)) continue;
    const double k = fw.k;
    Vec2 x, dir;
    std::size_t* hint = nullptr;
    for (auto& [h, g] : fw.ahead)
      if (h == horizon) hint = &g;
    if (!hint) hint = &fw.ahead.emplace_back(horizon, static_cast<std::size_t>(fw.f)).second;
    if (!position_at_time(static_cast<std::size_t>(fw.f), *hint, fw.t_then + k * horizon, x, dir))
      continue;  // this passage does not reach that far yet
    const Vec2 p = x + fade * (now.x - fw.x_then);
    const double w = fw.weight;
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
