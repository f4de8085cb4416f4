// Feature-constrained spherical parametrization (beyond the paper; its §7 future work
// "consistent spherical parametrizations among several models"): given an embedding of a mesh
// on S and target sphere points for some of its vertices (features), move the features onto
// their targets while the map stays an embedding and its stretch stays low. A homotopy:
//   t = 0 … 1 in adaptive steps: each feature f_i moves along the great circle from its start to
//     its target; the rest of the sphere follows a smooth local warp (a rotation field, the sum
//     of compactly supported bumps centred on the features, each no wider than half the distance
//     to the nearest other feature, so each feature moves exactly as told); the step is halved
//     until every spherical triangle stays positive; then the embedding-preserving optimizer
//     (sphere/optimize.h) relaxes every other vertex with the features pinned (fixed_vertices).
//   final relaxation with the features pinned.
// A feature that cannot advance without folding the map (the step fell below min_step) is
// reported by index. Feature files: one point per line, "v INDEX" or a bare INDEX (a vertex),
// or "f FACE b0 b1 b2" (a face and barycentrics, inserted as a new vertex by splitting the face).
#pragma once

#include <array>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "globe/core/progress.h"
#include "globe/mesh/mesh.h"
#include "globe/sphere/stretch.h"

namespace globe {

/// A surface point named by a vertex (vertex ≥ 0) or by a face and barycentrics (face ≥ 0).
struct FeaturePoint {
  Index vertex = -1;
  Index face = -1;
  std::array<double, 3> bary{0.0, 0.0, 0.0};  ///< face only: ≥ 0, summing to 1
};

/// Reads a feature file (format above; '#' starts a comment). Throws globe::Error(IoError) with
/// "FILE:LINE: reason" for a missing file or a malformed line.
std::vector<FeaturePoint> read_feature_file(const std::filesystem::path& path);

/// Makes every feature a vertex of `mesh`: vertex features are checked (index in range),
/// face features split their face into three at the point (attributes interpolated, hole flag
/// kept). Returns the feature vertex indices. Throws globe::Error(InvalidInput) naming mesh.name
/// and the feature for an index out of range, barycentrics that are negative, do not sum to 1
/// or lie on an edge (give the vertex, or a point inside the face), two face features in one
/// face, or two features on one vertex.
std::vector<Index> make_feature_vertices(Mesh& mesh, std::span<const FeaturePoint> features);

/// Reads a pin file: one target sphere point per line, "VERTEX x y z" (normalized; '#'
/// comments). Throws globe::Error(IoError) "FILE:LINE: reason".
void read_pin_file(const std::filesystem::path& path, std::vector<Index>& vertices,
                   std::vector<Vec3>& targets);

struct ConstrainOptions {
  /// Widest warp bump around a feature, radians (0, π/2]; each bump is also at most half the
  /// distance to the nearest other feature.
  double warp_radius = 0.7;
  /// Largest move of a feature per step, as a fraction of its bump radius (0, 0.5]: the warp
  /// is then a diffeomorphism of S (its rotation field changes by < 1 per radian).
  double max_step = 0.25;
  /// Smallest step of t before a feature is declared unreachable (0, 0.1).
  double min_step = 1e-4;
  /// Relaxation after each step (of the vertices the warp moved): optimize_sphere_map's visit
  /// cap per vertex and threshold.
  double step_visits_per_vertex = 1.0;
  double step_threshold = 1e-2;
  /// Final relaxation with the features pinned: all-vertex Newton steps (at most), then
  /// one-vertex passes.
  int final_newton_iterations = 60;
  double final_visits_per_vertex = 5.0;
  double final_threshold = 1e-3;
  StretchOptions stretch = {};  ///< energy of the relaxations (S → M)
};

struct ConstrainResult {
  int steps = 0;                   ///< accepted homotopy steps
  int rejected_steps = 0;          ///< steps halved because a triangle would have folded
  std::int64_t vertex_visits = 0;  ///< optimizer visits (steps and final relaxation)
  double max_error = 0.0;          ///< max |s(f_i) − target_i| at the end (0 up to rounding)
  double max_distance = 0.0;       ///< largest start-to-target angle of a feature, radians
  Index flipped_triangles = 0;     ///< det[a, b, c] ≤ 0 at the end (0)
  double stretch_efficiency_before = 0.0;
  double stretch_efficiency = 0.0;  ///< S → M after
  double seconds = 0.0;
};

/// Moves vertex `vertices[i]` of the embedding `sphere_points` (#V unit vectors, in/out) onto
/// `targets[i]` (unit vectors) by the homotopy above; progress stage "constrain". Throws
/// globe::Error(InvalidInput) for mismatched sizes, an index out of range, repeated vertices,
/// targets closer than 1e-6 rad to each other, a map that is not an embedding on entry, and
/// "NAME: feature I (vertex V) cannot reach its target without folding the map …" when a step
/// cannot be taken.
ConstrainResult constrain_sphere_map(const Mesh& mesh, std::vector<Vec3>& sphere_points,
                                     std::span<const Index> vertices, std::span<const Vec3> targets,
                                     const ConstrainOptions& options = {},
                                     const Progress& progress = {});

}  // namespace globe
