#include <algorithm>
#include <string>

#include "globe/core/error.h"
#include "globe/remesh/remesh.h"

// Kept apart from remesh.cpp so that welding can be used (and tested) without the domain stage's
// implementation being linked in.
namespace globe {

CellSplit parse_cell_split(std::string_view name) {
  if (name == "domain") return CellSplit::Domain;
  if (name == "shorter" || name == "shorter-diagonal") return CellSplit::ShorterDiagonal;
  if (name == "center" || name == "center-sample") return CellSplit::CenterSample;
  throw_invalid_input("unknown cell split '" + std::string(name) +
                      "'; use domain, shorter or center");
}

std::string cell_split_name(CellSplit split) {
  switch (split) {
    case CellSplit::ShorterDiagonal:
      return "shorter";
    case CellSplit::CenterSample:
      return "center";
    default:
      return "domain";
  }
}

GridRemesh build_remesh(const DomainGrid& grid, const SurfaceSamples& samples,
                        const BuildRemeshOptions& options) {
  const Index ns = grid.n_samples();
  if (static_cast<Index>(samples.positions.size()) != ns ||
      static_cast<Index>(grid.unique_id.size()) != ns)
    throw_invalid_input("build_remesh: " + std::to_string(samples.positions.size()) +
                        " samples for a grid of " + std::to_string(ns) + " samples");
  auto valid = [&](Index s) { return samples.valid.empty() || samples.valid[s] != 0; };
  const auto& P = samples.positions;

  const bool quads = !grid.quads.empty();
  const bool given = !options.cell_diagonal_02.empty();
  const bool per_cell = quads || given || options.split != CellSplit::Domain;
  std::vector<GridCell> cells;
  if (per_cell) cells = grid_cells(grid);
  const bool centers = options.split == CellSplit::CenterSample && !options.cell_centers.empty();
  if (given && options.cell_diagonal_02.size() != cells.size())
    throw_invalid_input("build_remesh: " + std::to_string(options.cell_diagonal_02.size()) +
                        " cell diagonals for a grid of " + std::to_string(cells.size()) + " cells");
  if (centers &&
      (options.cell_centers.size() != cells.size() ||
       (!options.cell_center_valid.empty() && options.cell_center_valid.size() != cells.size())))
    throw_invalid_input("build_remesh: " + std::to_string(options.cell_centers.size()) +
                        " cell centres for a grid of " + std::to_string(cells.size()) + " cells");

  std::vector<Face> faces;
  std::vector<std::uint8_t> diagonals;
  if (per_cell) diagonals.resize(cells.size());
  if (!per_cell) {
    faces = grid.triangles;
  } else {
    faces.reserve(2 * cells.size());
    for (std::size_t k = 0; k < cells.size(); ++k) {
      const GridCell& cell = cells[k];
      const Quad& q = cell.corners;
      bool d02 = cell.default_diagonal_02;  // kept where it is a domain edge
      const bool has_center =
          centers && (options.cell_center_valid.empty() || options.cell_center_valid[k]);
      if (cell.inside_face && given) {
        d02 = options.cell_diagonal_02[k] != 0;
      } else if (cell.inside_face && has_center) {
        // The diagonal whose midpoint is closer to the surface at the cell's centre.
        const Vec3& c = options.cell_centers[k];
        d02 = (0.5 * (P[q[0]] + P[q[2]]) - c).squaredNorm() <=
              (0.5 * (P[q[1]] + P[q[3]]) - c).squaredNorm();
      } else if (cell.inside_face) {
        // The diagonal that is shorter on the sampled surface (the paper's heuristic for the cube).
        d02 = (P[q[0]] - P[q[2]]).squaredNorm() <= (P[q[1]] - P[q[3]]).squaredNorm();
      }
      diagonals[k] = d02 ? 1 : 0;
      append_split_quad(faces, q, d02);
    }
  }

  GridRemesh out;
  out.cell_diagonal_02 = std::move(diagonals);
  Index max_id = 0;
  for (Index id : grid.unique_id) max_id = std::max(max_id, id);
  std::vector<Index> id_to_vertex(static_cast<std::size_t>(max_id) + 1, -2);  // -2: unused
  std::vector<Face> id_faces;
  id_faces.reserve(faces.size());
  out.sample_faces.reserve(faces.size());
  for (const Face& f : faces) {
    if (!valid(f[0]) || !valid(f[1]) || !valid(f[2])) {
      ++out.dropped_faces;
      continue;
    }
    const Face g{grid.unique_id[f[0]], grid.unique_id[f[1]], grid.unique_id[f[2]]};
    if (g[0] == g[1] || g[1] == g[2] || g[0] == g[2]) continue;  // collapsed by welding
    out.sample_faces.push_back(f);
    id_faces.push_back(g);
    for (Index id : g) id_to_vertex[id] = -1;  // used, not yet numbered
  }

  // Number vertices in grid order of their first valid sample, take that sample's values.
  Mesh& m = out.mesh;
  m.name = "remesh";
  const bool has_n = !samples.normals.empty(), has_c = !samples.colors.empty(),
             has_t = !samples.texcoords.empty();
  out.sample_to_vertex.assign(ns, -1);
  for (Index s = 0; s < ns; ++s) {
    if (!valid(s)) continue;
    Index& v = id_to_vertex[grid.unique_id[s]];
    if (v == -2) continue;
    if (v == -1) {
      v = m.n_vertices();
      m.positions.push_back(P[s]);
      if (has_n) m.normals.push_back(samples.normals[s]);
      if (has_c) m.colors.push_back(samples.colors[s]);
      if (has_t) m.texcoords.push_back(samples.texcoords[s]);
    }
    out.sample_to_vertex[s] = v;
  }
  m.faces.reserve(id_faces.size());
  for (const Face& g : id_faces)
    m.faces.push_back({id_to_vertex[g[0]], id_to_vertex[g[1]], id_to_vertex[g[2]]});
  return out;
}

std::vector<Vec3> stretch_domain_points(const DomainGrid& grid) {
  if (grid.type != DomainType::FlatOctahedron) return grid.points;
  std::vector<Vec3> pts(grid.points.size());
  const double scale = 1.0 / (2.0 * grid.n);
  for (int c = 0; c < grid.charts; ++c)
    for (int j = 0; j < grid.height; ++j)
      for (int i = 0; i < grid.width; ++i) pts[grid.index(c, i, j)] = Vec3(i * scale, j * scale, 0);
  return pts;
}

}  // namespace globe
