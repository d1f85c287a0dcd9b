#pragma once
// The Rauch-Tung-Striebel smoother (Rauch, Tung and Striebel, AIAA J. 3(8),
// 1965; Saerkkae, "Bayesian Filtering and Smoothing", 2013, eq. 8.6): one
// backward pass over what the forward filter recorded at each row, its
// prior x_k|k-1, P_k|k-1, the transition F_k that took the previous row's
// state there (the exact flow's over the row's own dt, or the Jacobian of
// an EKF step), and its posterior x_k|k, P_k|k. Within a segment, from the
// last row back,
//   C_k   = P_k|k F_k+1^T P_k+1|k^-1              (solved by LDLT, not inverted)
//   x_k|N = x_k|k + C_k (x_k+1|N - x_k+1|k)
//   P_k|N = P_k|k + C_k (P_k+1|N - P_k+1|k) C_k^T.
// A row without a fix (predicted) or with a rejected one (gated) is in the
// chain, its posterior its prior; a restart begins a new segment and a lost
// row has no estimate, so the segments are smoothed independently.
//
//   std::vector<SmootherRow<2>> rows = ...;   // one per log row, from the forward run
//   rts_smooth(rows);                         // rows[k].x, .P: now x_k|N, P_k|N
//
// Common mistake: taking F_k+1 from row k. The transition that links k to
// k+1 is the one made at row k+1, over the dt that ends there.

#include <cstddef>
#include <vector>

#include "filter/models/gaussian.hpp"

namespace tsp {

/// What a state model records of one step for the smoother, when asked
/// (`record_steps(true)`; off, a run pays nothing): the step's prior and
/// the transition F that made it. Generic over the scalar as the models are.
template <typename T, int N>
struct RecordedStep {
  VecT<T, N> x_prior = VecT<T, N>::Zero();
  MatT<T, N> P_prior = MatT<T, N>::Zero();
  MatT<T, N> F = MatT<T, N>::Identity();
};

/// How a row joins the rows before it.
enum class SmootherLink : unsigned char {
  None,   ///< no estimate (a lost row): no smoothed value
  Start,  ///< a track starts here (first fix, restart): no prior
  Chain,  ///< propagated from the previous row by F
};

/// What RTS needs of one forward row: 8 (2N + 3N^2) bytes and the link
/// (136 bytes a row for the paper's N = 2, 456 for cv, 688 for ctrv).
template <int N>
struct SmootherRow {
  SmootherLink link = SmootherLink::None;
  VecT<double, N> x_prior = VecT<double, N>::Zero();  ///< x_k|k-1 (Chain)
  MatT<double, N> P_prior = MatT<double, N>::Zero();  ///< P_k|k-1 (Chain)
  MatT<double, N> F = MatT<double, N>::Identity();    ///< from row k-1 to k (Chain)
  VecT<double, N> x = VecT<double, N>::Zero();        ///< x_k|k; x_k|N after rts_smooth
  MatT<double, N> P = MatT<double, N>::Zero();        ///< P_k|k; P_k|N after rts_smooth
};

/// Replaces each row's posterior by its smoothed mean and covariance, one
/// segment at a time. Where a prior covariance is not positive definite
/// (numerical trouble, as data), the row before it keeps its filtered
/// value and the pass goes on from there; returns how many rows did.
template <int N>
std::size_t rts_smooth(std::vector<SmootherRow<N>>& rows);

extern template std::size_t rts_smooth<2>(std::vector<SmootherRow<2>>&);
extern template std::size_t rts_smooth<4>(std::vector<SmootherRow<4>>&);
extern template std::size_t rts_smooth<5>(std::vector<SmootherRow<5>>&);

}  // namespace tsp
