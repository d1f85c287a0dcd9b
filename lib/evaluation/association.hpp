#pragma once
// Time association between an estimate and its truth: truth shifted by a
// constant offset, a maximum time difference, and either truth linearly
// interpolated to the estimate's times (the default) or, as evo does, each
// sample paired with the nearest stamp of the other side.
//
//   AssociationSettings s;
//   s.method = Association::Method::Nearest;  // truth at another rate
//   const Association a = associate(track_times, truth, s);
//   if (a.matched() == 0) std::puts(no_match_hint(track_times, truth, s).c_str());

#include <cstddef>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace tsp::eval {

/// Positions in time order (strictly increasing t, finite positions).
struct TimedPath {
  std::vector<double> t;
  std::vector<Vec2> p;
  /// Read from latitude and longitude around its own first fix: to be read
  /// again in the frame of the run it is scored against (eval::load_run).
  bool geodetic = false;
  std::size_t size() const { return t.size(); }
};

enum class AssociationMethod : unsigned char {
  /// Truth interpolated to each estimate time, from samples on both sides
  /// no more than max_dt away.
  Interpolate,
  /// evo's associate_trajectories (evo/core/sync.py): the side with fewer
  /// stamps is walked, each of its stamps paired with the nearest stamp of
  /// the other (the earlier on a tie) when no more than max_dt away. A stamp
  /// of the longer side may be paired twice; the truth is the sample's own.
  Nearest
};

/// "interpolate" or "nearest"; ConfigError naming --association otherwise.
AssociationMethod parse_association_method(const std::string& text);
const char* to_string(AssociationMethod m);

struct AssociationSettings {
  /// Added to every truth time before matching: truth clock + offset =
  /// estimate clock [s].
  double time_offset = 0.0;
  /// An estimate at time t is matched when truth samples lie on both sides
  /// of t no more than max_dt away (or one at t itself): interpolating
  /// across a longer truth gap would be a guess, not truth [s].
  double max_dt = 0.1;
  AssociationMethod method = AssociationMethod::Interpolate;
};

/// Which estimate times found truth, and the truth there.
struct Association {
  /// Of the matched query times, ascending (Nearest: one may repeat, as in evo).
  std::vector<std::size_t> index;
  std::vector<Vec2> truth;  ///< truth interpolated to those times (Nearest: the paired sample)
  /// Unit direction of travel of the truth there (the bracketing segment's,
  /// the one through the neighbours at an exact hit); zero when it stands still.
  std::vector<Vec2> direction;
  std::size_t unmatched = 0;  ///< query times without truth (in no pair)
  std::size_t matched() const { return index.size(); }
};

/// Matches every time in `times` (any order) against `truth`.
Association associate(const std::vector<double>& times, const TimedPath& truth,
                      const AssociationSettings& settings = {});

/// When `times` and the truth overlap in time but nothing matched, why:
/// "truth spacing 0.3 s, --max-dt 0.1 s: try --max-dt 0.3 or --association
/// nearest" (the median spacing; Nearest: half the sparser side's spacing
/// is enough). Empty when the spans do not overlap (after the offset).
std::string no_match_hint(const std::vector<double>& times, const TimedPath& truth,
                          const AssociationSettings& settings);

}  // namespace tsp::eval
