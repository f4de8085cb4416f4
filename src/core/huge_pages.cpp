#include "globe/core/huge_pages.h"

#include <sys/mman.h>

#include <cstdint>

namespace globe {

void advise_huge_pages(const void* begin, std::size_t bytes) {
  constexpr std::uintptr_t kHuge = std::uintptr_t{1} << 21;
  const auto first = reinterpret_cast<std::uintptr_t>(begin);
  const std::uintptr_t lo = (first + kHuge - 1) & ~(kHuge - 1), hi = (first + bytes) & ~(kHuge - 1);
  if (hi > lo) madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
}

}  // namespace globe
