// Spherical parametrization M → S (paper §3.5): a stretch-minimizing embedding of a closed genus-0
// mesh on the unit sphere, computed coarse-to-fine over its progressive mesh.
//
//   base tetrahedron → regular tetrahedron on S
//   for each vsplit: place the new vertex strictly inside the kernel of its ring's spherical
//     polygon, then optimize it and its ring (optimize.h: every move stays in the 1-ring kernel;
//     the optimizations of a batch of vsplits run at the batch's end, independent ones in
//     parallel, with the result of running them in order);
//     each time #V grew by `level_growth` (and at the end): heal the worst spots with one-vertex
//     moves, then projected-Newton steps on all vertices until the energy stops decreasing (new,
//     not in the paper; docs/sphere.md)
//   efforts 3..5: a second such path from the base, the better map kept, then polished
//   rotate to the canonical orientation
//
// Invariant: the map is an embedding after every step (det[a, b, c] > 0 for every face).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "globe/core/progress.h"
#include "globe/mesh/mesh.h"
#include "globe/pm/progressive_mesh.h"
#include "globe/sphere/optimize.h"
#include "globe/sphere/parametrize_schedule.h"
#include "globe/sphere/stretch.h"

namespace globe {

struct SphereParamOptions {
  /// Time/quality trade-off 0..5: the row kParamSchedules[effort] (parametrize_schedule.h;
  /// measured times and efficiencies per effort in docs/sphere.md). From the default (2) up,
  /// each effort ends at least as high as the one below it (with the exact integral, up to the
  /// regularizer): 3..5 continue the default's path, add a second path and keep the better
  /// map, and differ only in how far they polish it.
  int effort = 2;
  /// Worker threads (0 = all cores). Results do not depend on it.
  int threads = 0;
  /// Seed for randomized choices (PaperLineSearch directions).
  std::uint64_t seed = 1;
  /// Vertex move method; PaperLineSearch reproduces the paper's optimizer.
  VertexOptimizer method = VertexOptimizer::Newton;
  /// Stretch metric; its direction must be SphereToSurface for M → S.
  StretchOptions stretch = {};
  /// Options of the progressive mesh built first (ignored if a PM is passed).
  ProgressiveMeshOptions pm = {};
  /// Rotate the result into the canonical orientation (see canonical_rotation()).
  bool canonical_orientation = true;
  /// Beyond the paper (§7): optional anisotropic metric on the sphere. metric(s) returns T(s),
  /// a symmetric 3x3 matrix whose restriction to the tangent plane at s is the metric (the normal
  /// part is ignored); the optimized S→M energy density becomes ½ tr(J T Jᵀ) instead of ½‖J‖²
  /// (J the Jacobian of S → M). With T = K Kᵀ, K the Jacobian of a domain map D → S, this
  /// minimizes the stretch of D → M. T is evaluated once per face, at its spherical centroid
  /// (FaceMetric in stretch.h). Empty = identity (the paper's metric). The reported efficiency
  /// is always the plain S → M one.
  std::function<Mat3(const Vec3&)> sphere_metric = {};

