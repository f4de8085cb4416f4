// Level of detail from a geometry image (paper §6): for n a power of two, subsampling the grid by
// 2 in each direction gives the geometry image of the (n/2)-tessellation of the same domain, since
// the unfolding is linear in i/n. Repeating down to n = 1 yields the octahedron (6 vertices,
// 8 faces), the tetrahedron (4, 4) or the cube (8 vertices, 12 triangles) remesh; every level is
// closed genus-0 when the input image has no invalid sample.
#pragma once

#include <span>
#include <vector>

#include "globe/gim/domain_grid.h"
#include "globe/remesh/remesh.h"

namespace globe {

struct LodLevel {
  int n = 0;               ///< tessellation of this level
  DomainGrid grid;         ///< grid of the level
  SurfaceSamples samples;  ///< subsampled positions (+ normals, valid) of the level
  GridRemesh remesh;       ///< its remesh
};

/// All levels n, n/2, …, 1 of the geometry image `positions` (#S samples of `grid`; `valid` and
/// `normals` empty or #S), each triangulated with build_remesh(…, options). For
/// CellSplit::CenterSample the coarser levels take each cell's centre from the finer image (the
/// sample at the centre of the cell's 2^k × 2^k block), level n from options.cell_centers or
/// options.cell_diagonal_02 (the shorter diagonal when both are empty). Throws
/// globe::Error(InvalidInput) unless grid.n is a power of two and the sizes match.
std::vector<LodLevel> geometry_image_lod(const DomainGrid& grid, std::span<const Vec3> positions,
                                         std::span<const std::uint8_t> valid = {},
                                         std::span<const Vec3> normals = {},
                                         const BuildRemeshOptions& options = {});

}  // namespace globe
