#pragma once
// Bounds on what an input may say, shared by the readers.

namespace tsp {

/// The largest position, noise or truth a log or pose log may give, in
/// metres (the Moon is 3.8e8 m away): beyond it a value is garbage, not a
/// place, and its square or a difference overflows the filter to inf (1e308).
constexpr double kMaxMetres = 1e9;

}  // namespace tsp
