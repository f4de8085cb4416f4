// Internal: one-vertex stretch minimization inside the kernel of its 1-ring (the stretch star of
// relax_moves.h's optimizer), shared by optimize_sphere_map and parametrize_sphere. A "star" is
// gathered per visit into small flat arrays (mesh corners in the face's CCW order starting at the
// vertex, the two other sphere points, the face weight), so the hot loop never touches the global
// adjacency.
#pragma once

#include <cstdint>
#include <functional>
#include <random>
#include <span>
#include <vector>

#include "globe/core/types.h"
#include "globe/sphere/optimize.h"
#include "relax_moves.h"  // same directory: the tests include this header by path
#include "stretch_plan.h"

namespace globe::detail {

struct StarFace {
  MeshTriangleData mesh;  // of the mesh positions (scaled to A_M = 4π): the vertex, then the
                          // other two CCW
  Vec3 sb, sc;            // sphere points of the other two corners
  double weight;
  const FaceMetric* metric;  // null = identity (SphereParamOptions::sphere_metric)
};

/// Reusable per-thread scratch for optimizing one vertex.
class VertexRelaxer {
 public:
  VertexRelaxer(const StretchOptions& stretch, VertexOptimizer method, int directions,
                std::uint64_t seed)
      : stretch_(stretch), method_(method), directions_(directions), rng_(seed) {}

  /// Gathers the star of v: `vf` are v's incident face ids into `faces`.
  /// `face_metric` (may be null) must outlive the use of the gathered star.
  void gather(Index v, std::span<const Index> vf, const std::vector<Face>& faces,
              const Vec3* positions, const Vec3* sphere, const double* face_weight,
              const FaceMetric* face_metric = nullptr);

  /// Energy of the gathered star with the vertex at p (+inf if degenerate).
  double energy(const Vec3& p) const;
  /// All star triangles positive (det > tol · chord²) with the vertex at p.
  bool feasible(const Vec3& p) const;
  /// Distance from p to the nearest ring vertex.
  double local_scale(const Vec3& p) const;
  bool empty() const { return star_.empty(); }
  VertexOptimizer method() const { return method_; }

  using Outcome = MoveOutcome;
  /// One optimization of the gathered vertex from its current point p (relax_moves.h: Newton
  /// moves, or the paper's line search).
  Outcome optimize(const Vec3& p, int iterations = 1);

  std::span<const StarFace> star() const { return star_; }

 private:
  StretchOptions stretch_;
  VertexOptimizer method_;
  int directions_;
  std::mt19937_64 rng_;
  std::vector<StarFace> star_;
};

/// Point strictly inside the kernel of the gathered star (every star triangle positive), or a
/// zero vector if none was found. Tries the normalized centroid of the ring first; otherwise
/// `hint` (unit), a point of the kernel's closure whose neighbourhood in the tangent direction
/// `hint_direction` is inside the kernel, then bisects from there toward the centroid.
Vec3 kernel_point(const VertexRelaxer& star, const Vec3& hint, const Vec3& hint_direction);

/// Priority-queue driven relaxation of vertices [0, n_vertices) of a mesh given by faces and
/// per-vertex incident face lists. Used by optimize_sphere_map and the coarse-to-fine stage.
struct RelaxProblem {
  const std::vector<Face>* faces = nullptr;
  std::function<std::span<const Index>(Index)> vertex_faces;  // incident faces (unordered)
  const Vec3* positions = nullptr;                            // scaled mesh positions
  Vec3* sphere = nullptr;                                     // in/out
  const double* face_weight = nullptr;
  const FaceMetric* face_metric = nullptr;  // may be null
  const std::uint8_t* fixed = nullptr;      // may be null
  Index n_vertices = 0;
};

struct RelaxStats {
  std::int64_t visits = 0;
  std::int64_t moves = 0;
  bool converged = true;
};

/// Optimizes vertices by a max-priority queue on neighbourhood change; every vertex of `seeds`
/// (or all if empty) starts with priority +inf. Stops when the top priority < threshold or after
/// max_visits visits.
RelaxStats relax_vertices(const RelaxProblem& problem, VertexRelaxer& relaxer,
                          std::span<const Index> seeds, double threshold, std::int64_t max_visits);

/// The same relaxation as relax_vertices from all vertices, in sweeps instead of a queue, on
/// `threads` workers: each sweep visits, in id order, every vertex whose priority (as
/// relax_vertices keeps it) is >= threshold, until none is or max_visits visits are done. A
/// sweep runs in rounds — a vertex one round after its latest earlier neighbour in the sweep —
/// so a round's vertices are pairwise non-adjacent and the sweep gives exactly the map of
/// visiting its vertices one after another: the result does not depend on the thread count.
/// PaperLineSearch (one random generator) runs on the calling thread.
RelaxStats relax_sweeps(const RelaxProblem& problem, VertexRelaxer& relaxer, double threshold,
                        std::int64_t max_visits, int threads);

}  // namespace globe::detail
