// The sphere stage's parallel loop over an index range (faces, vertices): `threads` TBB workers
// in their own arena, or a plain loop for threads <= 1. Every body writes its own slots, so the
// result does not depend on the thread count.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "globe/core/types.h"

namespace globe::detail {

/// body(i) for every i in [lo, hi), on `threads` workers (serially if threads <= 1).
template <class F>
void parallel_range(Index lo, Index hi, int threads, const F& body) {
  if (threads <= 1) {
    for (Index i = lo; i < hi; ++i) body(i);
    return;
  }
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<Index>(lo, hi, 512),
        [&](const tbb::blocked_range<Index>& r) {
          for (Index i = r.begin(); i < r.end(); ++i) body(i);
        },
        tbb::simple_partitioner());
  });
}

}  // namespace globe::detail
