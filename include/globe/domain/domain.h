// The four remeshing domains of Praun & Hoppe 2003 §4 (tetrahedron, octahedron, cube, flattened
// octahedron of §4.1 / Figure 7), their regular n-tessellations and the D → I unfolding formulas
// (§4.1, Figures 5 and 6) that give every grid position a domain point and back.
// A domain point is a 3D point on the polyhedron surface (tetra: regular, vertices on the unit
// sphere; octa and flat-octa: |x|+|y|+|z| = 1; cube: [-1,1]^3). The flat octahedron shares the
// octahedron's points and combinatorics; only its metric differs (each face isometric to 1/8 of a
// square, so the unfolding into the square is isometric).
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "globe/core/types.h"

namespace globe {

/// The largest domain tessellation n anywhere in globe (grids, tessellations, stored maps,
/// RemeshOptions::kMaxN): beyond it a cube image exceeds 100M samples.
inline constexpr int kMaxTessellation = 4096;

enum class DomainType { Tetrahedron, Octahedron, Cube, FlatOctahedron };

/// Parses "tetra", "octa", "cube", "flat-octa" (also "tetrahedron", "octahedron",
/// "flat-octahedron"). Throws globe::Error(InvalidInput) naming the accepted values otherwise.
DomainType parse_domain_type(std::string_view name);
/// "tetra", "octa", "cube" or "flat-octa".
std::string domain_name(DomainType type);

/// A domain polyhedron as triangles. For the cube the 6 square faces are split into
/// `cube_split` = 2 (one diagonal per face), 4 (face centre) or 8 (face centre and edge midpoints)
/// triangles, the splits of Table 2 used by the procedural maps; the extra vertices lie on the
/// cube faces. Procedural D → S maps send each triangle onto the spherical triangle through the
/// normalized corners (`sphere_corners`).
struct DomainPolyhedron {
  DomainType type = DomainType::Octahedron;
  std::vector<Vec3> vertices;        ///< #V × 3 corner positions (domain points)
  std::vector<Face> faces;           ///< #F triangles, CCW seen from outside
  std::vector<Vec3> sphere_corners;  ///< #V unit vectors: where each corner goes on the sphere
  /// #F × 3 isometric 2D layout of each face (for the flat octahedron: its place in the square).
  std::vector<std::array<Vec2, 3>> layout;
  Index n_faces() const { return static_cast<Index>(faces.size()); }
};

/// The polyhedron of `type`; `cube_split` ∈ {2, 4, 8} is used for the cube only.
/// Throws globe::Error(InvalidInput) for another cube_split.
DomainPolyhedron domain_polyhedron(DomainType type, int cube_split = 4);

/// Finds the face of `poly` containing domain point `p` and its barycentric coordinates
/// (α, β, γ) for the face corners (clamped to ≥ 0, summing to 1). Returns the face index.
Index locate_on_polyhedron(const DomainPolyhedron& poly, const Vec3& p, Vec3& bary);

// ---- D → I unfolding (§4.1). Grid positions are integer (i = column, j = row) inside a chart.
//  tetra:     1 chart, width 2n (wraps left to right: column 2n is column 0), height n + 1.
//             Bottom row: (n - k, 0) ≡ (n + k, 0); top row: (n - k, n) ≡ (n + k, n).
//  octa, flat-octa: 1 chart, (2n + 1) × (2n + 1); centre = +z pole, edge midpoints = equator
//             vertices, the 4 corners = -z pole; on each side (s, m + k) ≡ (s, m - k) about its
//             midpoint m.
//  cube:      6 charts (+x, -x, +y, -y, +z, -z), each (n + 1) × (n + 1); chart c has the face
//  normal
//             N, right vector R, up vector U (R × U = N) listed in cube_chart_frame(); sample (i,
//             j) is N + (2i/n - 1) R + (2j/n - 1) U. Shared edges and corners are duplicates.

/// Grid size of the n-unfolding: width, height (per chart) and number of charts.
struct GridShape {
  int width = 0;
  int height = 0;
  int charts = 1;
};
/// Throws globe::Error(InvalidInput) unless n ≥ 1.
GridShape unfolded_grid_shape(DomainType type, int n);

/// The domain point of grid position (chart, i, j), 0 ≤ i < width, 0 ≤ j < height.
/// Throws globe::Error(InvalidInput) outside the grid.
Vec3 unfold_domain_point(DomainType type, int n, int chart, int i, int j);

/// Continuous grid coordinates of a domain point (one of them where the point is duplicated).
struct GridCoord {
  int chart = 0;
  double x = 0;  ///< column coordinate in [0, width] (tetra: [0, 2n])
  double y = 0;  ///< row coordinate in [0, height - 1]
};
GridCoord domain_point_to_grid(DomainType type, int n, const Vec3& p);

/// Default triangulation of the grid as sample indices (chart-major, row-major), CCW seen from
/// outside once mapped: every cell split along the diagonal that keeps each triangle inside one
/// domain face (tetra: anti-diagonals; octa, flat-octa: per quadrant; cube: diagonal pointing to
/// the chart centre). The tetra's last cell column uses column 0 as its right side.
std::vector<Face> unfolded_grid_triangles(DomainType type, int n);

/// Cube chart frame: normal N, right R, up U of chart c ∈ [0, 6).
void cube_chart_frame(int chart, Vec3& N, Vec3& R, Vec3& U);

/// The regular n-tessellation of a domain: n + 1 samples on every domain edge, every triangle
/// inside one domain face (the cube's squares are split along the diagonal pointing to the face
/// centre, a 4-fold symmetric pattern). Vertex order = order of first appearance in the grid
/// (chart-major, row-major), so the vertex index is the grid's unique_id.
struct DomainTessellation {
  DomainType type = DomainType::Octahedron;
  int n = 0;
  std::vector<Vec3> points;                 ///< #V domain points
  std::vector<Face> triangles;              ///< #T, CCW seen from outside
  std::vector<std::array<Vec2, 3>> layout;  ///< #T isometric 2D corners (domain metric)
  std::vector<Index> grid_to_vertex;        ///< one per grid sample (chart-major, row-major)
  Index n_vertices() const { return static_cast<Index>(points.size()); }
};
/// Throws globe::Error(InvalidInput) unless 1 ≤ n ≤ kMaxTessellation.
DomainTessellation tessellate_domain(DomainType type, int n);

}  // namespace globe
