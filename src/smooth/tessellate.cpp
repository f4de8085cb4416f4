// R × R tessellation of the smooth surface: evaluate, weld the cut duplicates, triangulate.
#include "globe/smooth/tessellate.h"

#include <tbb/parallel_for.h>

#include <cstdio>
#include <string>

#include "globe/core/error.h"

namespace globe {

Index smooth_grid_representative(int R, int i, int j) {
  const int M = R - 1;
  const bool side_i = i == 0 || i == M, side_j = j == 0 || j == M;
  if (side_i && side_j) return 0;  // the four corners are one point
  // (s, k) ≡ (s, M − k) on every side: keep the smaller k, the first in row-major order.
  if (side_i) j = std::min(j, M - j);
  if (side_j) i = std::min(i, M - i);
  return j * R + i;
}

SmoothTessellation tessellate_smooth_surface(const SmoothSurface& surface, int R,
                                             int max_resolution, const Progress& progress) {
  if (R < 3 || R > max_resolution) {
    const double bytes = static_cast<double>(R) * R * (2 * 24 + 2 * 12 + 8);
    char gb[32];
    std::snprintf(gb, sizeof gb, "%.1f GB", bytes / 1e9);
    throw_invalid_input("resolution " + std::to_string(R) +
                        (R < 3 ? " is too small: the closed surface needs at least 3 x 3 samples"
                               : std::string(" needs ~") + gb + " of mesh; the limit is " +
                                     std::to_string(max_resolution) +
                                     " (raise it with --max-resolution)"));
  }
  if (surface.n() < 1) throw_invalid_input("tessellate: the smooth surface is empty");
  report_progress(progress, "tessellate", 0.0);
  SmoothTessellation t;
  t.resolution = R;
  const std::size_t R2 = static_cast<std::size_t>(R) * R;
  t.grid_to_vertex.assign(R2, -1);
  Index nv = 0;
  for (int j = 0; j < R; ++j)
    for (int i = 0; i < R; ++i) {
      const Index g = j * R + i, r = smooth_grid_representative(R, i, j);
      t.grid_to_vertex[g] = r == g ? nv++ : t.grid_to_vertex[r];
    }
  Mesh& m = t.mesh;
  m.positions.resize(nv);
  m.normals.resize(nv);
  const double h = 1.0 / (R - 1);
  tbb::parallel_for(tbb::blocked_range<int>(0, R, 8), [&](const tbb::blocked_range<int>& rows) {
    for (int j = rows.begin(); j < rows.end(); ++j)
      for (int i = 0; i < R; ++i) {
        const Index g = j * R + i;
        if (smooth_grid_representative(R, i, j) != g) continue;
        // Exact end values (1 − h·(R−1) may round) so the side duplicates evaluate alike.
        const double u = i == R - 1 ? 1.0 : i * h, v = j == R - 1 ? 1.0 : j * h;
        const SurfacePoint p = surface.evaluate(u, v);
        m.positions[t.grid_to_vertex[g]] = p.position;
        m.normals[t.grid_to_vertex[g]] = p.normal;
      }
  });
  report_progress(progress, "tessellate", 0.8);
  // Split along the flat octahedron's face edges: the diamond through the side midpoints runs
  // along 1–3 in the lower-left and upper-right quadrants, along 0–2 in the other two.
  const int M = R - 1;
  m.faces.reserve(2 * static_cast<std::size_t>(M) * M);
  for (int j = 0; j < M; ++j)
    for (int i = 0; i < M; ++i) {
      const Index a = t.grid_to_vertex[j * R + i], b = t.grid_to_vertex[j * R + i + 1],
                  c = t.grid_to_vertex[(j + 1) * R + i + 1], d = t.grid_to_vertex[(j + 1) * R + i];
      const bool left = 2 * i + 1 < M, low = 2 * j + 1 < M;
      const Face tri[2] = {left == low ? Face{a, b, d} : Face{a, b, c},
                           left == low ? Face{b, c, d} : Face{a, c, d}};
      for (const Face& f : tri)
        if (f[0] != f[1] && f[1] != f[2] && f[0] != f[2]) m.faces.push_back(f);
    }
  report_progress(progress, "tessellate", 1.0);
  return t;
}

}  // namespace globe
