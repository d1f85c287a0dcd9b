#pragma once
// A fixed-capacity ring buffer of the newest samples: the sliding windows of
// the rotation fit (circle_fit.hpp) keep their positions, differences and
// pairs in these, so a window costs no allocation per sample.

#include <cstddef>
#include <vector>

namespace tsp {

/// A fixed-capacity ring, newest last; no division per access.
template <typename V>
class Ring {
 public:
  explicit Ring(std::size_t capacity) : v_(capacity), n_(capacity) {}
  void push(const V& x) {
    v_[head_] = x;
    head_ = head_ + 1 == n_ ? 0 : head_ + 1;
  }
  /// The k-th newest element (0: the newest), k < capacity.
  const V& ago(std::size_t k) const {
    std::size_t i = head_ + n_ - 1 - k;
    if (i >= n_) i -= n_;
    return v_[i];
  }

 private:
  std::vector<V> v_;
  std::size_t n_;  // v_.size(), kept: from the pointers it costs a multiply per access
  std::size_t head_ = 0;
};

}  // namespace tsp
