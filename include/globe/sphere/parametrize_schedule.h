// The coarse-to-fine schedule of parametrize_sphere (paper §3.5), one row per effort level 0..5:
// how hard each vertex insertion, each intermediate level and the final level are optimized.
// Every decision that depends on the effort is a field of this table; nothing else in sphere/
// looks at SphereParamOptions::effort. Measured times and efficiencies per row: docs/sphere.md.
//
//   path: insert vsplit → ring_passes passes over its ring
//         every ×level_growth of #V: heal, ≤ level_newton_steps all-vertex Newton steps
//         (level_tolerance)
//         the end: heal, ≤ final_newton_steps steps (final_tolerance)
//   second path (second_path_growth > 0): the same from the base again, with the second_path_
//         fields in place of the path's; the map of higher S → M efficiency is kept
//   polish of the kept map: heal, ≤ polish_newton_steps steps (polish_tolerance), then a
//         one-vertex pass (final_pass_threshold)
//
// Why higher efforts are built this way: different coarse-to-fine paths end in different nearby
// minima (knight: 0.3192 at the default's path, 0.3176 at a thorough one's, both converged), so a
// higher effort that follows another path can end lower. Efforts 3..5 follow the default's path
// (continued further: Newton steps only lower the energy) and a thorough second one, keep the
// better, and differ only in the polish, which continues the same map further: each effort ends
// at least as high as the one below it (up to the regularizer, which is not in the efficiency).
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
  /// At the end (after the polish, else after the final level): a one-vertex priority-queue
  /// pass that stops when the largest pending relative star-energy change is below this (>= 1:
  /// no such pass).
  double final_pass_threshold = 1.0;
  /// Integration accuracy while optimizing (StretchIntegration::PaperPieces only; the default
  /// exact integral has no pieces): pieces no longer than this chord. The reported efficiency is
  /// always measured with the caller's StretchOptions.
  double max_piece_chord = 0.3;
  /// A second coarse-to-fine path from the base tetrahedron, with these in place of
  /// ring_passes, level_growth, level_newton_steps and level_tolerance (its final level as the
  /// first path's): the map of higher S → M efficiency is kept. 0 = no second path.
  double second_path_growth = 0.0;
  int second_path_ring_passes = 1;
  int second_path_level_steps = 30;
  double second_path_level_tolerance = 1e-3;
  /// Newton steps (at most) on the kept map after the final level(s), continuing them, stopped
  /// once a step lowers the energy by less than polish_tolerance (0 = none).
  int polish_newton_steps = 0;
  double polish_tolerance = 1e-3;
};

/// The schedule of each effort level, index = effort. Rows are ordered by thoroughness: each
/// row is at least as thorough as the one above it (tests/sphere/test_parametrize.cpp).
inline constexpr std::array<ParamSchedule, 6> kParamSchedules = {{
    // Efforts 0..2: one path, differing only in how far its final level runs, so each continues
    // the steps of the one below and ends at least as low in energy.
    {.ring_passes = 1,
     .level_growth = 4.0,
     .level_newton_steps = 30,
     .level_tolerance = 1e-3,
     .final_newton_steps = 5,
     .final_tolerance = 1e-3,
     .final_pass_threshold = 1.0,
     .max_piece_chord = 0.3},
    {.ring_passes = 1,
     .level_growth = 4.0,
     .level_newton_steps = 30,
     .level_tolerance = 1e-3,
     .final_newton_steps = 10,
     .final_tolerance = 4e-4,
     .final_pass_threshold = 1.0,
     .max_piece_chord = 0.3},
    {.ring_passes = 1,  // the default effort
     .level_growth = 4.0,
     .level_newton_steps = 30,
     .level_tolerance = 1e-3,
     .final_newton_steps = 30,
     .final_tolerance = 4e-4,
     .final_pass_threshold = 1.0,
     .max_piece_chord = 0.3},
    // Efforts 3..5: the default's path (its final level continued to 60 @ 3e-5) and a second,
    // thorough path (vertex insertion relaxed every ×2 of #V, levels to 3e-4); the better map
    // is kept, then polished. The three rows differ only in the polish (docs/sphere.md).
    {.ring_passes = 1,
     .level_growth = 4.0,
     .level_newton_steps = 30,
     .level_tolerance = 1e-3,
     .final_newton_steps = 60,
     .final_tolerance = 3e-5,
     .final_pass_threshold = 1.0,
     .max_piece_chord = 0.2,
     .second_path_growth = 2.0,
     .second_path_ring_passes = 1,
     .second_path_level_steps = 30,
     .second_path_level_tolerance = 3e-4,
     .polish_newton_steps = 0,
     .polish_tolerance = 1e-3},
    {.ring_passes = 1,
     .level_growth = 4.0,
     .level_newton_steps = 30,
     .level_tolerance = 1e-3,
     .final_newton_steps = 60,
     .final_tolerance = 3e-5,
     .final_pass_threshold = 1.0,
     .max_piece_chord = 0.15,
     .second_path_growth = 2.0,
     .second_path_ring_passes = 1,
     .second_path_level_steps = 30,
     .second_path_level_tolerance = 3e-4,
     .polish_newton_steps = 100,
     .polish_tolerance = 1e-5},
    {.ring_passes = 1,
     .level_growth = 4.0,
     .level_newton_steps = 30,
     .level_tolerance = 1e-3,
     .final_newton_steps = 60,
     .final_tolerance = 3e-5,
     .final_pass_threshold = 1e-5,
     .max_piece_chord = 0.1,
     .second_path_growth = 2.0,
     .second_path_ring_passes = 1,
     .second_path_level_steps = 30,
     .second_path_level_tolerance = 3e-4,
     .polish_newton_steps = 200,
     .polish_tolerance = 1e-6},
}};

/// The schedule of effort 0..5. Throws globe::Error(InvalidInput) naming the range otherwise.
ParamSchedule param_schedule(int effort);

}  // namespace globe
