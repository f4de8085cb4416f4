#include "globe/mesh/prepare.h"

#include <utility>

namespace globe {

PreparedInput prepare_input(const Mesh& raw, const PrepareInputOptions& options) {
  PipelineInputOptions po;
  po.largest_component = options.largest_component;
  po.repair_degenerate = options.repair_degenerate;
  po.allow_boundaries = options.fill_holes;
  PreparedInput in;
  in.input_vertices = raw.n_vertices();
  in.input_faces = raw.n_faces();
  in.prepared = prepare_pipeline_input(raw, po);
  in.notes = in.prepared.notes;
  if (in.prepared.info.boundary_loops == 0) {
    in.mesh = in.prepared.mesh;
    return in;
  }
  HoleFillResult filled = fill_holes(in.prepared.mesh, options.holes);
  in.mesh = std::move(filled.mesh);
  in.boundary_loops = filled.boundary_loops;
  in.loop_lengths = filled.loop_lengths;
  in.hole_faces = filled.hole_faces;
  in.added_vertices = filled.added_vertices;
  in.notes.push_back("closed " + std::to_string(filled.boundary_loops) + " boundary loop(s) with " +
                     std::to_string(filled.hole_faces) + " hole faces (" +
                     std::to_string(filled.added_vertices) +
                     " added vertices); hole faces are weighted by --hole-weight");
  return in;
}

bool PreparedInput::same_numbering() const {
  return prepared.mesh.n_vertices() == input_vertices && prepared.mesh.n_faces() == input_faces;
}

Mesh PreparedInput::output_mesh(std::vector<Index>* to_output) const {
  const Index nv = mesh.n_vertices();
  std::vector<Index> map(nv);
  for (Index v = 0; v < nv; ++v) map[v] = v;
  if (same_numbering())
    for (std::size_t v = 0; v < prepared.vertex_map.size(); ++v) map[v] = prepared.vertex_map[v];
  Mesh out = mesh;
  auto permute = [&](auto& dst, const auto& src) {
    if (src.size() != static_cast<std::size_t>(nv)) return;
    for (Index v = 0; v < nv; ++v) dst[map[v]] = src[v];
  };
  permute(out.positions, mesh.positions);
  permute(out.normals, mesh.normals);
  permute(out.colors, mesh.colors);
  permute(out.texcoords, mesh.texcoords);
  for (Face& f : out.faces)
    for (Index& v : f) v = map[v];
  if (to_output) *to_output = std::move(map);
  return out;
}

nlohmann::json PreparedInput::hole_report() const {
  return {{"boundary_loops", boundary_loops},
          {"boundary_loop_lengths", loop_lengths},
          {"hole_faces", hole_faces},
          {"added_vertices", added_vertices}};
}

}  // namespace globe
