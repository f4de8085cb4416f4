// The pipeline entry shared by `globe param` and `globe remesh`: validation and repairs
// (mesh/validate.h) bound to CLI flags, then hole filling (mesh/holes.h, paper §5) so that a
// genus-0 surface with boundary loops is parametrized as a closed mesh whose added faces are
// marked as holes and down-weighted by --hole-weight.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "globe/mesh/holes.h"
#include "globe/mesh/validate.h"

namespace globe::cli {

struct PipelineFlags {
  bool largest_component = false;
  bool repair_degenerate = false;
  double hole_weight = kDefaultHoleWeight;  ///< energy factor of hole faces (mesh/holes.h)
};

/// Adds --largest-component, --repair-degenerate and --hole-weight.
void add_pipeline_flags(CLI::App* sub, PipelineFlags& flags);

struct PipelineInput {
  PreparedMesh prepared;     ///< the validated input (open if it had holes)
  Mesh mesh;                 ///< what is parametrized: `prepared.mesh` with holes closed
  Index boundary_loops = 0;  ///< holes closed
  std::vector<Index> loop_lengths;
  Index hole_faces = 0;      ///< faces added (flagged in mesh.hole_faces)
  Index added_vertices = 0;  ///< vertices added after prepared.mesh's vertices
  std::vector<std::string> notes;
};

/// Validates `raw` (throws one actionable line) and closes its holes.
PipelineInput prepare_for_pipeline(const Mesh& raw, const PipelineFlags& flags);

/// The closed mesh `in.mesh` in the numbering `globe param` writes (its PREFIX.ply): when the
/// validated mesh kept `raw`'s vertex and face counts, vertex v < #V(raw) of in.mesh becomes
/// in.prepared.vertex_map[v] and the vertices added by hole filling keep their indices after
/// raw's; otherwise in.mesh unchanged. Faces (input faces, then hole faces, flags kept) and the
/// per-vertex attributes are renumbered alike. `to_output` (optional) receives the #V(in.mesh)
/// map from in.mesh's vertices to the returned mesh's.
Mesh closed_mesh_in_output_numbering(const Mesh& raw, const PipelineInput& in,
                                     std::vector<Index>* to_output = nullptr);

/// JSON fields boundary_loops, boundary_loop_lengths, hole_faces, added_vertices.
void add_hole_report(nlohmann::json& j, const PipelineInput& in);

}  // namespace globe::cli
