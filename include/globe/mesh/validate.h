// The pipeline entry: checks that a mesh can be spherically parametrized (one closed, oriented,
// genus-0 2-manifold: the precondition of Praun & Hoppe 2003, §3) and either returns it cleaned
// (unreferenced vertices dropped, orientation made consistent and outward, optional repairs) or
// throws globe::Error(InvalidInput) with ONE actionable line naming the file, the count and the
// fix. `globe pm`, `globe param` and `globe remesh` all start here. Rules and the degenerate-face
// repair are documented in docs/mesh.md.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "globe/mesh/analysis.h"
#include "globe/mesh/io.h"
#include "globe/mesh/mesh.h"

namespace globe {

struct PipelineInputOptions {
  /// Keep only the component with the most faces (ties: the one with the lowest face index)
  /// instead of rejecting a mesh with several components (CLI --largest-component).
  bool largest_component = false;
  /// Repair degenerate faces instead of rejecting them (CLI --repair-degenerate): remove faces
  /// with a repeated index and exact duplicates, collapse (near-)zero-length edges, flip the
  /// longest edge of zero-area "cap" triangles; every operation keeps the mesh a 2-manifold.
  bool repair_degenerate = false;
  /// Accept boundary loops (for the hole filler, mesh/holes.h); otherwise they are rejected.
  bool allow_boundaries = false;
};

struct PreparedMesh {
  Mesh mesh;  ///< the cleaned mesh (attributes and hole flags carried)
  /// #V': input vertex of each kept vertex (ascending unless a repair merged vertices).
  std::vector<Index> vertex_map = {};
  /// #F': input face of each kept face (a flipped face maps to the face it replaced).
  std::vector<Index> face_map = {};
  std::vector<std::string> notes = {};  ///< what was changed ("dropped 3 unreferenced vertices")
  MeshInfo info = {};                   ///< analysis of the cleaned mesh
  Index repaired_faces = 0;             ///< faces removed or changed by repair_degenerate
  Index flipped_faces = 0;              ///< faces re-oriented for consistency / outward normals
  double seconds = 0.0;
};

/// Validates and cleans `mesh` for the spherical-parametrization pipeline. Throws
/// globe::Error(InvalidInput) with one line starting with mesh.name for: no faces, NaN/Inf
/// positions, several components (without largest_component), non-manifold edges or vertices,
/// degenerate or duplicate faces (without repair_degenerate, or when the repair cannot fix them),
/// boundaries (without allow_boundaries), genus ≠ 0, non-orientable surfaces.
PreparedMesh prepare_pipeline_input(const Mesh& mesh, const PipelineInputOptions& options = {});

/// read_mesh + prepare_pipeline_input; appends read and preparation notes to `notes` if given.
/// Throws what either throws (read errors are IoError, rejections InvalidInput).
Mesh load_pipeline_input(const std::filesystem::path& path,
                         const PipelineInputOptions& options = {},
                         std::vector<std::string>* notes = nullptr);

}  // namespace globe
