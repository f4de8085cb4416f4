// Mesh file input/output: OBJ, OFF, PLY (ascii, binary little/big endian) and STL (ascii/binary)
// into a globe::Mesh, and OBJ/OFF/PLY, binary STL and glTF 2.0 binary (.glb, via tinygltf) out.
// Readers keep the raw face list exactly as the file has it (no silent repair of non-manifold
// input) so that analysis (mesh/analysis.h) and validation (mesh/validate.h) can *report* problems;
// see docs/mesh.md for why. Polygons are fan-triangulated (noted in ReadReport). Every writer goes
// through write_file_atomically. Not a paper section: the pipeline entry that every stage of Praun
// & Hoppe 2003 starts from.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "globe/mesh/mesh.h"

namespace globe {

/// File formats; Auto chooses from the path extension (.obj .off .ply .stl .glb,
/// case-insensitive). Glb (glTF 2.0 binary) is written, not read.
enum class MeshFormat { Auto, Obj, Off, Ply, Stl, Glb };

/// The format named `name` (obj, off, ply, stl, glb; a --format value). Throws
/// globe::Error(InvalidInput) naming the accepted names.
MeshFormat parse_mesh_format(const std::string& name);

/// Per-vertex scalar channels by name, each with exactly #V values (e.g. "sx", "sy", "sz").
using VertexProperties = std::map<std::string, std::vector<double>>;

struct ReadOptions {
  /// Format of the file; Auto = from the extension (a file without a known extension throws).
  MeshFormat format = MeshFormat::Auto;
  /// STL stores unindexed triangles: merge corners with bit-identical positions into one vertex
  /// (true, the only way to get connectivity). false keeps 3 vertices per triangle.
  bool weld_stl = true;
  /// Read normals, colors and texture coordinates when the file has them (false: positions only).
  bool read_attributes = true;
  /// Hard limit on element counts declared in headers (OFF/PLY/STL), to reject absurd files
  /// before allocating. Default 2^30 elements.
  std::int64_t max_elements = std::int64_t{1} << 30;
};

struct ReadReport {
  /// What was read: "obj", "off", "ply-ascii", "ply-binary-le", "ply-binary-be", "stl-ascii",
  /// "stl-binary".
  std::string format;
  Index polygons_triangulated = 0;  ///< faces with > 3 corners that were fan-split
  Index triangles_added = 0;        ///< extra triangles the fan split produced
  Index welded_vertices = 0;        ///< STL: corners merged into existing vertices
  /// Extra per-vertex scalar properties found in a PLY vertex element (anything other than
  /// x y z nx ny nz red green blue [alpha] s t u v texture_u texture_v), by name, #V values each.
  VertexProperties vertex_properties = {};
  /// Human-readable notes ("12 quads fan-triangulated", "texture seams: kept the first texcoord
  /// of 40 vertices", ...). Never errors: errors throw.
  std::vector<std::string> notes;
  double seconds = 0.0;  ///< wall-clock reading time
};

struct WriteOptions {
  /// Format; Auto = from the extension of the output path.
  MeshFormat format = MeshFormat::Auto;
  /// PLY only: write binary little endian (true) or ascii (false). STL is always binary.
  bool binary = false;
  /// Write the mesh's normals / colors / texcoords when present (OBJ: vn/vt lines, colors as
  /// "v x y z r g b"; OFF: colors as COFF, normals as NOFF; PLY: all as vertex properties).
  bool write_attributes = true;
  /// PLY only: extra per-vertex float properties to write after the standard ones, by name; each
  /// must have #V values (throws InvalidInput otherwise). Other formats throw InvalidInput when
  /// this is non-empty, rather than dropping data silently.
  VertexProperties vertex_properties = {};
  /// Significant digits for ascii coordinates (17 round-trips doubles; 9 round-trips floats).
  int precision = 17;
  /// glTF only: PNG bytes embedded as the material's base-colour texture, mapped by the mesh's
  /// texcoords (which must then be present; v up, as in OBJ/PLY: flipped to glTF's top-left
  /// origin). Empty: no texture. glTF stores float32 positions (relative to the bounding-box
  /// centre, the node's translation), unit float normals, colors and texcoords when present.
  std::string gltf_texture_png = {};
};

/// Reads a triangle mesh. `mesh.name` is set to the file name. Faces keep the file's vertex order
/// and indices (0-based), including duplicate, degenerate and non-manifold faces.
/// Throws globe::Error(IoError) with "FILE: reason" or "FILE:LINE: reason" for unreadable, empty,
/// truncated or non-mesh files, out-of-range/negative indices, NaN/Inf coordinates.
Mesh read_mesh(const std::filesystem::path& path, const ReadOptions& options = {},
               ReadReport* report = nullptr);

/// Parses a mesh from bytes already in memory (`format` must not be Auto); `name` is used in
/// error messages. Same behaviour and errors as read_mesh (used by read_mesh and the fuzzers).
Mesh parse_mesh(std::string_view bytes, MeshFormat format, const std::string& name,
                const ReadOptions& options = {}, ReadReport* report = nullptr);

/// Writes `mesh` atomically (temporary file + rename; nothing is left behind on failure) in
/// output_mesh_format(path, options.format).
/// Throws globe::Error(InvalidInput) for an unknown extension, an extension that contradicts
/// options.format, invalid face indices or attribute
/// arrays whose size is not #V, and IoError when the file cannot be written.
void write_mesh(const Mesh& mesh, const std::filesystem::path& path,
                const WriteOptions& options = {});

/// Format chosen for `path` by its extension; throws InvalidInput for an unknown extension.
MeshFormat format_from_extension(const std::filesystem::path& path);

/// The file extension of `format`: ".obj", ".off", ".ply", ".stl" or ".glb" (Auto: "").
std::string mesh_format_extension(MeshFormat format);

/// The lower-case name of `format` as parse_mesh_format accepts it ("auto" for Auto).
std::string mesh_format_name(MeshFormat format);

/// The format write_mesh writes `path` in: `requested` unless it is Auto, else the extension's.
/// A file name whose extension is another known mesh format is refused rather than given bytes
/// its name contradicts: throws globe::Error(InvalidInput) "out.obj: the name ends in .obj but
/// the format asked for is glb; name the file out.glb or ask for obj". A name without a mesh
/// extension is written as asked. With Auto, an unknown extension throws InvalidInput listing
/// the extensions that can be written (.obj .off .ply .stl .glb).
MeshFormat output_mesh_format(const std::filesystem::path& path, MeshFormat requested);

}  // namespace globe
