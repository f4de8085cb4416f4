#include "globe/render/figures.h"

#include <algorithm>
#include <array>

#include "globe/core/error.h"
#include "globe/core/timer.h"
#include "globe/mesh/io.h"

namespace globe {

namespace {

RenderOptions panel(const FigureOptions& f) {
  if (f.panel_size < 16 || f.panel_size > 8192)
    throw_invalid_input("figure: panel size " + std::to_string(f.panel_size) +
                        " is outside 16 ... 8192 pixels");
  RenderOptions o;
  o.width = o.height = f.panel_size;
  o.view = f.view;
  o.supersample = f.supersample;
  return o;
}

// Edges drawn over a dense mesh merge into grey; thinner lines keep the density readable.
float wire_width_for(const Mesh& mesh, int panel_size) {
  const double faces_per_pixel = double(mesh.n_faces()) / (double(panel_size) * panel_size);
  return faces_per_pixel > 0.02 ? 0.5f : 1.0f;
}

}  // namespace

Picture remesh_figure(const Mesh& input, const Mesh& remesh, const FigureOptions& options) {
  RenderOptions o = panel(options);
  o.frame = frame_of(input);
  const std::array<Picture, 2> p = {render_mesh(input, o).picture, render_mesh(remesh, o).picture};
  return side_by_side(p, options.gap);
}

Picture sphere_figure(const Mesh& input, std::span<const Vec3> sphere_points,
                      const FigureOptions& options) {
  if (sphere_points.size() != input.positions.size())
    throw_invalid_input(input.name + ": " + std::to_string(sphere_points.size()) +
                        " sphere points for " + std::to_string(input.n_vertices()) +
                        " vertices; pass the parametrization of this mesh");
  RenderOptions o = panel(options);
  o.surface_color = sphere_checkerboard(sphere_points, input.faces);
  Picture model = render_mesh(input, o).picture;

  Mesh sphere;
  sphere.name = input.name + " on the sphere";
  sphere.positions.assign(sphere_points.begin(), sphere_points.end());
  sphere.faces = input.faces;
  sphere.normals = sphere.positions;  // the sphere's own normals: smooth whatever the faces
  RenderOptions s = panel(options);
  s.frame = {Vec3::Zero(), 1.0};
  s.wireframe = true;
  s.wire_width = wire_width_for(input, options.panel_size);
  s.color = Vec3f(0.62f, 0.74f, 0.9f);
  s.cull_back_faces = true;  // the sphere is closed
  const std::array<Picture, 2> p = {std::move(model), render_mesh(sphere, s).picture};
  return side_by_side(p, options.gap);
}

Picture lod_strip(std::span<const LodLevel> levels, const FigureOptions& options) {
  if (levels.empty()) return {};
  // Levels come finest first from geometry_image_lod; the strip reads coarse to fine.
  const LodLevel* finest = &levels.front();
  for (const LodLevel& l : levels)
    if (l.n > finest->n) finest = &l;
  RenderOptions o = panel(options);
  o.frame = frame_of(finest->remesh.mesh);
  o.shading = Shading::Flat;
  std::vector<const LodLevel*> order;
  for (const LodLevel& l : levels) order.push_back(&l);
  std::sort(order.begin(), order.end(), [](auto* a, auto* b) { return a->n < b->n; });
  std::vector<Picture> pictures;
  for (const LodLevel* l : order) {
    o.wireframe = true;
    o.wire_width = wire_width_for(l->remesh.mesh, options.panel_size);
    pictures.push_back(render_mesh(l->remesh.mesh, o).picture);
  }
  return side_by_side(pictures, options.gap);
}

RemeshViewsResult write_remesh_views(const std::filesystem::path& dir, const Mesh& input,
                                     std::span<const Vec3> input_sphere, const RemeshResult& result,
                                     const RemeshViewsOptions& options) {
  Stopwatch watch;
  if (input_sphere.size() != input.positions.size())
    throw_invalid_input(input.name + ": " + std::to_string(input_sphere.size()) +
                        " sphere points for " + std::to_string(input.n_vertices()) + " vertices");
  RemeshViewsResult r;
  std::filesystem::create_directories(dir);
  if (options.pictures) {
    write_picture(dir / "remesh.png", remesh_figure(input, result.remesh.mesh, options.figure));
    r.written.push_back(dir / "remesh.png");
    write_picture(dir / "sphere.png", sphere_figure(input, input_sphere, options.figure));
    r.written.push_back(dir / "sphere.png");
  }
  if (options.gltf) {
    write_mesh(result.remesh.mesh, dir / "remesh.glb");
    r.written.push_back(dir / "remesh.glb");
  }
  if (options.input_ply) {
    WriteOptions wo;
    wo.binary = true;
    std::vector<double> sx(input_sphere.size()), sy(sx.size()), sz(sx.size());
    for (std::size_t v = 0; v < sx.size(); ++v) {
      sx[v] = input_sphere[v].x();
      sy[v] = input_sphere[v].y();
      sz[v] = input_sphere[v].z();
    }
    wo.vertex_properties = {{"sx", std::move(sx)}, {"sy", std::move(sy)}, {"sz", std::move(sz)}};
    write_mesh(input, dir / "input.ply", wo);
    r.written.push_back(dir / "input.ply");
  }
  r.seconds = watch.seconds();
  return r;
}

Mesh read_render_input(const std::filesystem::path& input) {
  std::error_code ec;
  if (!std::filesystem::is_directory(input, ec)) return read_mesh(input);
  const std::filesystem::path ply = input / "remesh.ply";
  if (!std::filesystem::exists(ply, ec))
    throw_io_error(input.string() +
                   ": is a directory without remesh.ply; pass a mesh file or the output "
                   "directory of `globe remesh` or one level of `globe lod`");
  return read_mesh(ply);
}

RenderResult render_file(const std::filesystem::path& input, const std::filesystem::path& output,
                         const RenderOptions& options) {
  Stopwatch watch;
  const Mesh mesh = read_render_input(input);
  RenderResult r = render_mesh(mesh, options);
  write_picture(output, r.picture);
  r.seconds = watch.seconds();
  return r;
}

}  // namespace globe
