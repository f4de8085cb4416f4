// The parametrization file (paper §3: the map M → S as one unit vector per vertex): PREFIX.ply,
// the mesh with per-vertex float properties sx sy sz, written by `globe param` (and `globe remesh
// --save-param`) and read back by `globe remesh --param` and the Python module. For an input with
// holes (paper §5) it holds the closed mesh: the input's vertices and faces, then those the hole
// filling added, so every sphere point is stored. PREFIX.sphere.obj beside it is the input's
// faces over the sphere points, for viewing.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "globe/core/types.h"
#include "globe/mesh/mesh.h"
#include "globe/mesh/prepare.h"

namespace globe {

/// `prefix` + ".ply" unless it already ends in ".ply".
std::filesystem::path param_file_path(const std::string& prefix);

/// Writes `mesh` as binary PLY with per-vertex properties sx sy sz = sphere_points (#V), atomic.
/// Throws globe::Error(InvalidInput) if the sizes differ, IoError when it cannot be written.
void write_param_file(const std::filesystem::path& path, const Mesh& mesh,
                      std::span<const Vec3> sphere_points);

/// A parametrization read back.
struct ParamFile {
  Mesh mesh;                        ///< the mesh stored in the file (attributes kept)
  std::vector<Vec3> sphere_points;  ///< #V unit vectors (normalized on reading)
};

/// Reads a PREFIX.ply. Throws globe::Error(IoError) when it cannot be read, InvalidInput when it
/// has no sx sy sz properties or a sphere point is not (close to) a unit vector.
ParamFile read_param_file(const std::filesystem::path& path);

/// The output of `globe param` for the parametrization `sphere_points` (#V of in.mesh) of
/// in = prepare_input(raw): PREFIX.sphere.obj (the input's faces over the sphere points, in the
/// input's numbering; no attributes) and PREFIX.ply (the input with sx sy sz; the closed mesh
/// when holes were filled). Returns the two paths written.
std::vector<std::string> write_parametrization_files(const std::string& prefix, const Mesh& raw,
                                                     const PreparedInput& in,
                                                     std::span<const Vec3> sphere_points);

/// Writes `path` (param_file_path applied) as the closed mesh in.output_mesh() with its sphere
/// points (`globe remesh --save-param`), so it can be remeshed again with --param.
void write_closed_param_file(const std::string& path, const PreparedInput& in,
                             std::span<const Vec3> sphere_points);

/// The mesh a parametrization file parametrizes, checked against the input it is used with:
/// `raw` (as read from `input_name`) and in = prepare_input(raw). A closed input with the file's
/// counts is remeshed with its own attributes and the file's faces; otherwise the file's mesh
/// (with a note). An open input must match the closed mesh its hole filling gives, face for face.
/// Throws globe::Error(InvalidInput) with a one-line fix when the file is not the
/// parametrization of this input. Appends notes to `notes`.
Mesh match_param_file(const ParamFile& file, const std::filesystem::path& file_path,
                      const Mesh& raw, std::string_view input_name, const PreparedInput& in,
                      std::vector<std::string>& notes);

}  // namespace globe
