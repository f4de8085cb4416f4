// D → I sample grids (§4.1): domain points, unique ids, connectivity, sphere points.
#include "globe/gim/domain_grid.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cstdlib>

#include "globe/core/error.h"

namespace globe {

DomainGrid make_domain_grid(DomainType type, int n) {
  DomainTessellation tess = tessellate_domain(type, n);
  GridShape shape = unfolded_grid_shape(type, n);
  DomainGrid g;
  g.type = type;
  g.n = n;
  g.width = shape.width;
  g.height = shape.height;
  g.charts = shape.charts;
  g.unique_id = tess.grid_to_vertex;
  g.points.reserve(g.unique_id.size());
  for (Index id : g.unique_id) g.points.push_back(tess.points[id]);
  g.n_unique_ = tess.n_vertices();
  if (type == DomainType::Tetrahedron || type == DomainType::Octahedron) {
    g.triangles = unfolded_grid_triangles(type, n);
  } else {
    for (int c = 0; c < g.charts; ++c)
      for (int j = 0; j + 1 < g.height; ++j)
        for (int i = 0; i + 1 < g.width; ++i)
          g.quads.push_back({g.index(c, i, j), g.index(c, i + 1, j), g.index(c, i + 1, j + 1),
                             g.index(c, i, j + 1)});
  }
  return g;
}

GridCoord domain_to_grid(const DomainGrid& grid, const Vec3& domain_point) {
  return domain_point_to_grid(grid.type, grid.n, domain_point);
}

std::vector<Vec3> grid_sphere_points(const DomainGrid& grid, const DomainMap& map) {
  if (map.type() != grid.type)
    throw_invalid_input("grid_sphere_points: a " + domain_name(map.type()) +
                        " map cannot sample a " + domain_name(grid.type) + " grid");
  // Evaluate once per unique domain point so duplicates are bit-identical.
  std::vector<Index> first(grid.n_unique(), -1);
  for (Index s = 0; s < grid.n_samples(); ++s)
    if (first[grid.unique_id[s]] < 0) first[grid.unique_id[s]] = s;
  std::vector<Vec3> unique(grid.n_unique());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, unique.size(), 256),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t u = r.begin(); u != r.end(); ++u)
                        unique[u] = map.to_sphere(grid.points[first[u]]);
                    });
  std::vector<Vec3> out(grid.n_samples());
  for (Index s = 0; s < grid.n_samples(); ++s) out[s] = unique[grid.unique_id[s]];
  return out;
}

void append_split_quad(std::vector<Face>& faces, const Quad& q, bool diagonal_02) {
  if (diagonal_02) {
    faces.push_back({q[0], q[1], q[2]});
    faces.push_back({q[0], q[2], q[3]});
  } else {
    faces.push_back({q[0], q[1], q[3]});
    faces.push_back({q[1], q[2], q[3]});
  }
}

std::vector<Face> triangulate_quads(const DomainGrid& grid,
                                    const std::function<bool(Index quad)>& use_diagonal_02) {
  std::vector<Face> tris;
  tris.reserve(2 * grid.quads.size());
  // The default pattern is grid_cells' (cell k is quad k for the quad domains).
  std::vector<GridCell> cells;
  if (!use_diagonal_02) cells = grid_cells(grid);
  for (Index q = 0; q < static_cast<Index>(grid.quads.size()); ++q)
    append_split_quad(tris, grid.quads[q],
                      use_diagonal_02 ? use_diagonal_02(q) : cells[q].default_diagonal_02);
  return tris;
}

std::vector<GridCell> grid_cells(const DomainGrid& grid) {
  const bool wraps = grid_columns_wrap(grid);
  const int cells_x = grid_cells_per_row(grid), cells_y = grid.height - 1;
  const int n = grid.n;
  std::vector<GridCell> cells;
  cells.reserve(static_cast<std::size_t>(grid.charts) * cells_x * cells_y);
  for (int c = 0; c < grid.charts; ++c)
    for (int j = 0; j < cells_y; ++j)
      for (int i = 0; i < cells_x; ++i) {
        GridCell cell;
        cell.chart = c;
        cell.i = i;
        cell.j = j;
        const int i1 = wraps ? (i + 1) % grid.width : i + 1;
        cell.corners = {grid.index(c, i, j), grid.index(c, i1, j), grid.index(c, i1, j + 1),
                        grid.index(c, i, j + 1)};
        switch (grid.type) {
          case DomainType::Tetrahedron:
            // Face edges of the unfolding: the columns 0, n (grid lines) and the anti-diagonals
            // (i mod n) + j = n, which the 1–3 diagonal of the cells with (i mod n) + j = n − 1
            // follows.
            cell.inside_face = (i % n) + j != n - 1;
            cell.default_diagonal_02 = false;
            break;
          case DomainType::Octahedron:
          case DomainType::FlatOctahedron: {
            // Octahedron face edges: the lines i = n, j = n (grid lines) and the diamond
            // |x| + |y| = n around the centre, followed by the default diagonal of the cells
            // centred on it. The flat octahedron's domain is the square: every cell is inside it,
            // except at n = 1, where the four 0–2 diagonals would all join the two poles.
            const int cx2 = 2 * i + 1 - 2 * n, cy2 = 2 * j + 1 - 2 * n;  // twice the centre
            cell.inside_face = grid.type == DomainType::FlatOctahedron
                                   ? n > 1
                                   : std::abs(cx2) + std::abs(cy2) != 2 * n;
            cell.default_diagonal_02 = (cx2 < 0) != (cy2 < 0);
            break;
          }
          case DomainType::Cube:
            cell.inside_face = true;
            cell.default_diagonal_02 = (2 * i + 1 - n) * (2 * j + 1 - n) > 0;
            break;
        }
        cells.push_back(cell);
      }
  return cells;
}

std::vector<Face> grid_triangles(const DomainGrid& grid, const std::vector<Vec3>& positions) {
  if (!grid.triangles.empty()) return grid.triangles;
  // Flat octahedron at n = 1: every quad's 0–2 diagonal joins the two poles (one edge four
  // times after welding); only the default pattern is a manifold.
  if (positions.empty() || (grid.type == DomainType::FlatOctahedron && grid.n == 1))
    return triangulate_quads(grid);
  if (static_cast<Index>(positions.size()) != grid.n_samples())
    throw_invalid_input("grid_triangles: " + std::to_string(positions.size()) +
                        " positions for a grid of " + std::to_string(grid.n_samples()) +
                        " samples");
  return triangulate_quads(grid, [&](Index q) {
    const Quad& Q = grid.quads[q];
    return (positions[Q[0]] - positions[Q[2]]).squaredNorm() <=
           (positions[Q[1]] - positions[Q[3]]).squaredNorm();
  });
}

}  // namespace globe
