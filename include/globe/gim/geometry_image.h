// Geometry-image storage and the boundary extension rules of Praun & Hoppe 2003 §4.1: a plain
// row-major Grid<T> (chart-major for the cube's 6 faces) and extended_index(), which names the
// sample of the infinite lattice obtained by rotating the grid 180° about its boundary-edge
// midpoints (octa, flat-octa), by horizontal periodicity and vertical 180° rotations (tetra), or
// by folding across the cube edges (cube). A separable symmetric filter applied on that lattice
// keeps the image's symmetries (tetra, octa, flat-octa), which §6's wavelet compression relies on.
#pragma once

#include <vector>

#include "globe/core/types.h"
#include "globe/domain/domain.h"

namespace globe {

/// Row-major image: sample (chart, i, j) is data[(chart * height + j) * width + i].
template <class T>
struct Grid {
  int width = 0;
  int height = 0;
  int charts = 1;
  std::vector<T> data;  ///< charts × height × width values

  Grid() = default;
  Grid(int w, int h, int c = 1, const T& value = T())
      : width(w), height(h), charts(c), data(static_cast<size_t>(w) * h * c, value) {}
  Index index(int chart, int i, int j) const { return (chart * height + j) * width + i; }
  T& at(int chart, int i, int j) { return data[index(chart, i, j)]; }
  const T& at(int chart, int i, int j) const { return data[index(chart, i, j)]; }
};

/// The sample index (into a grid of the shape of unfolded_grid_shape(type, n)) named by the
/// integer lattice position (chart, i, j), inside or outside the grid. Cube: outside a face the
/// lattice continues on the adjacent face (axis overflowing most is folded first); near the cube
/// corners this is one of several choices, since a cube corner is not developable.
Index extended_index(DomainType type, int n, int chart, int i, int j);

/// Convenience: value at an extended lattice position.
template <class T>
const T& extended_at(const Grid<T>& grid, DomainType type, int n, int chart, int i, int j) {
  return grid.data[extended_index(type, n, chart, i, j)];
}

}  // namespace globe
