// Internal: projected-Newton steps on all vertices at once (an addition to the paper's
// one-vertex-at-a-time relaxation, which converges slowly on smooth, low-frequency distortion).
// Per-face 6×6 Hessians of the stretch energy in tangent coordinates (finite differences of a
// frozen quadrature, 10 evaluations per face thanks to rotation invariance), projected to
// positive semi-definite in chord space (3×3), assembled into a fixed sparse pattern and solved
// by a supernodal Cholesky (CHOLMOD; nested-dissection order of the vertex graph on large
// levels). The step is backtracked until every spherical triangle stays positive, the
// spherical area stays 4π and the energy decreases (Armijo), so the map stays an embedding.
// (Measured and dropped: reusing a level's first factor to precondition CG on later steps —
// 20 CG iterations did not reach 1e-2 and the steps were worse than fresh factorizations.)
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "globe/core/types.h"
#include "globe/sphere/stretch.h"

namespace globe::detail {

/// The topology-only part of a Newton system (unknown numbering, nested-dissection order,
/// sparse pattern, CHOLMOD's symbolic analysis and the factor's storage), made by
/// prepare_newton_system before the sphere points exist — e.g. on the input mesh while the
/// progressive mesh is built, for the final level, which has the input's topology.
struct PreparedNewtonSystem;
struct PreparedNewtonSystemDeleter {
  void operator()(PreparedNewtonSystem* p) const;
};
using PreparedNewtonSystemPtr = std::unique_ptr<PreparedNewtonSystem, PreparedNewtonSystemDeleter>;

struct GlobalNewtonProblem {
  const std::vector<Face>* faces = nullptr;
  Index n_faces = 0;
  Index n_vertices = 0;
  const Vec3* positions = nullptr;  // scaled mesh positions
  Vec3* sphere = nullptr;           // in/out
  const double* face_weight = nullptr;
  const std::uint8_t* fixed = nullptr;      // may be null
  const FaceMetric* face_metric = nullptr;  // may be null: per-face inverse metric (stretch.h)
  /// May be null: a system prepared on the same faces in another vertex numbering (no fixed
  /// vertices); problem vertex v is its vertex prepared_vertex[v]. global_newton uses it (and
  /// changes it) instead of setting one up; ignored if the sizes do not match.
  PreparedNewtonSystem* prepared = nullptr;
  const Index* prepared_vertex = nullptr;
};

struct GlobalNewtonOptions {
  int max_iterations = 10;
  /// Stop when an accepted step lowers the energy by less than this fraction.
  double relative_tolerance = 1e-4;
  int threads = 1;
  /// Line searches on the quadrature planned at the step's start (smooth along the step)
  /// instead of the adaptive one, which jumps (global_newton.cpp); off = the adaptive one.
  bool smooth_line_search = false;
  /// ... and, once a step lowers the energy by less than this fraction, the plans are kept for
  /// the rest of the call.
  double freeze_plans_below = 1e-3;
  /// Face Hessians from 10 energy evaluations (rotation invariance, see global_newton.cpp)
  /// instead of 28; only without a metric.
  bool reduced_hessian = true;
  /// With reduced_hessian: project each face Hessian to positive semi-definite in chord space
  /// (a 3×3 eigen-decomposition, the triangle's rotation directions dropped) instead of
  /// clamping the eigenvalues of the full 6×6 (global_newton.cpp).
  bool chord_space_projection = true;
  /// Systems with at least this many free vertices are factorized in a nested-dissection
  /// order of the vertex graph (METIS) instead of CHOLMOD's AMD: less fill on surface meshes
  /// (igea's final level 2.6× fewer flops); below it the ordering costs more than it saves.
  int nested_dissection_vertices = 8192;
  /// Once a step lowers the energy by less than this fraction, every fresh step first tries
  /// the energy's own (unprojected) assembled Hessian plus exact_shift·‖g‖·I, and falls back
  /// to the projected one when that is not positive definite (0 = projected only). The
  /// projected Hessian drops each face's indefinite part, which cancels only in the sum, so
  /// with it alone Newton converges linearly (docs/robustness.md, "What reproducible does").
  double exact_hessian_below = 0.0;
  /// Levenberg-Marquardt shift of the exact Hessian, in units of the gradient's norm (the
  /// rotations are pinned, so the shift need not cover them and can be small enough to keep
  /// Newton quadratic). Where the shifted Hessian is not positive definite, the shift is raised
  /// by 10× up to exact_shift_raises times before the step falls back to the projected Hessian.
  double exact_shift = 0.01;
  int exact_shift_raises = 2;
  /// Polish: once the projected steps meet the stop rule, go on with exact-Hessian steps
  /// (exact_hessian_below's, from then on) until the relative Newton decrement of an exact
  /// step is below polish_decrement — Newton's quadratic end, which pins the minimum to ~1e-8
  /// where the projected steps' linear end leaves it ~1e-5 loose (docs/robustness.md). Steps
  /// count against max_iterations.
  bool polish = false;
  double polish_decrement = 1e-14;
  /// ... and while polishing, a projected step (where the exact Hessian is not positive
  /// definite) stops only when it gains less than this fraction.
  double polish_tolerance = 1e-10;
  /// Exact steps taken after the decrement fell below polish_decrement (their gains are below
  /// the energy's rounding, so they are accepted unless they visibly raise it): each squares
  /// the distance to the minimum once more.
  int polish_extra_steps = 2;
  /// After an accepted full step, try 2, 4, 8 times as long while the energy keeps falling.
  bool extrapolate = true;
  /// When the full step flips a triangle: bisection steps on feasibility alone for the longest
  /// feasible step, 0.9 of which is tried before halving (0 = plain halving from 1).
  int feasible_bisection = 6;
  /// Every line search starts at min(1, 0.9 × the exact longest feasible step: the first root
  /// on (0, 1/0.9] of each face's orientation cubic, min over faces) — a continuous function of
  /// the input — instead of "1 if feasible, else the feasibility bisection", whose 1/64 grid
  /// makes the step jump between inputs that differ in the last bits (feasible_bisection is
  /// then unused).
  bool exact_max_step = false;
  /// > 0: a small gain stops only if the Newton decrement -g·d is also below this multiple of
  /// the tolerance (relative), even after a full step.
  double decrement_stop = 0.0;
  /// Steps in a row (at most) that reuse the last factorization with a new gradient (0 =
  /// refactor at every step: plain projected Newton, the default). Measured at 3 (default
  /// effort): bunny -6 % CPU at 0.7158 instead of 0.7160, but cow 0.4356 -> 0.4336 and horse
  /// +7 % CPU (stale steps gained only about a third of a fresh one), so it stays off.
  int max_stale_steps = 0;
  /// Refactor when a stale step's relative decrease falls below this fraction of the previous
  /// step's.
  double stale_slowdown = 0.5;
  /// A small stale step stops only if the last fresh step gained less than this multiple of
  /// the tolerance; otherwise one more fresh step decides.
  double stale_stop_factor = 4.0;
};

struct GlobalNewtonStats {
  int iterations = 0;
  int factorizations = 0;
  int exact_attempts = 0;  ///< factorizations of the unprojected Hessian (exact_hessian_below)
  int exact_failures = 0;  ///< ... that were not positive definite
  int limited_steps = 0;   ///< exact_max_step: line searches that started below t = 1
  double energy_before = 0.0;
  double energy_after = 0.0;
  double seconds_hessian = 0.0;
  double seconds_solve = 0.0;
  double seconds_line_search = 0.0;
};

/// The system global_newton would set up for these faces (all vertices free), computed ahead.
/// Only the topology matters; the caller maps its vertices to `faces`' numbering through
/// GlobalNewtonProblem::prepared_vertex. Thread-safe with respect to other calls.
PreparedNewtonSystemPtr prepare_newton_system(const std::vector<Face>& faces, Index n_vertices,
                                              const GlobalNewtonOptions& options);

/// Up to `max_iterations` steps; stops when no step is accepted, or when an accepted step lowers
/// the energy by less than `relative_tolerance` and was either a full step or had a relative
/// Newton decrement below it (a short, backtracked step is not convergence). Results do not depend
/// on `threads`.
GlobalNewtonStats global_newton(const GlobalNewtonProblem& problem, const StretchOptions& stretch,
                                const GlobalNewtonOptions& options);

}  // namespace globe::detail
