#pragma once
// Time association between an estimate and its truth, as evo does it: truth
// shifted by a constant offset, a maximum time difference, and truth
// linearly interpolated to the estimate's times.

#include <cstddef>
#include <vector>

#include "core/types.hpp"

namespace tsp::eval {

/// Positions in time order (strictly increasing t, finite positions).
struct TimedPath {
  std::vector<double> t;
  std::vector<Vec2> p;
  std::size_t size() const { return t.size(); }
};

struct AssociationSettings {
  /// Added to every truth time before matching: truth clock + offset =
  /// estimate clock [s].
  double time_offset = 0.0;
  /// An estimate at time t is matched when truth samples lie on both sides
  /// of t no more than max_dt away (or one at t itself): interpolating
  /// across a longer truth gap would be a guess, not truth [s].
  double max_dt = 0.1;
};

/// Which estimate times found truth, and the truth there.
struct Association {
  std::vector<std::size_t> index;  ///< of the matched query times, ascending
  std::vector<Vec2> truth;         ///< truth interpolated to those times
  /// Unit direction of travel of the truth there (the bracketing segment's,
  /// the one through the neighbours at an exact hit); zero when it stands still.
  std::vector<Vec2> direction;
  std::size_t unmatched = 0;  ///< query times without truth
  std::size_t matched() const { return index.size(); }
};

/// Matches every time in `times` (any order) against `truth`.
Association associate(const std::vector<double>& times, const TimedPath& truth,
                      const AssociationSettings& settings = {});

}  // namespace tsp::eval
