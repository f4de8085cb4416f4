// Transparent huge pages for large arrays that are written once in full (the sphere stage's
// Cholesky factor, the metrics' closest-point tree): on a virtual machine every 4 KiB page fault
// is expensive, and a 2 MiB page replaces 512 of them. A hint only: the results never depend on it.
#pragma once

#include <cstddef>

namespace globe {

/// Asks the kernel (madvise MADV_HUGEPAGE) for huge pages on the 2 MiB-aligned part of
/// [begin, begin + bytes), before anything touches that memory. Does nothing where the range
/// holds no whole huge page or the system does not support it; never fails.
void advise_huge_pages(const void* begin, std::size_t bytes);

}  // namespace globe
