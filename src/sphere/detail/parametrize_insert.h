// Internal: vertex insertion of parametrize_sphere (paper §3.5 "vertex insertion"): each vsplit's
// new vertex is placed strictly inside the kernel of its ring's spherical polygon, then it, its
// ring (ParamSchedule::ring_passes passes) and it again are optimized one vertex at a time.
//
// The visits are queued as one task per vsplit and run at the end of a batch of vsplits, in the
// batch's final topology. VisitScheduler runs them in rounds: a task goes one round after the
// latest earlier task that wrote a vertex of the closed 1-ring of any vertex it writes, so the
// tasks of one round neither read nor write each other's vertices, and running a round's tasks
// in parallel (each task's visits in order) gives exactly what running the queue in order gives:
// the same map for any thread count.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <tbb/task_arena.h>

#include "sphere/detail/parametrize_state.h"

namespace globe::detail {

/// The queued vertex visits of one batch of vsplits and their parallel schedule.
class VisitScheduler {
 public:
  /// Parallel (state.threads workers) for the Newton vertex optimizer; PaperLineSearch draws
  /// random directions from one generator, so its visits run in queue order.
  explicit VisitScheduler(const ParamState& state);

  bool empty() const { return queue_.empty(); }
  /// Queues the visits of new vertex `vt` as one task: vt, then ring_passes × (its ring, vt).
  void queue_split(const ParamState& state, Index vt);
  /// Whether vsplit `split` (not yet applied) could interact with a queued task: a vertex of
  /// the closed 2-ring of split.vs — which holds every vertex its placement and visits read, and
  /// every vertex whose faces its refinement changes — is written by a queued task. Vsplits that
  /// do not are independent of the queue: applying them before the queue runs gives exactly
  /// the map of running the queue first (the batch is equivalent to one vsplit at a time).
  /// Tested as: the closed 1-ring of split.vs meets the closed 1-rings of the queued writes
  /// (marked here for the tasks queued since the last call, in the topology they were queued
  /// in, which the independent vsplits since then did not change).
  bool touches_queue(const ParamState& state, const Vsplit& split);
  /// Runs every queued visit (counted in state.result) and empties the queue.
  void run(ParamState& state);

 private:
  void visit(ParamState& state, VertexRelaxer& relaxer, Index v) const;
  void run_task(ParamState& state, VertexRelaxer& relaxer, int task) const;
  int schedule_rounds(const ParamState& state);

  std::vector<Index> queue_;             // the visits, task after task
  std::vector<std::size_t> task_start_;  // task t = queue_[task_start_[t], task_start_[t + 1])
  std::vector<int> last_round_;          // per vertex: the latest round that wrote it, or -1
  std::vector<std::uint8_t> reach_;      // per vertex: in the closed 1-ring of a queued write
  std::vector<Index> reached_;           // the vertices marked in reach_
  std::size_t reach_tasks_ = 0;          // tasks whose writes' 1-rings are marked
  std::vector<int> round_of_;            // per task
  std::vector<int> by_round_;            // tasks sorted by round (stable)
  std::vector<int> round_start_;         // round k = by_round_[round_start_[k], ...[k + 1])
  std::vector<std::unique_ptr<VertexRelaxer>> worker_relaxers_;  // per TBB slot
  std::optional<tbb::task_arena> arena_;
  std::vector<Index> ring_;  // scratch of queue_split
  int threads_ = 1;
};

/// A point strictly inside the kernel of new vertex `vt`'s ring (vsplit `split` just applied),
/// or a zero vector if the kernel is (numerically) empty.
Vec3 place_split_vertex(ParamState& state, const Vsplit& split, Index vt);

}  // namespace globe::detail
