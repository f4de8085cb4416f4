// Input preparation for the spherical pipeline (paper §3 precondition, §5 holes): validation and
// the optional repairs (mesh/validate.h), then hole filling (mesh/holes.h), so that a genus-0
// surface with boundary loops is parametrized as a closed mesh whose added faces are flagged as
// holes. `globe param`, `globe remesh` and the Python module start here, so an open input is
// closed the same (deterministic) way by every front end and every job.
// Numbering: the closed mesh has the validated mesh's vertices, then the added ones; the files
// written for it (PREFIX.ply) use the input's numbering instead (PreparedInput::output_mesh).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "globe/mesh/holes.h"
#include "globe/mesh/mesh.h"
#include "globe/mesh/validate.h"

namespace globe {

struct PrepareInputOptions {
  /// Keep only the largest connected component instead of rejecting the mesh
  /// (CLI --largest-component; PipelineInputOptions::largest_component).
  bool largest_component = false;
  /// Repair degenerate faces instead of rejecting them (CLI --repair-degenerate).
  bool repair_degenerate = false;
  /// Close boundary loops (paper §5). false: a mesh with boundaries is rejected.
  bool fill_holes = true;
  HoleFillOptions holes = {};  ///< how holes are closed
};

/// The validated input and the closed mesh that is parametrized.
struct PreparedInput {
  PreparedMesh prepared;            ///< the validated input (open if it had holes)
  Mesh mesh;                        ///< what is parametrized: prepared.mesh with its holes closed
  Index input_vertices = 0;         ///< #V of the raw input
  Index input_faces = 0;            ///< #F of the raw input
  Index boundary_loops = 0;         ///< holes closed
  std::vector<Index> loop_lengths;  ///< edges per closed loop
  Index hole_faces = 0;             ///< faces added (flagged in mesh.hole_faces)
  Index added_vertices = 0;         ///< vertices added after prepared.mesh's vertices
  /// What preparation changed, one sentence each (validation notes, then the hole filling's).
  std::vector<std::string> notes;

  /// True when validation kept the raw input's vertex and face counts, so results can be given
  /// in the input's numbering (through prepared.vertex_map).
  bool same_numbering() const;
  /// `mesh` in the numbering the pipeline's files use (PREFIX.ply): when same_numbering(),
  /// vertex v < #V(prepared.mesh) becomes prepared.vertex_map[v] and the added vertices keep
  /// their indices after the input's; otherwise `mesh` unchanged. Faces (input faces, then hole
  /// faces, flags kept) and per-vertex attributes are renumbered alike. `to_output` (optional)
  /// receives the #V(mesh) map from mesh's vertices to the returned mesh's.
  Mesh output_mesh(std::vector<Index>* to_output = nullptr) const;
  /// The report fields boundary_loops, boundary_loop_lengths, hole_faces, added_vertices.
  nlohmann::json hole_report() const;
};

/// Validates `raw` (prepare_pipeline_input; throws globe::Error(InvalidInput) with one line) and,
/// when it has boundary loops and options.fill_holes, closes them (fill_holes). Deterministic.
PreparedInput prepare_input(const Mesh& raw, const PrepareInputOptions& options = {});

}  // namespace globe
