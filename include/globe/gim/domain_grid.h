// D → I (Praun & Hoppe 2003 §4.1, Figures 5, 6, 14): the sample grid of a geometry image over a
// domain, with each sample's domain point, a unique id shared by grid samples that are the same
// domain point (cut edges, corners: weld them for a watertight remesh), and the image
// connectivity. Sizes: tetra n=181 → 362×182, 65,524 unique; octa n=128 → 257×257, 65,538 unique;
// cube n=104 → 6×105×105; flat-octa n=128 → 257×257, 65,538 unique.
#pragma once

#include <functional>
#include <vector>

#include "globe/core/types.h"
#include "globe/domain/domain.h"
#include "globe/domain/domain_map.h"
#include "globe/gim/geometry_image.h"

namespace globe {

struct DomainGrid {
  DomainType type = DomainType::Octahedron;
  int n = 0;                 ///< domain tessellation: n + 1 samples per domain edge
  int width = 0;             ///< samples per row of a chart
  int height = 0;            ///< rows per chart
  int charts = 1;            ///< 1, or 6 for the cube (+x, -x, +y, -y, +z, -z; see domain.h)
  std::vector<Vec3> points;  ///< charts·height·width domain points (chart-major, row-major)
  std::vector<Index>
      unique_id;  ///< same size; equal ids = same domain point; ids are 0..n_unique()-1
  /// Image triangles (sample indices, CCW seen from outside once mapped): tetra and octa, every
  /// triangle inside one domain face. Empty for cube and flat-octa (use quads).
  std::vector<Face> triangles;
  /// Image quads (sample indices, corners (i,j), (i+1,j), (i+1,j+1), (i,j+1)) for cube and
  /// flat-octa; split them with triangulate_quads().
  std::vector<Quad> quads;

  Index n_samples() const { return static_cast<Index>(points.size()); }
  Index n_unique() const { return n_unique_; }
  Index index(int chart, int i, int j) const { return (chart * height + j) * width + i; }
  Index n_unique_ = 0;  ///< set by make_domain_grid
};

/// The grid of the n-tessellated domain. Throws globe::Error(InvalidInput) unless 1 ≤ n ≤
/// kMaxTessellation.
DomainGrid make_domain_grid(DomainType type, int n);

/// Grid index ↔ domain point. Grid position of a domain point (continuous; one of its duplicates).
GridCoord domain_to_grid(const DomainGrid& grid, const Vec3& domain_point);

/// One unit vector per grid sample under `map` (duplicates get bit-identical points).
std::vector<Vec3> grid_sphere_points(const DomainGrid& grid, const DomainMap& map);

/// Appends the two triangles of quad q (corners in order) to `faces`: split along corners 0–2
/// (`diagonal_02`) or 1–3, both oriented like the quad.
void append_split_quad(std::vector<Face>& faces, const Quad& q, bool diagonal_02);

/// Splits every quad into 2 triangles. `use_diagonal_02(q)` returns true to split quad q (index
/// into grid.quads) along corners 0–2, false for 1–3. Default (empty function): the pattern of
/// unfolded_grid_triangles (cube: towards the chart centre; flat-octa: along the flat faces'
/// edges). The remesh stage passes "shorter diagonal on the sampled surface".
std::vector<Face> triangulate_quads(const DomainGrid& grid,
                                    const std::function<bool(Index quad)>& use_diagonal_02 = {});

/// Whether the grid's columns wrap around: the tetrahedron's unfolding, where column width − 1's
/// right neighbour is column 0 (so it has width, not width − 1, cells per row).
inline bool grid_columns_wrap(const DomainGrid& grid) {
  return grid.type == DomainType::Tetrahedron;
}
/// Cells per row of each chart: width if the columns wrap, else width − 1 (rows: height − 1).
inline int grid_cells_per_row(const DomainGrid& grid) {
  return grid_columns_wrap(grid) ? grid.width : grid.width - 1;
}

/// One cell of the image grid: the quad of samples (i,j), (i+1,j), (i+1,j+1), (i,j+1) (tetra:
/// i+1 wraps to 0).
struct GridCell {
  Quad corners{};
  int chart = 0, i = 0, j = 0;  ///< the chart and the corner (i, j) the cell starts at
  /// The cell lies inside one domain face, so either diagonal splits it into two triangles of
  /// that face: false for tetra / octa cells whose default diagonal is an edge of the
  /// tetrahedron or octahedron; true for every cube cell and every flat-octa cell (its domain is
  /// the square) except at n = 1 (where only the default pattern is a manifold).
  bool inside_face = false;
  /// The default split (unfolded_grid_triangles / triangulate_quads without a predicate): along
  /// corners 0–2 (true) or 1–3 (false). For tetra and octa, cell k's default triangles are
  /// grid.triangles[2k] and [2k+1]. The midpoint of this diagonal's two domain points is the
  /// cell's centre on the domain.
  bool default_diagonal_02 = false;
};

/// The grid's cells in chart, row, column order: cell k is the quad grid.quads[k] (cube,
/// flat-octa) or the pair of triangles grid.triangles[2k], [2k+1] (tetra, octa).
std::vector<GridCell> grid_cells(const DomainGrid& grid);

/// Triangles of the grid (tetra, octa: grid.triangles; cube, flat-octa: triangulate_quads with
/// the shorter diagonal measured on `positions` (one per sample; empty = default diagonal)).
std::vector<Face> grid_triangles(const DomainGrid& grid, const std::vector<Vec3>& positions = {});

}  // namespace globe
