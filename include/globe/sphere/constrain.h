// Feature-constrained spherical parametrization (beyond the paper; its §7 future work
// "consistent spherical parametrizations among several models"): a stretch-minimizing embedding
// of a mesh on S that puts some of its vertices (features) exactly on given target points, built
// through the coarse-to-fine scheme of §3.5 with the features kept in the progressive mesh:
//   progressive mesh with the features protected (they survive simplification to the coarsest
//     levels: ProgressiveMeshOptions::protected_vertices)
//   coarse level (#V ≈ coarse_vertices, every feature present): parametrize it, rotate it so its
//     features best match their targets (Kabsch), then a homotopy moves the features along great
//     circles to their targets: the rest of S follows a smooth rotation field (compactly
//     supported bumps around the features, interpolating exactly), a step is halved until every
//     spherical triangle stays positive, each step is relaxed with the features pinned; big
//     moves are cheap and safe there, since the few coarse triangles are large
//   refine to the full mesh with the features pinned: each vsplit's new vertex goes to the point
//     deepest inside the kernel of its ring; every ×growth of #V (and at the end) the map is
//     relaxed by all-vertex Newton steps and one-vertex passes (sphere/optimize.h,
//     fixed_vertices)
// Invariant: an embedding after every step. A feature that cannot reach its target without
// folding the map is reported by index. Feature files: one point per line, "v INDEX" or a bare
// INDEX (a vertex), or "f FACE b0 b1 b2" (a face and barycentrics, inserted as a new vertex by
// splitting the face). Pin files (globe param/remesh --pin) add a target point: docs/morph.md.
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

/// One line of a pin file: a surface point and the sphere point it must map to (normalized).
struct PinPoint {
  FeaturePoint point;
  Vec3 target = Vec3::Zero();
  int line = 0;  ///< line in the file (for messages)
};

/// Reads a pin file: one pin per line, "v INDEX x y z" (or "INDEX x y z") or
/// "f FACE b0 b1 b2 x y z" ('#' comments); the target (x, y, z) is normalized. Throws
/// globe::Error(IoError) "FILE:LINE: reason" quoting the line for a missing file or a malformed
/// line.
std::vector<PinPoint> read_pin_file(const std::filesystem::path& path);

/// Makes the pins of `path` vertices of `mesh` (make_feature_vertices) and returns their vertex
/// indices and targets. Throws globe::Error(InvalidInput) "FILE:LINE: reason" for an index out
/// of range, two pins on one vertex, or two pins with the same target.
void resolve_pins(Mesh& mesh, const std::filesystem::path& path, std::span<const PinPoint> pins,
                  std::vector<Index>& vertices, std::vector<Vec3>& targets);

struct ConstrainOptions {
  /// Coarse level where the features are moved: the progressive-mesh level with this many
  /// vertices (or the smallest one that has every feature, if more), ≥ 8.
  Index coarse_vertices = 200;
  /// Pinned refinement: relax every time #V grew by this factor (> 1).
  double growth = 2.0;
  /// All-vertex Newton steps (at most) per intermediate relaxation, and in the final one; each
  /// stops when a step lowers the energy by less than its tolerance.
  int level_newton_iterations = 20;
  double level_tolerance = 1e-3;
  int final_newton_iterations = 60;
  double final_tolerance = 2e-4;
  /// One-vertex passes after the Newton steps: visit cap per vertex and threshold, per level and
  /// at the end.
  double level_visits_per_vertex = 1.0;
  double final_visits_per_vertex = 3.0;
  double final_threshold = 1e-3;
  /// Homotopy at the coarse level. Widest warp bump around a feature, radians (0, π/2]; each
  /// bump is also at most half the distance to the nearest other feature.
  double warp_radius = 0.7;
  /// Largest move of a feature per step, as a fraction of its bump radius (0, 0.5]: the warp
  /// is then a diffeomorphism of S (its rotation field changes by < 1 per radian).
  double max_step = 0.25;
  /// Smallest step of t before a feature is declared unreachable (0, 0.1).
  double min_step = 1e-4;
  /// Relaxation after each homotopy step: optimize_sphere_map's visit cap per vertex and
  /// threshold.
  double step_visits_per_vertex = 2.0;
  double step_threshold = 1e-3;
  /// Parametrization of the coarse level (its effort; threads are taken from `threads`).
  int coarse_effort = 2;
  /// Worker threads of the Newton steps (0 = all cores; results do not depend on it).
  int threads = 0;
  StretchOptions stretch = {};  ///< energy of the relaxations (S → M)
};

