// Boundary extension rules of §4.1: which grid sample an integer lattice position names.
#include "globe/gim/geometry_image.h"

#include <cstdlib>

#include "globe/core/error.h"

namespace globe {

Index extended_index(DomainType type, int n, int chart, int i, int j) {
  GridShape g = unfolded_grid_shape(type, n);
  if (chart < 0 || chart >= g.charts)
    throw_invalid_input("extended_index: chart " + std::to_string(chart) + " out of range");
  switch (type) {
    case DomainType::Octahedron:
    case DomainType::FlatOctahedron: {
      // 180° rotations about the midpoints (0, n), (2n, n), (n, 0), (n, 2n) of the sides.
      const int N = 2 * n;
      for (;;) {
        if (i < 0)
          i = -i, j = N - j;
        else if (i > N)
          i = 2 * N - i, j = N - j;
        else if (j < 0)
          j = -j, i = N - i;
        else if (j > N)
          j = 2 * N - j, i = N - i;
        else
          break;
      }
      return j * (N + 1) + i;
    }
    case DomainType::Tetrahedron: {
      // Period 2n horizontally; 180° rotations about (n, 0) and (n, n) vertically.
      for (;;) {
        if (j < 0)
          i = 2 * n - i, j = -j;
        else if (j > n)
          i = 2 * n - i, j = 2 * n - j;
        else
          break;
      }
      const int W = 2 * n;
      i = ((i % W) + W) % W;
      return j * W + i;
    }
    case DomainType::Cube: {
      // Integer cube coordinates p ∈ [-n, n]^3 (step 2 between samples); overflowing one face
      // edge by `over` continues `over` into the adjacent face.
      Vec3 N, R, U;
      cube_chart_frame(chart, N, R, U);
      Eigen::Vector3i p = (n * N + (2 * i - n) * R + (2 * j - n) * U).cast<int>();
      for (int guard = 0; guard < 64; ++guard) {
        cube_chart_frame(chart, N, R, U);
        int u = R.cast<int>().dot(p), v = U.cast<int>().dot(p);
        if (std::abs(u) <= n && std::abs(v) <= n) {
          i = (u + n) / 2, j = (v + n) / 2;
          break;
        }
        bool along_u = std::abs(u) >= std::abs(v);
        int c = along_u ? u : v;
        Eigen::Vector3i dir = (along_u ? R : U).cast<int>() * (c < 0 ? -1 : 1);
        int over = std::abs(c) - n;
        Eigen::Vector3i Ni = N.cast<int>();
        // Remove the overflow along dir; move it into -N on the neighbour face.
        p += -over * dir - over * Ni;
        int axis = 0;
        for (int k = 0; k < 3; ++k)
          if (dir[k] != 0) axis = k;
        chart = 2 * axis + (dir[axis] < 0 ? 1 : 0);
      }
      return (chart * g.height + j) * g.width + i;
    }
  }
  return 0;
}

}  // namespace globe
