#include "chargenav/core/memory.hpp"

#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace chargenav::detail {

void advise_huge_pages(void* p, std::size_t bytes) noexcept {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t huge = std::uintptr_t{1} << 21;
  if (p == nullptr || bytes < huge) return;
  const auto begin = reinterpret_cast<std::uintptr_t>(p);
  const auto lo = (begin + huge - 1) & ~(huge - 1);
  const auto hi = (begin + bytes) & ~(huge - 1);
  if (hi > lo) (void)madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
#if defined(MADV_POPULATE_WRITE)
  // NB: populate the whole range in one call: on this project's VMs every page-fault
  // exit costs ~10-20 us, and the edges of an array that is not 2 MB-aligned stay
  // 4 KB pages. Failure (old kernels) is harmless: the pages fault in as usual.
  constexpr std::uintptr_t page = 4096;
  const auto plo = (begin + page - 1) & ~(page - 1);
  const auto phi = (begin + bytes) & ~(page - 1);
  if (phi > plo) (void)madvise(reinterpret_cast<void*>(plo), phi - plo, MADV_POPULATE_WRITE);
#endif
#else
  (void)p;
  (void)bytes;
#endif
}

}  // namespace chargenav::detail