struct ConstrainResult {
  Index coarse_vertices = 0;       ///< #V of the level where the features were moved
  int steps = 0;                   ///< accepted homotopy steps (coarse level)
  int rejected_steps = 0;          ///< steps halved because a triangle would have folded
  int levels = 0;                  ///< relaxations of the pinned refinement
  std::int64_t vertex_visits = 0;  ///< one-vertex optimizer visits
  double max_error = 0.0;          ///< max |s(f_i) − target_i| at the end (0 up to rounding)
  double max_distance = 0.0;       ///< largest start-to-target angle at the coarse level, rad
  Index flipped_triangles = 0;     ///< det[a, b, c] ≤ 0 at the end (0)
  double stretch_efficiency_before = 0.0;  ///< S → M of the map passed in
  double stretch_efficiency = 0.0;         ///< S → M after
  double seconds_pm = 0.0;                 ///< progressive mesh with the features protected
  double seconds_coarse = 0.0;             ///< coarse parametrization and homotopy
  double seconds_levels = 0.0;             ///< the pinned refinement's intermediate relaxations
  double seconds_final = 0.0;  ///< its final relaxation (the rest: vsplits and placement)
  double seconds = 0.0;        ///< total
};

/// Common sphere points for corresponding features of several models. Each model's map may be
/// turned freely (stretch does not change under rotations of S), so the targets t_i and
/// rotations R_m minimize Σ_m Σ_i |R_m f_mi − t_i|² (generalized Procrustes: alternately the
/// normalized means and each model's Kabsch rotation, from model 0's frame): every feature then
/// travels as little as the models' layouts allow, which keeps the constrained maps' extra
/// stretch low. `images[m][i]` = f_mi, model m's map at its feature i (unit vectors; k lists of
/// the same length ≥ 1). Throws globe::Error(InvalidInput) naming the feature if its images
/// cancel out (the feature files are probably not in the same order).
struct FeatureTargets {
  std::vector<Vec3> targets;    ///< t_i (unit)
  std::vector<Mat3> rotations;  ///< R_m (model 0's is not the identity in general)
  double max_angle = 0.0;       ///< largest angle between R_m f_mi and t_i, radians
};
FeatureTargets choose_feature_targets(const std::vector<std::vector<Vec3>>& images);

/// Replaces the embedding `sphere_points` (#V unit vectors, in/out; used only for
/// stretch_efficiency_before and as a check that the mesh can be embedded) by a
/// stretch-minimizing embedding with vertex `vertices[i]` exactly on `targets[i]` (unit
/// vectors), by the scheme above; progress stages "constrain pm", "constrain coarse",
/// "constrain". Throws globe::Error(InvalidInput) for mismatched sizes, an index out of range,
/// repeated vertices, targets closer than 1e-6 rad to each other, bad options, and
/// "NAME: feature I (vertex V) cannot reach its target without folding the map …" when the
/// constraints cannot be met.
ConstrainResult constrain_sphere_map(const Mesh& mesh, std::vector<Vec3>& sphere_points,
                                     std::span<const Index> vertices, std::span<const Vec3> targets,
                                     const ConstrainOptions& options = {},
                                     const Progress& progress = {});

}  // namespace globe
