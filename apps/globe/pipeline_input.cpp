#include "pipeline_input.h"

namespace globe::cli {

void add_pipeline_flags(CLI::App* sub, PipelineFlags& flags) {
  sub->add_flag("--largest-component", flags.largest_component,
                "Keep only the largest connected component instead of rejecting the mesh");
  sub->add_flag("--repair-degenerate", flags.repair_degenerate,
                "Repair degenerate faces (collapse zero-length edges, flip caps) instead of "
                "rejecting them");
  sub->add_option("--hole-weight", flags.hole_weight,
                  "Stretch-energy factor of the faces that close holes (paper §5 suggests 1e-6, "
                  "which lets holes collapse into slits the remesh bridges)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
}

PipelineInput prepare_for_pipeline(const Mesh& raw, const PipelineFlags& flags) {
  PipelineInputOptions po;
  po.largest_component = flags.largest_component;
  po.repair_degenerate = flags.repair_degenerate;
  po.allow_boundaries = true;
  PipelineInput in;
  in.prepared = prepare_pipeline_input(raw, po);
  in.notes = in.prepared.notes;
  if (in.prepared.info.boundary_loops == 0) {
    in.mesh = in.prepared.mesh;
    return in;
  }
  HoleFillResult filled = fill_holes(in.prepared.mesh);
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

Mesh closed_mesh_in_output_numbering(const Mesh& raw, const PipelineInput& in,
                                     std::vector<Index>* to_output) {
  const Mesh& open = in.prepared.mesh;
  const Index nv = in.mesh.n_vertices();
  std::vector<Index> map(nv);
  for (Index v = 0; v < nv; ++v) map[v] = v;
  const bool same_numbering =
      open.n_vertices() == raw.n_vertices() && open.n_faces() == raw.n_faces();
  if (same_numbering)
    for (std::size_t v = 0; v < in.prepared.vertex_map.size(); ++v)
      map[v] = in.prepared.vertex_map[v];
  Mesh out = in.mesh;
  auto permute = [&](auto& dst, const auto& src) {
    if (src.size() != static_cast<std::size_t>(nv)) return;
    for (Index v = 0; v < nv; ++v) dst[map[v]] = src[v];
  };
  permute(out.positions, in.mesh.positions);
  permute(out.normals, in.mesh.normals);
  permute(out.colors, in.mesh.colors);
  permute(out.texcoords, in.mesh.texcoords);
  for (Face& f : out.faces)
    for (Index& v : f) v = map[v];
  if (to_output) *to_output = std::move(map);
  return out;
}

void add_hole_report(nlohmann::json& j, const PipelineInput& in) {
  j["boundary_loops"] = in.boundary_loops;
  j["boundary_loop_lengths"] = in.loop_lengths;
  j["hole_faces"] = in.hole_faces;
  j["added_vertices"] = in.added_vertices;
}

}  // namespace globe::cli
