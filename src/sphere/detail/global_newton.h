// Internal: projected-Newton steps on all vertices at once (an addition to the paper's
// one-vertex-at-a-time relaxation, which converges slowly on smooth, low-frequency distortion).
// Three parts:
//   assembly (newton_assembly.h): per-face 6×6 Hessians of the stretch energy in tangent
//     coordinates (finite differences of a frozen quadrature along the face's three shape
//     directions, 10 evaluations thanks to rotation invariance), projected to positive
//     semi-definite in chord space (3×3), scatter-added into a fixed sparse pattern;
//   solve (newton_solve.h): supernodal Cholesky (CHOLMOD; nested-dissection order of the
//     vertex graph on large levels), symbolic analysis once per level;
//   line search (newton_line_search.h): backtracked until every spherical triangle stays
//     positive, the spherical area stays 4π and the energy decreases (Armijo), so the map stays
//     an embedding.
// Measured and dropped (bench/RESULTS.md): CG preconditioned by a level's first factor, lagged
// factorizations (Shamanskii), the absolute-value eigenvalue projection, the 6×6 clamp at the
// default effort.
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
  /// instead of the adaptive one, which jumps (PaperPieces integration only; the exact integral
  /// has no plans); the plans are kept for the rest of the call once a step gains < 1e-3.
  bool smooth_line_search = false;
  /// Project each face Hessian to positive semi-definite in chord space (a 3×3
  /// eigen-decomposition, the triangle's rotation directions dropped) instead of clamping the
  /// eigenvalues of the full 6×6 (newton_assembly.cpp).
  bool chord_space_projection = true;
  /// Systems with at least this many free vertices are factorized in a nested-dissection
  /// order of the vertex graph (METIS) instead of CHOLMOD's AMD: less fill on surface meshes
  /// (igea's final level 2.6× fewer flops); below it the ordering costs more than it saves.
  int nested_dissection_vertices = 8192;
  /// Once a step lowers the energy by less than this fraction, every step first tries the
  /// energy's own (unprojected) assembled Hessian plus a Levenberg-Marquardt shift ∝ ‖g‖ with
  /// the rotations pinned, and falls back to the projected one where that is not positive
  /// definite (0 = projected only). The projected Hessian drops each face's indefinite part,
  /// which cancels only in the sum, so with it alone Newton converges linearly
  /// (docs/robustness.md, "What reproducible does").
  double exact_hessian_below = 0.0;
  /// Polish: once the projected steps meet the stop rule, go on with exact-Hessian steps until
  /// the relative Newton decrement of an exact step is at the energy's rounding level —
  /// Newton's quadratic end, which pins the minimum to ~1e-8 where the projected steps' linear
  /// end leaves it ~1e-5 loose (docs/robustness.md). Steps count against max_iterations.
  bool polish = false;
};

struct GlobalNewtonStats {
  int iterations = 0;
  int factorizations = 0;
  int exact_attempts = 0;  ///< factorizations of the unprojected Hessian (exact_hessian_below)
  int exact_failures = 0;  ///< ... that were not positive definite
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
