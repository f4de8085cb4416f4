// Exact closest-point queries on a triangle soup, for the geometric accuracy of Table 3 (Praun &
// Hoppe 2003, §5: "exact distance to surface Y"). Two structures over flat arrays:
// - a uniform grid of cells ~1.5 mean triangle edges wide listing the triangles whose boxes
//   overlap each cell: a query near the surface scans its cell and is done when the best distance
//   is smaller than its distance to the cell's walls (every closer triangle overlaps the cell);
// - a bounding-volume hierarchy (median splits on the longest centroid axis, leaves of ≤ 4
//   triangles, depth-first nodes) for the other queries, started from the grid's or the hint's
//   bound. Either way the answer is the exact minimum over all triangles.
#pragma once

#include <cstdint>
#include <span>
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

struct TriangleBvhOptions {
  /// Cell width of the near-surface grid in mean triangle edges (the edge of an equilateral
  /// triangle of the mean area), > 0; 0 disables the grid (hierarchy only, same answers). 1.5
  /// lists ~10–15 triangles per cell and answers ~95 % of the queries of `compare` in their cell.
  double grid_cell_edges = 1.5;
  /// The cell grows (× 1.25 steps) until the grid has at most this many cells per triangle, so
  /// its memory stays proportional to the mesh for thin or sparse inputs (≥ 1).
  double grid_max_cells_per_triangle = 8.0;
};

/// Closest point on the union of triangles. Immutable after construction, so queries may run
/// concurrently from any number of threads.
class TriangleBvh {
 public:
  /// Builds the hierarchy and the grid over `faces` (#F corner triples indexing `positions`, #V
  /// points); the top levels of the hierarchy are built in parallel (same tree for any thread
  /// count). Faces of zero area are skipped (their points lie on the neighbouring faces' edges).
  /// Throws globe::Error(InvalidInput) if an index is outside [0, #V), no face has positive area
  /// or an option is out of range.
  TriangleBvh(std::span<const Vec3> positions, std::span<const Face> faces,
              const TriangleBvhOptions& options = {});

  /// Closest point to q. `hint` is the `slot` of an earlier answer (or −1): it only speeds up
  /// the search. Deterministic: the same q and hint give bit-identical answers, and the squared
  /// distance does not depend on the hint or on the grid (the minimum of the same per-triangle
  /// computation; only `face` may differ between exactly equidistant triangles).
  ClosestPoint closest_point(const Vec3& q, Index hint = -1) const;

  /// Triangles in the hierarchy (faces of positive area).
  Index n_triangles() const { return static_cast<Index>(face_.size()); }
  /// Cells of the grid (0 without it).
  std::int64_t n_grid_cells() const {
    return cell_start_.empty() ? 0 : static_cast<std::int64_t>(cell_start_.size()) - 1;
  }

 private:
  struct Node {
    double lo[3];
    double hi[3];
    std::int32_t first;  // leaf: first triangle slot; inner node: index of the second child
    std::int32_t count;  // leaf: number of triangles (≥ 1); inner node: 0 (first child = this + 1)
  };
  void build(std::vector<std::int32_t>& order, const std::vector<Vec3>& centroid,
             std::span<const Vec3> positions, std::span<const Face> faces, std::int32_t self,
             std::int32_t begin, std::int32_t end);
  void build_grid(const TriangleBvhOptions& options);

  std::vector<Node> nodes_;
  std::vector<double> tri_;  // 9 doubles per slot: a, b − a, c − a
  std::vector<double> box_;  // 6 doubles per slot: the triangle's bounding box (lo, hi)
  std::vector<Index> face_;  // original face index per slot
  // Uniform grid over the root box: the slots whose boxes overlap each cell (CSR, ascending).
  double grid_lo_[3] = {0.0, 0.0, 0.0};
  double grid_h_ = 0.0, grid_inv_h_ = 0.0;
  std::int32_t grid_n_[3] = {0, 0, 0};
  std::vector<std::int32_t> cell_start_, cell_slots_;
};

}  // namespace globe
