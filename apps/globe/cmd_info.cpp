// `globe info MESH [--json]`: reads a mesh and reports its topology and quality (mesh/analysis.h).
// The JSON keys are those of issue 2 (vertices, faces, edges, components, ...) plus extras.
#include <cstdio>

#include "cli_common.h"
#include "globe/core/error.h"
#include "globe/mesh/analysis.h"
#include "globe/mesh/io.h"

namespace globe::cli {

namespace {

struct InfoArgs {
  std::string input;
  CommonFlags common;
};

nlohmann::json info_json(const MeshInfo& info, const ReadReport& rep, const Mesh& mesh,
                         const std::string& path) {
  nlohmann::json j;
  j["file"] = path;
  j["format"] = rep.format;
  j["vertices"] = info.vertices;
  j["faces"] = info.faces;
  j["edges"] = info.edges;
  j["components"] = info.components;
  j["component_sizes"] = info.component_sizes;
  j["boundary_loops"] = info.boundary_loops;
  j["boundary_loop_lengths"] = info.boundary_loop_lengths;
  j["boundary_edges"] = info.boundary_edges;
  j["non_manifold_edges"] = info.non_manifold_edges;
  j["non_manifold_vertices"] = info.non_manifold_vertices;
  j["non_manifold_vertex_ids"] = info.non_manifold_vertex_ids;
  j["duplicate_faces"] = info.duplicate_faces;
  j["degenerate_faces"] = info.degenerate_faces;
  j["repeated_index_faces"] = info.repeated_index_faces;
  j["zero_area_faces"] = info.zero_area_faces;
  j["unreferenced_vertices"] = info.unreferenced_vertices;
  j["coincident_vertices"] = info.coincident_vertices;
  j["consistently_oriented"] = info.consistently_oriented;
  j["euler_characteristic"] = info.euler_characteristic;
  j["genus"] = info.genus ? nlohmann::json(*info.genus) : nlohmann::json(nullptr);
  j["closed_genus0"] = info.is_closed_genus0();
  j["bbox_diagonal"] = info.bbox_diagonal;
  j["area"] = info.area;
  j["signed_volume"] = info.signed_volume;
  j["min_angle_deg"] = info.min_angle_deg;
  j["faces_min_angle_below_1deg"] = info.faces_min_angle_below_1deg;
  j["has_normals"] = mesh.has_normals();
  j["has_colors"] = mesh.has_colors();
  j["has_texcoords"] = mesh.has_texcoords();
  nlohmann::json props = nlohmann::json::array();
  for (const auto& [name, values] : rep.vertex_properties) props.push_back(name);
  j["vertex_properties"] = props;
  j["notes"] = rep.notes;
  j["read_seconds"] = rep.seconds;
  j["analysis_seconds"] = info.seconds;
  return j;
}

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
    ReadReport rep;
    Mesh mesh = read_mesh(args->input, {}, &rep);
    MeshInfo info = analyze_mesh(mesh);
    if (args->common.json) {
      print_json(info_json(info, rep, mesh, args->input));
    } else {
      print_summary(info, rep, args->input);
    }
  });
}

}  // namespace globe::cli
