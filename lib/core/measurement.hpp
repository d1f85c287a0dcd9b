#pragma once
// The data that flows from a log (or a video) into the filter.

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace tsp {

/// One row of a position log, in local east-north-up metres and seconds.
struct Measurement {
  double t = 0.0;         ///< time [s]
  Vec2 z = Vec2::Zero();  ///< measured position [pe, pn] [m]; only if has_position
  Mat2 R = Mat2::Zero();  ///< per-row measurement covariance [m^2]; only if has_noise
  double speed = std::numeric_limits<double>::quiet_NaN();  ///< [m/s], NaN when not logged
  bool has_position = true;  ///< false: a gap row (no detection at this time)
  bool has_noise = false;    ///< true: R came from the row (sigma or r_ee,r_en,r_nn)
};

/// A whole position log as read from a CSV file of the data contract.
struct PositionLog {
  std::string path;               ///< where it was read from (for messages)
  std::vector<Measurement> rows;  ///< in time order, strictly increasing t
  std::vector<std::size_t> line;  ///< 1-based source line of each row (ULog: its byte offset)
  std::vector<Vec2> truth;        ///< truth [pe, pn] per row; empty without truth columns
  std::vector<double> up;         ///< pu per row; empty without a pu column
  bool has_speed = false;         ///< the log has a speed column
  bool has_noise = false;         ///< the log has sigma or r_ee,r_en,r_nn columns
  /// What the reader did that the user should be told, one line each (a
  /// ULog's topic and its turn from NED to ENU, its dropouts).
  std::vector<std::string> notes;
  /// lat, lon, alt [deg, deg, m above WGS84] of the local frame's origin when
  /// the log was read from latitude and longitude (lib/io/geodetic.hpp);
  /// empty otherwise.
  std::vector<double> geodetic_origin;
  bool has_truth() const { return !truth.empty(); }
};

}  // namespace tsp
