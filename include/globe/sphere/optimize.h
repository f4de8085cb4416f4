// Embedding-preserving relaxation of a spherical map (paper §3.5 "vertex optimization", also used
// for the stretch-optimized domain maps D → S of §4.2). Each vertex in turn minimizes the stretch
// energy of its incident faces (stretch.h, either direction) while staying strictly inside the
// kernel of its 1-ring: every accepted move keeps every incident spherical triangle positively
// oriented (det > 0 with a relative tolerance), so an embedding stays an embedding.
// Vertices are scheduled by a priority queue ordered by how much their neighbourhood changed.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "globe/core/progress.h"
#include "globe/sphere/stretch.h"

namespace globe {

/// How one vertex is moved.
enum class VertexOptimizer {
  /// Newton steps in the tangent plane (finite-difference gradient and Hessian of the local
  /// energy),
  /// backtracking line search kept inside the kernel. Default.
  Newton,
  /// The paper's: great-circle searches in random directions with bracketed parabolic
  /// minimization (reproducible comparison; slower).
  PaperLineSearch,
};

struct SphereOptimizeOptions {
  /// Stretch metric (direction, regularizer, integration accuracy, hole weight).
  StretchOptions stretch = {};
  /// Vertex move method.
  VertexOptimizer method = VertexOptimizer::Newton;
  /// #V flags (or empty): vertices with a non-zero flag never move.
  std::vector<std::uint8_t> fixed_vertices = {};
  /// Stop when the largest pending neighbourhood change (relative energy decrease) is below this.
  double convergence_threshold = 1e-3;
  /// Safety cap on vertex optimizations, as a multiple of #V.
  double max_visits_per_vertex = 30.0;
  /// Random directions per visit for PaperLineSearch.
  int line_search_directions = 4;
  /// Seed for PaperLineSearch's directions (results are deterministic for a seed).
  std::uint64_t seed = 1;
  /// Pinning (feature constraints, morph/features.h): up to this many projected-Newton steps
  /// on all free vertices at once (parametrize.h's global relaxation, fixed_vertices held) run
  /// before the one-vertex passes; they remove the low-frequency distortion the one-vertex
  /// passes converge slowly on. Each step stays an embedding. 0 = none (default).
  int newton_iterations = 0;
  /// ... stopping once a step lowers the energy by less than this fraction.
  double newton_tolerance = 1e-4;
  /// ... on this many threads (0 = all cores; results do not depend on it).
  int threads = 0;
};

struct SphereOptimizeResult {
  double energy_before = 0.0;  ///< total weighted energy (with regularizer, A_M = 4π)
  double energy_after = 0.0;
  std::int64_t vertex_visits = 0;  ///< vertex optimizations performed
  std::int64_t moves_accepted = 0;
  bool converged = false;  ///< false if max_visits_per_vertex stopped it
  double seconds = 0.0;
};

/// Relaxes `sphere_points` (#V unit vectors, in/out) to lower the stretch energy of `mesh`.
/// Precondition: the map is an embedding (every spherical triangle positive); it stays one.
/// Throws globe::Error(InvalidInput) if sizes differ, a flag array has the wrong size, or a
/// spherical triangle is not positively oriented on entry.
SphereOptimizeResult optimize_sphere_map(const Mesh& mesh, std::vector<Vec3>& sphere_points,
                                         const SphereOptimizeOptions& options = {},
                                         const Progress& progress = {});

}  // namespace globe
