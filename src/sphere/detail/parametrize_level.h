// Internal: one level of parametrize_sphere's coarse-to-fine schedule (paper §3.5 "after each
// batch of vsplits, optimize all vertices"): heal the worst spots with one-vertex moves, then
// all-vertex projected-Newton steps (global_newton.h; new, not in the paper), and at the end an
// optional one-vertex priority-queue pass. Levels above SphereParamOptions::newton_max_vertices
// relax one vertex at a time instead of the Newton steps.
#pragma once

#include "sphere/detail/global_newton.h"
#include "sphere/detail/parametrize_state.h"

namespace globe::detail {

/// How hard one level is relaxed (a level's part of ParamSchedule).
struct LevelRelaxation {
  int newton_steps = 0;         ///< all-vertex Newton steps (at most; 0 = none)
  double tolerance = 0.0;       ///< ... stopped below this relative energy decrease
  double pass_threshold = 1.0;  ///< final one-vertex pass down to this priority (>= 1: none)
};

/// Healing: one-vertex relaxation seeded at the corners of the faces whose energy density is
/// far above the mean. Returns the number of seeds.
Index heal_worst_spots(ParamState& state);

/// Relaxes the current mesh as one level and appends its SphereParamLevel to state.result.
/// `prepared` (may be null) is the final level's Newton system, set up ahead. The level at the
/// input's #V (the final one) uses `prepared` and SphereParamOptions::reproducible's steps.
void relax_level(ParamState& state, const LevelRelaxation& level, PreparedNewtonSystem* prepared);

}  // namespace globe::detail
