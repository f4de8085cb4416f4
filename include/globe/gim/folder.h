// The geometry-image folder (paper §4.1, §5): the directory `globe remesh` writes and `globe lod`,
// the compression, smoothing and rendering stages and the Python module read back. One reader
// and one writer, so every front end sees the same files the same way:
//   geometry.exr   float32 RGB = XYZ (RGBA, A = 1 valid / 0 invalid, when samples are invalid)
//   geometry.npy   float32 H × W × 3 (6 × H × W × 3 for the cube)
//   normals.exr, colors.exr, texcoords.exr   float32 RGB, when the samples have them
//   mask.png       8-bit, 255 = valid, when some samples are invalid
//   preview.png    Figure 14's two-light shading of the geometry alone
//   diagonals.npy  float32 [6 ×] cells_y × cells_x, 1 = cell split along corners 0–2 (optional)
//   remesh.ply     the remesh the image encodes (when given; binary, what the readers load)
//   remesh.obj     the same remesh for other programs: .obj by default, or .off/.stl/.glb
//                  (`--format`); none when the format asked for is ply
//   report.json    the job's report; the reader needs its "domain" and "n" ("split" optional)
// EXR and PNG place the cube's 6 charts side by side left to right (+x, −x, +y, −y, +z, −z).
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <span>
#include <vector>

#include "globe/core/types.h"
#include "globe/gim/domain_grid.h"
#include "globe/mesh/io.h"
#include "globe/mesh/mesh.h"

namespace globe {

/// The channels of a geometry image over a DomainGrid, viewed (not owned), in grid sample order
/// (DomainGrid::index). Every non-empty span has #S = grid.n_samples() entries, except
/// cell_diagonal_02 which has one per grid cell (grid_cells order).
struct GeometryImageChannels {
  std::span<const Vec3> positions;           ///< #S surface points (required)
  std::span<const std::uint8_t> valid = {};  ///< #S, 0 = invalid (hole); empty = all valid
  std::span<const Vec3> normals = {};        ///< #S unit normals, or empty
  std::span<const Vec3f> colors = {};        ///< #S RGB colors, or empty
  std::span<const Vec2> texcoords = {};      ///< #S texture coordinates, or empty
  std::span<const std::uint8_t> cell_diagonal_02 = {};  ///< #cells, 1 = corners 0–2; or empty
};

/// A geometry-image folder read back into memory.
struct GeometryImageFolder {
  DomainType domain = DomainType::Octahedron;  ///< report.json "domain"
  int n = 0;                                   ///< report.json "n"
  DomainGrid grid;                             ///< make_domain_grid(domain, n)
  std::vector<Vec3> positions;                 ///< #S, from geometry.exr (float32 values)
  std::vector<std::uint8_t> valid;             ///< #S, from geometry.exr's alpha (all 1 if none)
  std::vector<Vec3> normals;                   ///< #S from normals.exr, or empty
  std::vector<Vec3f> colors;                   ///< #S from colors.exr, or empty
  std::vector<Vec2> texcoords;                 ///< #S from texcoords.exr, or empty
  std::vector<std::uint8_t> cell_diagonal_02;  ///< #cells from diagonals.npy, or empty
  nlohmann::json report;                       ///< report.json as written

  /// Number of invalid samples.
  Index invalid_samples() const;
  /// A view of the channels, for write_geometry_image_folder.
  GeometryImageChannels channels() const;
};

/// Reads the folder `dir`. Throws globe::Error(IoError) when report.json is missing, not JSON or
/// has no "domain"/"n", or an image cannot be read; InvalidInput when an image's size or
/// diagonals.npy's cell count does not match the report's domain and n (naming both).
GeometryImageFolder read_geometry_image_folder(const std::filesystem::path& dir);

/// Writes the image files of `channels` over `grid` into `dir` (created if needed), and, when
/// `remesh` is given, remesh.ply (binary, always: the folder's readers load it) and the remesh
/// again as remesh<ext> in `remesh_format` (default .obj; Ply: remesh.ply alone; Auto = Obj). Files
/// are written concurrently, each atomically; if several fail, the error of the first in the list
/// above is thrown (whatever the scheduling). Throws globe::Error(InvalidInput) if a channel has
/// the wrong size, IoError when a file cannot be written. report.json is written by
/// write_geometry_image_report.
void write_geometry_image_folder(const std::filesystem::path& dir, const DomainGrid& grid,
                                 const GeometryImageChannels& channels,
                                 const Mesh* remesh = nullptr,
                                 MeshFormat remesh_format = MeshFormat::Obj);

/// Writes `report` (pretty, 2-space indent, newline-terminated) as dir/report.json, atomically.
void write_geometry_image_report(const std::filesystem::path& dir, const nlohmann::json& report);

}  // namespace globe
