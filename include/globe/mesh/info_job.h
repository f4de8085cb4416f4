// The mesh report job (`globe info`, Python `info`): read a mesh file and analyze its topology and
// quality (mesh/analysis.h), with what the reader noticed (mesh/io.h ReadReport). Its report() is
// the CLI's --json, key for key.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "globe/mesh/analysis.h"
#include "globe/mesh/io.h"

namespace globe {

struct InfoJobResult {
  std::string file;  ///< the path as given
  Mesh mesh;         ///< the mesh as read
  ReadReport read;   ///< format, notes, extra vertex properties, reading seconds
  MeshInfo info;     ///< analyze_mesh(mesh)

  /// The report: file, format, every MeshInfo count and measure, has_normals / has_colors /
  /// has_texcoords, vertex_properties, notes, read_seconds, analysis_seconds.
  nlohmann::json report() const;
};

/// Reads `path` and analyzes it. Throws what read_mesh throws.
InfoJobResult info_job(const std::filesystem::path& path);

/// The same report for a mesh already in memory (`read` as its reader filled it, or empty).
InfoJobResult info_job(const Mesh& mesh, std::string file, ReadReport read = {});

}  // namespace globe
