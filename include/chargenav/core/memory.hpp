#pragma once
/// Large per-cell arrays and the cost of their first touch.
///
/// NB: on the VMs this project runs on, every 4 KB page fault costs ~10-20 us, so
/// first-touching a 38 MB array (16 B x 2.4 M cells) costs ~150 ms, more than the
/// computation that fills it. These helpers ask Linux for transparent huge pages and
/// populate the range in one call before the first touch; elsewhere they are no-ops.
#include <cstddef>
#include <vector>

namespace chargenav::detail {

/// Asks the kernel to back [p, p + bytes) with transparent huge pages (madvise
/// MADV_HUGEPAGE on the 2 MB-aligned interior) and to populate it (MADV_POPULATE_WRITE
/// where the kernel has it). Call it before the first touch. Harmless when refused.
void advise_huge_pages(void* p, std::size_t bytes) noexcept;

/// v = n copies of `value`; a newly allocated buffer is advised to huge pages first.
template <class T>
void assign_filled(std::vector<T>& v, std::size_t n, const T& value) {
  if (v.capacity() >= n) {
    v.assign(n, value);
    return;
  }
  std::vector<T> fresh;
  fresh.reserve(n);
  advise_huge_pages(fresh.data(), n * sizeof(T));
  fresh.resize(n, value);
  v.swap(fresh);
}

/// v = n zeros (value-initialised), advised like assign_filled.
template <class T>
void assign_zeros(std::vector<T>& v, std::size_t n) {
  assign_filled(v, n, T{});
}

}  // namespace chargenav::detail
