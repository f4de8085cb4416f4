// The coarse-to-fine schedule of parametrize_sphere (paper §3.5), one row per effort level 0..5:
// how hard each vertex insertion, each intermediate level and the final level are optimized.
// Every decision that depends on the effort is a field of this table; nothing else in sphere/
// looks at SphereParamOptions::effort. Measured times and efficiencies per row: docs/sphere.md.
//
//   insert vsplit → ring_passes passes over its ring
//   every ×level_growth of #V: heal, ≤ level_newton_steps all-vertex Newton steps (level_tolerance)
//   the end: heal, ≤ final_newton_steps steps (final_tolerance), one-vertex pass (final_pass_…)
#pragma once

#include <array>

namespace globe {

/// One row of the effort schedule.
struct ParamSchedule {
  /// Passes over the 1-ring of each inserted vertex (each followed by the vertex again), after
  /// its first visit.
  int ring_passes = 1;
  /// A level (global relaxation) runs each time #V has grown by this factor (> 1), from the
  /// base tetrahedron's 4 on, and once at the end.
  double level_growth = 4.0;
  /// All-vertex projected-Newton steps (at most) per intermediate level (0 = none: the paper's
  /// one-vertex relaxation only) ...
  int level_newton_steps = 30;
  /// ... stopped once a step lowers the energy by less than this fraction.
  double level_tolerance = 1e-3;
  /// The same for the final level.
  int final_newton_steps = 30;
  double final_tolerance = 4e-4;
  /// After the final level's Newton steps: a one-vertex priority-queue pass that stops when the
  /// largest pending relative star-energy change is below this (>= 1: no such pass).
  double final_pass_threshold = 1.0;
  /// Integration accuracy while optimizing (StretchIntegration::PaperPieces only; the default
  /// exact integral has no pieces): pieces no longer than this chord. The reported efficiency is
  /// always measured with the caller's StretchOptions.
  double max_piece_chord = 0.3;
  /// Newton Hessians projected per face in chord space (drops each face's rotation curvature:
  /// cheaper, converges only linearly) instead of the exact 6×6 projection, whose last level
  /// converges to where scaled and translated copies agree to 1e-9 (tests/holes).
  bool chord_space_projection = true;
};

/// The schedule of each effort level, index = effort. Rows are ordered by thoroughness: each
/// row is at least as thorough as the one above it (tests/sphere/test_parametrize.cpp).
inline constexpr std::array<ParamSchedule, 6> kParamSchedules = {{
    {.ring_passes = 1,
     .level_growth = 4.0,
     .level_newton_steps = 20,
     .level_tolerance = 1e-3,
     .final_newton_steps = 5,
     .final_tolerance = 1e-3,
     .final_pass_threshold = 1.0,
     .max_piece_chord = 0.3,
     .chord_space_projection = true},
    {.ring_passes = 1,
     .level_growth = 4.0,
     .level_newton_steps = 30,
     .level_tolerance = 1e-3,
     .final_newton_steps = 10,
     .final_tolerance = 4e-4,
     .final_pass_threshold = 1.0,
     .max_piece_chord = 0.3,
     .chord_space_projection = true},
    {.ring_passes = 1,  // the default effort
     .level_growth = 4.0,
     .level_newton_steps = 30,
     .level_tolerance = 1e-3,
     .final_newton_steps = 30,
     .final_tolerance = 4e-4,
     .final_pass_threshold = 1.0,
     .max_piece_chord = 0.3,
     .chord_space_projection = true},
    {.ring_passes = 1,
     .level_growth = 2.0,
     .level_newton_steps = 30,
     .level_tolerance = 3e-4,
     .final_newton_steps = 60,
     .final_tolerance = 3e-5,
     .final_pass_threshold = 1.0,
     .max_piece_chord = 0.2,
     .chord_space_projection = true},
    {.ring_passes = 2,
     .level_growth = 2.0,
     .level_newton_steps = 40,
     .level_tolerance = 1e-4,
     .final_newton_steps = 100,
     .final_tolerance = 1e-5,
     .final_pass_threshold = 1.0,
     .max_piece_chord = 0.15,
     .chord_space_projection = true},
    {.ring_passes = 2,
     .level_growth = 2.0,
     .level_newton_steps = 60,
     .level_tolerance = 1e-5,
     .final_newton_steps = 200,
     .final_tolerance = 1e-6,
     .final_pass_threshold = 1e-5,
     .max_piece_chord = 0.1,
     .chord_space_projection = false},
}};

/// The schedule of effort 0..5. Throws globe::Error(InvalidInput) naming the range otherwise.
ParamSchedule param_schedule(int effort);

}  // namespace globe
