// Tessellation of the smooth flat-octa surface (smooth/smooth_surface.h) at any resolution R:
// the R × R parameter grid u_i = i / (R − 1), evaluated with analytic normals, with the grid
// positions that the extension rules identify welded (side (s, k) ≡ (s, R−1−k), the four
// corners), so the mesh is a closed genus-0 2-manifold. Cells split along the flat octahedron's
// face edges (the remesh's default pattern); at even R the cell holding a side midpoint has two
// welded corners and keeps one triangle.
#pragma once

#include <vector>

#include "globe/core/progress.h"
#include "globe/mesh/mesh.h"
#include "globe/smooth/smooth_surface.h"

namespace globe {

/// Largest tessellation resolution accepted by default: 4097² = 16.8M vertices, ~2 GB of mesh.
constexpr int kDefaultMaxSmoothResolution = 4097;

struct SmoothTessellation {
  /// Vertices (positions + analytic unit normals) and CCW-outward triangles.
  Mesh mesh;
  /// R² entries: the mesh vertex of grid position (i, j) at [j·R + i].
  std::vector<Index> grid_to_vertex;
  int resolution = 0;
};

/// Tessellates `surface` on the R × R grid. Throws globe::Error(InvalidInput) unless
/// 3 ≤ resolution ≤ max_resolution (R = 3 is the octahedron: the corners, the 4 side midpoints
/// and the centre); the message gives the memory the request would take.
SmoothTessellation tessellate_smooth_surface(const SmoothSurface& surface, int resolution,
                                             int max_resolution = kDefaultMaxSmoothResolution,
                                             const Progress& progress = {});

/// Grid position (i, j) of an R × R flat-octa parameter grid → the index j·R + i of the position
/// it is welded to (the first in row-major order among the positions that are one surface point).
Index smooth_grid_representative(int resolution, int i, int j);

}  // namespace globe
