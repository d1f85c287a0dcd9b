#pragma once
// The lap predictor: a target that flies a closed path again (a figure of
// eight, racing laps) is predicted along its earlier laps rather than by a
// local model. The paper names the case ("the interception strategy can
// also be modified if the target is known to follow a fixed trajectory
// repetitively") and leaves it as future work.
//
// - Memory: every filtered position of the last `memory` seconds, with its
//   heading and speed (over a baseline) and its arc length along the track,
//   in a grid index of cell size `radius`.
// - Matching: an earlier passage matches when it comes within `radius` of
//   the current position with a heading within `heading_deg`, and lies at
//   least `min_age` seconds and `min_arc` metres back (so the current
//   passage is not its own lap). Up to `passages` of them are followed from
//   row to row along their own track (a cursor each, O(1) per row); the index
//   is searched for more every `search_every` seconds, never scanned whole.
// - Phase: where the current position falls on a passage, by projection onto
//   its segments: the match is in arc length, so a lap flown faster or
//   slower still matches. Speed: the ratio k of the current speed to the
//   passage's there.
// - Prediction H seconds ahead along a passage: where the passage was k H
//   seconds after the matched point (it covered that stretch at its own
//   speed profile, scaled to the current speed), plus the current offset
//   from it fading over `offset_time`. The passages are combined weighted by
//   how near they matched.
// - Covariance: the spread of the passages' predictions, the phase's
//   uncertainty along the path (the current along-track error and 10% of the
//   speed ratio over H), and the current position's covariance.
// - Fallback: where no passage matches (the first lap, a new route, a
//   target that left the path or stopped), the local predictor given.
//
//   LapPredictor lap(settings, std::make_unique<PaperPredictor>(settings));
//   lap.observe(sample);                      // each row
//   ModelPrediction m;
//   if (lap.ready() && lap.predict(2.0, m))   // m.source: Lap, or the fallback's

#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <unordered_map>
#include <vector>

#include "models/ring.hpp"
#include "prediction/centered_fit.hpp"
#include "prediction/track_predictor.hpp"

namespace tsp {

class LapPredictor : public TrackPredictor {
 public:
  /// `fallback` predicts where no earlier lap matches; without one the lap
  /// predictor is ready only where it matches.
  LapPredictor(const PredictorSettings& s, std::unique_ptr<TrackPredictor> fallback);

  PredictorKind kind() const override { return PredictorKind::Lap; }
  void observe(const TrackSample& s) override;
  bool ready() const override;
  bool predict(double horizon, ModelPrediction& out) const override;

  /// Earlier passages followed now (0: not on a known path).
  std::size_t passages() const { return followers_.size(); }
  /// Positions held in memory.
  std::size_t memory_points() const { return pts_.size(); }

 private:
  struct Point {
    double t;
    Vec2 x;        ///< filtered position; once `kSmoothLag` old, smoothed over its neighbours
    Vec2 raw;      ///< the filtered position as it came
    Vec2 dir;      ///< unit heading over the baseline (zero when unknown)
    double speed;  ///< over the baseline [m/s]
    double arc;    ///< track length up to here [m]
    std::uint32_t segment;  ///< a reset starts a new one
  };
  struct Follower {
    double f = 0;     ///< fractional global index of the matched place
    double dist = 0;  ///< of the current position from it [m]
    /// (now, time of the matched place) over the last seconds: the rate at
    /// which the passage's time runs against ours is the speed ratio.
    std::deque<std::pair<double, double>> phase;
    /// Running sums of the phase about its first entry, for its slope.
    double t0 = 0, p0 = 0, st = 0, sp = 0, stt = 0, stp = 0;
    double k = 1;  ///< the speed ratio, updated each row
    // At the matched place, updated each row: time, position, speed, weight.
    double t_then = 0, v_then = 0, weight = 0;
    Vec2 x_then = Vec2::Zero();
    /// Per horizon asked, the point at or before where it reached last time:
    /// the next search starts there (times only move on), not from the match.
    mutable std::vector<std::pair<double, std::size_t>> ahead;
    void add_phase(double t, double p);
    void drop_phase();
  };
  /// A candidate place on an earlier passage (search()'s).
  struct Place {
    double f;     ///< fractional global index
    double dist;  ///< of the current position from it [m]
  };
  /// The speed ratio to a passage: the slope of its phase over time, or
  /// while that is short, the ratio of the speeds.
  double ratio(const Follower& fw) const;
  /// Its place's time, position, speed and weight, once the cursor moved.
  void settle(Follower& fw) const;
  void smooth(std::size_t g);

  const Point& at(std::size_t g) const { return pts_.at(g); }
  double time(std::size_t g) const { return times_.at(g); }
  std::size_t newest() const { return pts_.last(); }
  bool eligible(std::size_t g) const;
  void add_point(const TrackSample& s);
  void evict();
  void index(std::size_t g);
  void rebuild_index();
  static std::int64_t cell_key(std::int64_t ix, std::int64_t iy);
  std::int64_t cell_of(const Vec2& x) const;
  /// The nearest place to the current position on segments [i, i+1] for i
  /// in [from, to]; false when none is eligible.
  bool project(std::size_t from, std::size_t to, double& f, double& dist) const;
  void follow();
  void search();
  double time_at(double f) const;
  double speed_at(double f) const;
  Vec2 position_at(double f) const;
  /// The position at time `t` on the passage from index `g` on (same
  /// segment); `hint`, a point at or before it, where the search starts.
  bool position_at_time(std::size_t g, std::size_t& hint, double t, Vec2& x, Vec2& dir) const;

  PredictorSettings s_;
  std::unique_ptr<TrackPredictor> fallback_;
  IndexedRing<Point> pts_;
  /// pts_'s times again, on their own: the searches along a passage for a
  /// time read these alone (72,000 points at 20 Hz: 0.6 MB, not 6 MB).
  IndexedRing<double> times_;
  std::size_t base_ = 0;           ///< global index of the oldest point kept
  std::size_t back_ = 0;           ///< global index of the baseline's start
  std::size_t last_smoothed_ = 0;  ///< global index of the newest point smoothed
  // The smoothing's sliding window [smooth_lo_, smooth_hi_] in running sums.
  QuadraticSums smooth_sums_;
  std::size_t smooth_lo_ = 0, smooth_hi_ = 0, smooth_steps_ = 0;
  bool smooth_open_ = false;
  std::vector<std::size_t> found_;  // search()'s scratch
  std::vector<Place> places_;       // search()'s scratch
  std::uint32_t segment_ = 0;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> grid_;
  std::size_t indexed_ = 0, stale_ = 0;  ///< grid entries, and those evicted
  std::vector<Follower> followers_;
  double last_search_ = -1e300;
  Point now_{};  ///< the latest row's point (stored or not)
  bool have_now_ = false;
  bool now_ok_ = false;  ///< the latest row is a position with a heading, moving
  Mat2 P_ = Mat2::Zero();
  double cos_heading_;
};

}  // namespace tsp
