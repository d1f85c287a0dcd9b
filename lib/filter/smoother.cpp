#include "filter/smoother.hpp"

#include <Eigen/Cholesky>

namespace tsp {

template <int N>
std::size_t rts_smooth(std::vector<SmootherRow<N>>& rows) {
  std::size_t kept = 0;
  // Row k is smoothed from row k + 1 when k + 1 chains to it; the last row
  // of a segment is its own smoothed value (x_N|N).
  for (std::size_t k1 = rows.size(); k1-- > 1;) {
    const SmootherRow<N>& next = rows[k1];
    SmootherRow<N>& row = rows[k1 - 1];
    if (next.link != SmootherLink::Chain || row.link == SmootherLink::None) continue;
    const Eigen::LDLT<MatT<double, N>> prior(next.P_prior);
    if (prior.info() != Eigen::Success || !(prior.vectorD().array() > 0).all()) {
      ++kept;
      continue;
    }
    // C^T = P_k+1|k^-1 F P_k|k, P symmetric.
    const MatT<double, N> C = prior.solve(next.F * row.P).transpose();
    row.x += C * (next.x - next.x_prior);
    row.P += C * (next.P - next.P_prior) * C.transpose();
    symmetrize(row.P);
  }
  return kept;
}

template std::size_t rts_smooth<2>(std::vector<SmootherRow<2>>&);
template std::size_t rts_smooth<4>(std::vector<SmootherRow<4>>&);
template std::size_t rts_smooth<5>(std::vector<SmootherRow<5>>&);

}  // namespace tsp
