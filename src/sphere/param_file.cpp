#include "globe/sphere/param_file.h"

#include "globe/core/error.h"
#include "globe/mesh/holes.h"
#include "globe/mesh/io.h"

namespace globe {

std::filesystem::path param_file_path(const std::string& prefix) {
  if (prefix.size() >= 4 && prefix.substr(prefix.size() - 4) == ".ply") return prefix;
  return prefix + ".ply";
}

void write_param_file(const std::filesystem::path& path, const Mesh& mesh,
                      std::span<const Vec3> sphere_points) {
  if (sphere_points.size() != mesh.positions.size())
    throw_invalid_input(path.string() + ": " + std::to_string(sphere_points.size()) +
                        " sphere points for a mesh of " + std::to_string(mesh.n_vertices()) +
                        " vertices");
  std::vector<double> sx(sphere_points.size()), sy(sx.size()), sz(sx.size());
  for (std::size_t v = 0; v < sphere_points.size(); ++v) {
    sx[v] = sphere_points[v].x();
    sy[v] = sphere_points[v].y();
    sz[v] = sphere_points[v].z();
  }
  WriteOptions wo;
  wo.binary = true;
  wo.vertex_properties = {{"sx", sx}, {"sy", sy}, {"sz", sz}};
  write_mesh(mesh, path, wo);
}

ParamFile read_param_file(const std::filesystem::path& path) {
  ReadReport rep;
  ParamFile f;
  f.mesh = read_mesh(path, {}, &rep);
  const auto& p = rep.vertex_properties;
  const std::string name = path.string();
  if (!p.count("sx") || !p.count("sy") || !p.count("sz"))
    throw_invalid_input(name +
                        ": no per-vertex sx sy sz properties; pass the PREFIX.ply "
                        "written by `globe param`");
  f.sphere_points.resize(f.mesh.positions.size());
  for (std::size_t v = 0; v < f.sphere_points.size(); ++v) {
    Vec3 s(p.at("sx")[v], p.at("sy")[v], p.at("sz")[v]);
    const double len = s.norm();
    if (!(len > 0.5 && len < 2.0))
      throw_invalid_input(name + ": sphere point of vertex " + std::to_string(v) +
                          " is not a unit vector; re-run `globe param`");
    f.sphere_points[v] = s / len;
  }
  return f;
}

std::vector<std::string> write_parametrization_files(const std::string& prefix, const Mesh& raw,
                                                     const PreparedInput& in,
                                                     std::span<const Vec3> sphere_points) {
  if (sphere_points.size() != in.mesh.positions.size())
    throw_invalid_input(prefix + ": " + std::to_string(sphere_points.size()) +
                        " sphere points for a mesh of " + std::to_string(in.mesh.n_vertices()) +
                        " vertices");
  // The input's numbering when validation kept it (the prepared mesh differs only if the input
  // had unreferenced vertices or needed re-orientation; then the prepared mesh is written).
  const bool same = in.same_numbering();
  const PreparedMesh& prepared = in.prepared;
  Mesh sphere_mesh = same ? raw : prepared.mesh;
  Mesh ply_mesh = sphere_mesh;
  std::vector<Vec3> points(sphere_mesh.positions.size(), Vec3::UnitZ());
  if (same) {
    for (std::size_t v = 0; v < prepared.vertex_map.size(); ++v)
      points[prepared.vertex_map[v]] = sphere_points[v];
  } else {
    for (std::size_t v = 0; v < points.size(); ++v) points[v] = sphere_points[v];
  }
  sphere_mesh.positions = points;
  sphere_mesh.normals.clear();
  sphere_mesh.texcoords.clear();
  sphere_mesh.colors.clear();
  const std::string obj_path = prefix + ".sphere.obj";
  const std::string ply_path = prefix + ".ply";
  write_mesh(sphere_mesh, obj_path);
  // With holes, PREFIX.ply stores the closed mesh (the input's vertices, then the added ones; the
  // input's faces, then the hole faces), so `globe remesh --param` has every sphere point.
  std::vector<Vec3> ply_points = points;
  if (in.hole_faces > 0) {
    std::vector<Index> to_output;
    ply_mesh = in.output_mesh(&to_output);
    ply_points.assign(ply_mesh.positions.size(), Vec3::UnitZ());
    for (std::size_t v = 0; v < to_output.size(); ++v) ply_points[to_output[v]] = sphere_points[v];
  }
  write_param_file(ply_path, ply_mesh, ply_points);
  return {obj_path, ply_path};
}

void write_closed_param_file(const std::string& path, const PreparedInput& in,
                             std::span<const Vec3> sphere_points) {
  if (sphere_points.size() != in.mesh.positions.size())
    throw_invalid_input(path + ": " + std::to_string(sphere_points.size()) +
                        " sphere points for a mesh of " + std::to_string(in.mesh.n_vertices()) +
                        " vertices");
  std::vector<Index> to_output;
  const Mesh out = in.output_mesh(&to_output);
  std::vector<Vec3> points(out.positions.size(), Vec3::UnitZ());
  for (std::size_t v = 0; v < to_output.size(); ++v) points[to_output[v]] = sphere_points[v];
  write_param_file(param_file_path(path), out, points);
}

Mesh match_param_file(const ParamFile& file, const std::filesystem::path& file_path,
                      const Mesh& raw, std::string_view input_name, const PreparedInput& in,
                      std::vector<std::string>& notes) {
  const std::string ply = file_path.string();
  const std::string input(input_name);
  const Mesh& param_mesh = file.mesh;
  Mesh mesh;
  if (in.hole_faces == 0) {
    if (param_mesh.n_vertices() == raw.n_vertices() && param_mesh.n_faces() == raw.n_faces()) {
      mesh = raw;  // keeps the input's own attributes
      mesh.faces = param_mesh.faces;
    } else {
      mesh = param_mesh;
      notes.push_back("the parametrization's mesh differs from " + input +
                      " (cleaned by globe param); remeshed the mesh stored in " + ply);
    }
    if (!find_boundary_loops(mesh).empty())
      throw_invalid_input(ply + ": has boundary loops but " + input +
                          " is closed; pass the PREFIX.ply that `globe param` wrote for it");
    return mesh;
  }
  // PREFIX.ply of an open input holds the closed mesh: input vertices and faces, then those
  // added by the hole filling, which is re-run here and must give the same faces.
  mesh = in.output_mesh();
  if (param_mesh.n_vertices() == in.prepared.mesh.n_vertices() &&
      param_mesh.n_vertices() != mesh.n_vertices())
    throw_invalid_input(ply + ": holds only the " + std::to_string(param_mesh.n_vertices()) +
                        " vertices of the open surface, not the " +
                        std::to_string(mesh.n_vertices()) +
                        " of the closed one (written by an older globe param); re-run "
                        "`globe param` on " +
                        input);
  if (param_mesh.n_vertices() != mesh.n_vertices() || param_mesh.faces != mesh.faces)
    throw_invalid_input(
        ply + ": is not the parametrization of " + input + " with its " +
        std::to_string(in.boundary_loops) + " hole(s) closed (" +
        std::to_string(param_mesh.n_vertices()) + " vertices, " +
        std::to_string(param_mesh.n_faces()) + " faces; expected " +
        std::to_string(mesh.n_vertices()) + ", " + std::to_string(mesh.n_faces()) +
        "); re-run `globe param` on it with the same --hole-weight/--largest-component/"
        "--repair-degenerate flags");
  return mesh;
}

}  // namespace globe
