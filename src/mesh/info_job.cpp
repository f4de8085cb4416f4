#include "globe/mesh/info_job.h"

namespace globe {

nlohmann::json InfoJobResult::report() const {
  nlohmann::json j;
  j["file"] = file;
  j["format"] = read.format;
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
  for (const auto& [name, values] : read.vertex_properties) props.push_back(name);
  j["vertex_properties"] = props;
  j["notes"] = read.notes;
  j["read_seconds"] = read.seconds;
  j["analysis_seconds"] = info.seconds;
  return j;
}

InfoJobResult info_job(const std::filesystem::path& path) {
  ReadReport read;
  Mesh mesh = read_mesh(path, {}, &read);
  return info_job(mesh, path.string(), std::move(read));
}

InfoJobResult info_job(const Mesh& mesh, std::string file, ReadReport read) {
  InfoJobResult r;
  r.file = std::move(file);
  r.mesh = mesh;
  r.read = std::move(read);
  r.info = analyze_mesh(r.mesh);
  return r;
}

}  // namespace globe
