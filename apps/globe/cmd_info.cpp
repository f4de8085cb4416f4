// `globe info MESH [--json]`: reads a mesh and reports its topology and quality (mesh/info_job.h).
// The JSON keys are those of issue 2 (vertices, faces, edges, components, ...) plus extras.
#include <cstdio>

#include "cli_common.h"
#include "globe/core/error.h"
#include "globe/mesh/info_job.h"

namespace globe::cli {

namespace {

struct InfoArgs {
  std::string input;
  CommonFlags common;
};

std::string join(const std::vector<Index>& v, std::size_t max_items = 8) {
  std::string s;
  for (std::size_t i = 0; i < v.size() && i < max_items; ++i)
    s += (i ? ", " : "") + std::to_string(v[i]);
  if (v.size() > max_items) s += ", ...";
  return s;
}

void print_summary(const MeshInfo& info, const ReadReport& rep, const std::string& path) {
  std::printf("%s (%s)\n", path.c_str(), rep.format.c_str());
  std::printf("  vertices %d, faces %d, edges %d, Euler characteristic %d\n", info.vertices,
              info.faces, info.edges, info.euler_characteristic);
  std::printf("  genus %s, components %d%s%s%s\n",
              info.genus ? std::to_string(*info.genus).c_str() : "undefined", info.components,
              info.components > 1 ? " (faces: " : "",
              info.components > 1 ? join(info.component_sizes).c_str() : "",
              info.components > 1 ? ")" : "");
  std::printf("  boundary loops %d%s%s%s\n", info.boundary_loops,
              info.boundary_loops ? " (edges: " : "",
              info.boundary_loops ? join(info.boundary_loop_lengths).c_str() : "",
              info.boundary_loops ? ")" : "");
  std::printf("  non-manifold edges %d, non-manifold vertices %d%s%s%s\n", info.non_manifold_edges,
              info.non_manifold_vertices, info.non_manifold_vertices ? " (ids: " : "",
              info.non_manifold_vertices ? join(info.non_manifold_vertex_ids).c_str() : "",
              info.non_manifold_vertices ? ")" : "");
  std::printf("  duplicate faces %d, degenerate faces %d, unreferenced vertices %d\n",
              info.duplicate_faces, info.degenerate_faces, info.unreferenced_vertices);
  std::printf("  consistently oriented %s, closed genus-0 manifold %s\n",
              info.consistently_oriented ? "yes" : "no", info.is_closed_genus0() ? "yes" : "no");
  std::printf("  bbox diagonal %.6g, area %.6g, smallest angle %.4g deg\n", info.bbox_diagonal,
              info.area, info.min_angle_deg);
  for (const std::string& note : rep.notes) std::printf("  note: %s\n", note.c_str());
}

}  // namespace

void register_info_command(CLI::App& app) {
  auto args = std::make_shared<InfoArgs>();
  auto* sub = app.add_subcommand(
      "info", "Report a mesh's topology and quality (components, boundaries, genus, ...)");
  sub->add_option("mesh", args->input, "input mesh (.obj .off .ply .stl)")->required();
  add_common_flags(sub, args->common);
  sub->callback([args] {
    const InfoJobResult r = info_job(args->input);
    if (args->common.json) {
      print_json(r.report());
    } else {
      print_summary(r.info, r.read, args->input);
    }
  });
}

}  // namespace globe::cli
