#pragma once
// Memory a run is about to fill, made ready in one go. A page fault costs
// about 10 us on the 2-core VMs tsp is measured on (a 72 MB vector filled
// row by row: 265 ms of faults, 12 ms on huge pages faulted in at once), and
// a 1 M row log fills a few hundred MB.
//
//   std::vector<Measurement> rows;
//   rows.reserve(n);
//   prepare_to_fill(rows.data(), rows.capacity() * sizeof(Measurement));

#include <cstddef>
#include <cstdint>

#include <sys/mman.h>

namespace tsp {

/// Asks for huge pages over [p, p + bytes) and faults it in; a hint only:
/// where the kernel says no, the memory is as it was. Small ranges are left.
inline void prepare_to_fill(void* p, std::size_t bytes) {
  constexpr std::size_t kPage = 4096, kWorthIt = 4u << 20;
  if (!p || bytes < kWorthIt) return;
  const auto begin = (reinterpret_cast<std::uintptr_t>(p) + kPage - 1) & ~(kPage - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(kPage - 1);
  void* const start = reinterpret_cast<void*>(begin);
  ::madvise(start, end - begin, MADV_HUGEPAGE);
#ifdef MADV_POPULATE_WRITE  // Linux 5.14
  ::madvise(start, end - begin, MADV_POPULATE_WRITE);
#endif
}

/// Asks for huge pages over [p, p + bytes), faulting nothing in: for room
/// reserved from a guess (a table's rows from its size in bytes), where
/// what is never filled must stay untouched. A hint only, as above.
inline void prefer_huge_pages(void* p, std::size_t bytes) {
  constexpr std::size_t kPage = 4096, kWorthIt = 4u << 20;
  if (!p || bytes < kWorthIt) return;
  const auto begin = (reinterpret_cast<std::uintptr_t>(p) + kPage - 1) & ~(kPage - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(kPage - 1);
  ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

}  // namespace tsp
