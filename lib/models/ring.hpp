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

namespace tsp {

/// A growing ring of samples addressed by a global index that counts every
/// sample ever pushed: the oldest are dropped from the front, the newest
/// added at the back, and `at(g)` is one mask away (a std::deque of large
/// elements divided by its block size on every access).
template <typename V>
class IndexedRing {
 public:
  void push_back(const V& x) {
    if (size_ == buf_.size()) grow();
    buf_[(first_ + size_) & mask_] = x;
    ++size_;
  }
  void pop_front() {
    ++first_;
    --size_;
  }
  void clear() { first_ += size_, size_ = 0; }
  bool empty() const { return size_ == 0; }
  std::size_t size() const { return size_; }
  /// Global index of the oldest and of the newest sample (not empty).
  std::size_t first() const { return first_; }
  std::size_t last() const { return first_ + size_ - 1; }
  const V& at(std::size_t g) const { return buf_[g & mask_]; }
  V& at(std::size_t g) { return buf_[g & mask_]; }
  const V& front() const { return at(first_); }
  const V& back() const { return at(last()); }
  V& back() { return at(last()); }

 private:
  void grow() {
    std::vector<V> bigger(buf_.empty() ? 64 : 2 * buf_.size());
    const std::size_t mask = bigger.size() - 1;
    for (std::size_t g = first_; g < first_ + size_; ++g)
      bigger[g & mask] = buf_[g & mask_];
    buf_.swap(bigger);
    mask_ = mask;
  }
  std::vector<V> buf_;
  std::size_t mask_ = 0, first_ = 0, size_ = 0;
};

}  // namespace tsp
