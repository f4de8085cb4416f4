// Exact closest-point queries on a triangle soup, for the geometric accuracy of Table 3 (Praun &
// Hoppe 2003, §5: "exact distance to surface Y"). A bounding-volume hierarchy over flat arrays:
// median splits on the longest centroid axis, leaves of ≤ 4 triangles, nodes in depth-first order,
// triangles stored as (a, b − a, c − a) in leaf order. A query walks the nearer child first and
// prunes boxes farther than the best distance so far; a hint (the answer of a nearby query) gives
// a tight bound at the start. The result is the exact minimum over all triangles, whatever the
// hint.
#pragma once

#include <limits>
#include <span>
#include <utility>
#include <vector>

#include "globe/core/types.h"

namespace globe {

/// The answer of TriangleBvh::closest_point.
struct ClosestPoint {
  double squared_distance = 0.0;  ///< |q − point|²
  Vec3 point = Vec3::Zero();      ///< closest point of the surface
  Index face = -1;                ///< index of its triangle in the `faces` given to the constructor
  Index slot = -1;                ///< internal triangle slot: pass it back as the next query's hint
};

/// Closest point on the union of triangles. Immutable after construction, so queries may run
/// concurrently from any number of threads.
class TriangleBvh {
 public:
  /// Builds the hierarchy over `faces` (#F corner triples indexing `positions`, #V points).
  /// Faces of zero area are skipped (their points lie on the neighbouring faces' edges).
  /// Throws globe::Error(InvalidInput) if an index is outside [0, #V) or no face has positive area.
  TriangleBvh(std::span<const Vec3> positions, std::span<const Face> faces);

  /// Closest point to q. `hint` is the `slot` of an earlier answer (or −1): it only speeds up
  /// the search. Deterministic: the same q and hint give bit-identical answers.
  ClosestPoint closest_point(const Vec3& q, Index hint = -1) const;

  /// Appends to `out` the (box distance to c, slot) of every triangle whose bounding box is within
  /// `radius` of c, in no particular order: a superset of the triangles within `radius`, each with
  /// a lower bound of its distance to c (and of any point's distance minus its offset from c).
  /// Stops and returns false as soon as more than `limit` triangles qualify (`out` then holds a
  /// partial list); returns true otherwise.
  bool candidates_within(const Vec3& c, double radius, std::size_t limit,
                         std::vector<std::pair<double, Index>>& out) const;

  /// Squared distance from q to the triangle in `slot` (a slot of ClosestPoint or
  /// triangles_within; 0 ≤ slot < n_triangles(), unchecked). Exact when below `bound`; otherwise
  /// some value ≥ `bound` (a box test may then skip the exact computation).
  double squared_distance_to(Index slot, const Vec3& q,
                             double bound = std::numeric_limits<double>::infinity()) const;

  /// Triangles in the hierarchy (faces of positive area).
  Index n_triangles() const { return static_cast<Index>(face_.size()); }

 private:
  struct Node {
    double lo[3];
    double hi[3];
    std::int32_t first;  // leaf: first triangle slot; inner node: index of the second child
    std::int32_t count;  // leaf: number of triangles (≥ 1); inner node: 0 (first child = this + 1)
  };
  void build(std::vector<std::int32_t>& order, const std::vector<Vec3>& centroid,
             std::span<const Vec3> positions, std::span<const Face> faces, std::int32_t begin,
             std::int32_t end);

  std::vector<Node> nodes_;
  std::vector<double> tri_;  // 9 doubles per slot: a, b − a, c − a
  std::vector<double> box_;  // 6 doubles per slot: the triangle's bounding box (lo, hi)
  std::vector<Index> face_;  // original face index per slot
};

}  // namespace globe
