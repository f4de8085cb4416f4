// Level of detail from a geometry image (paper §6): for n a power of two, subsampling the grid by
// 2 in each direction gives the geometry image of the (n/2)-tessellation of the same domain, since
// the unfolding is linear in i/n. Repeating down to n = 1 yields the octahedron (6 vertices,
// 8 faces), the tetrahedron (4, 4) or the cube (8 vertices, 12 triangles) remesh; every level is
// closed genus-0 when the input image has no invalid sample.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "globe/core/progress.h"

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

/// The levels of a geometry-image folder written to disk (`globe lod`).
struct LodFolderResult {
  std::string input;   ///< the folder read, as given
  std::string output;  ///< the directory the levels were written under
  DomainType domain = DomainType::Octahedron;
  CellSplit split = CellSplit::Domain;    ///< the remesh's split (report.json "split")
  std::vector<LodLevel> levels;           ///< n, n/2, …, 1
  std::vector<std::string> level_dirs;    ///< output/n<m> of each level
  std::vector<std::string> level_meshes;  ///< the mesh file of each level for other programs
                                          ///< (output/n<m>/remesh.obj by default)
  /// The JSON report (also written as output/lod.json): input, domain, split, and per level n,
  /// grid {width, height, charts}, vertices, faces, dir, mesh.
  nlohmann::json report() const;
};

struct LodFolderOptions {
  /// Each level's second remesh file beside its remesh.ply: remesh.obj (default), .off, .stl,
  /// .glb; Ply writes remesh.ply alone (`globe lod --format`).
  MeshFormat mesh_format = MeshFormat::Obj;
};

/// `globe lod`: reads the geometry-image folder `input` (gim/folder.h; n a power of two),
/// computes geometry_image_lod with the folder's split (its diagonals.npy for the centre rule's
/// level n) and writes every level to output/n<m>/ (write_geometry_image_files) and the report to
/// output/lod.json; each level's mesh files as options.mesh_format says. Throws what
/// read_geometry_image_folder and geometry_image_lod throw — before any progress is reported or any
/// file written — and IoError when a file cannot be written.
LodFolderResult lod_geometry_image_folder(const std::filesystem::path& input,
                                          const std::filesystem::path& output,
                                          const LodFolderOptions& options,
                                          const Progress& progress = {});

/// The same with the default LodFolderOptions.
LodFolderResult lod_geometry_image_folder(const std::filesystem::path& input,
                                          const std::filesystem::path& output,
                                          const Progress& progress = {});

}  // namespace globe