  /// Replaces the effort's row of the schedule (start from param_schedule(effort) and change
  /// what you study; e.g. level_newton_steps = final_newton_steps = 0 with PaperLineSearch is the
  /// paper's optimizer alone). `reproducible` still applies on top of it.
  std::optional<ParamSchedule> schedule = std::nullopt;
  /// Issue 6's scale/position invariance (docs/robustness.md): the final level converged to its
  /// minimum — exact-Hessian Newton steps (rotations pinned) once a step gains < 1e-6, until the
  /// Newton decrement is at the energy's rounding level (at most 1000 steps, whatever the
  /// schedule) — the coarser levels as the effort has them (plus the smooth line search for
  /// PaperPieces). Where scaled and translated copies reach one minimum, their efficiencies
  /// agree to ~1e-11 and their remeshes' PSNR to 1e-6 dB; some models have several nearby
  /// minima that the copies split between. Costs several times the default's time. Per-model
  /// numbers: docs/robustness.md.
  bool reproducible = false;
  /// Levels with more vertices than this replace the all-vertex Newton steps by a one-vertex
  /// relaxation in parallel sweeps (up to 4 visits per vertex): the sparse Cholesky grows like
  /// n^1.5 and dominates beyond ~200k vertices, while coarse-to-fine has already fixed the
  /// low frequencies there.
  Index newton_max_vertices = 200000;
};

/// One global relaxation of the coarse-to-fine schedule (a "level").
struct SphereParamLevel {
  Index vertices = 0;          ///< #V of the progressive mesh at that point
  int newton_iterations = 0;   ///< accepted all-vertex Newton steps
  int factorizations = 0;      ///< sparse Cholesky factorizations (steps reuse the last one)
  Index healed_vertices = 0;   ///< seeds of the healing pass
  double energy_before = 0.0;  ///< optimized energy (with regularizer) entering the level
  double energy_after = 0.0;
  double seconds = 0.0;
};

struct SphereParamResult {
  /// #V unit vectors, one per input vertex, in input order.
  std::vector<Vec3> sphere_points;
  double stretch_efficiency = 0.0;  ///< S → M, without regularizer (stretch.h)
  double rms_stretch = 0.0;
  double linf_stretch = 0.0;
  Index flipped_triangles = 0;  ///< always 0 for a successful run
  double min_spherical_area = 0.0;
  double spherical_area = 0.0;           ///< 4π for an embedding
  std::int64_t vertex_visits = 0;        ///< single-vertex optimizations performed
  int global_relaxations = 0;            ///< full priority-queue passes
  int global_newton_iterations = 0;      ///< accepted all-vertex Newton steps
  int global_newton_factorizations = 0;  ///< their sparse Cholesky factorizations
  double seconds_newton_hessians = 0.0;  ///< of seconds_param: face Hessians + assembly
  double seconds_newton_solves = 0.0;    ///< of seconds_param: sparse Cholesky
  double seconds_insertion = 0.0;  ///< of seconds_param: vsplits, kernel placement, ring visits
  /// Every global relaxation, coarse to fine: the first path's, then a second path's (efforts
  /// 3..5: from 4 vertices again) and the polish of the kept map.
  std::vector<SphereParamLevel> levels;
  bool converged = true;       ///< false if a visit cap stopped a pass early
  double seconds_pm = 0.0;     ///< building the progressive mesh
  double seconds_param = 0.0;  ///< coarse-to-fine optimization
  double seconds_total = 0.0;
  int threads = 1;  ///< threads used

  /// Takes the map's statistics from a measure_stretch of it (efficiency, rms and L∞ stretch,
  /// flipped triangles, spherical areas).
  void set_stretch_statistics(const StretchResult& measured);
};

/// Parametrizes a closed genus-0 manifold triangle mesh onto the unit sphere. Builds the
/// progressive mesh first (progress stage "pm"), then runs stage "param" (fraction = vertices
/// inserted / total). Throws globe::Error(InvalidInput) for a mesh that is not closed genus-0
/// manifold (from build_progressive_mesh) or bad options, "cancelled" if progress returns false.
SphereParamResult parametrize_sphere(const Mesh& mesh, const SphereParamOptions& options = {},
                                     const Progress& progress = {});

/// The same from an already built progressive mesh of `mesh` (seconds_pm = 0).
SphereParamResult parametrize_sphere(const Mesh& mesh, const ProgressiveMesh& pm,
                                     const SphereParamOptions& options = {},
                                     const Progress& progress = {});

/// Canonical orientation: the rotation R (det +1) minimizing Σ_v A_v |R s_v − (x_v − x̄)/ρ|²
/// (A_v the vertex area, x̄ the area-weighted centroid, ρ a scale), i.e. the sphere is turned to
/// best match the directions of the centred surface (orthogonal Procrustes, via SVD). Returns R;
/// apply it as s ↦ R s.
Mat3 canonical_rotation(const Mesh& mesh, const std::vector<Vec3>& sphere_points);

}  // namespace globe
