#include "globe/render/figures.h"

#include <algorithm>
#include <array>

#include "globe/core/error.h"
#include "globe/core/timer.h"
#include "globe/domain/domain.h"
#include "globe/domain/domain_map.h"
#include "globe/gim/domain_grid.h"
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

Vec3f domain_face_color(int k) {
  static const Vec3f pal[8] = {{0.95f, 0.55f, 0.45f}, {0.55f, 0.8f, 0.5f},  {0.5f, 0.65f, 0.95f},
                               {0.95f, 0.85f, 0.4f},  {0.75f, 0.55f, 0.9f}, {0.45f, 0.85f, 0.85f},
                               {0.9f, 0.6f, 0.8f},    {0.7f, 0.7f, 0.6f}};
  return pal[k % 8];
}

}  // namespace

Picture domain_figure(DomainType type, int n, const FigureOptions& options) {
  const DomainGrid g = make_domain_grid(type, n);
  const std::vector<Face> tris = grid_triangles(g);
  const DomainPolyhedron poly = domain_polyhedron(type, 4);
  std::vector<Vec3f> tri_color(tris.size());
  for (std::size_t k = 0; k < tris.size(); ++k) {
    const Vec3 c = (g.points[tris[k][0]] + g.points[tris[k][1]] + g.points[tris[k][2]]) / 3;
    Vec3 bary;
    const Index f = locate_on_polyhedron(poly, c, bary);
    tri_color[k] = domain_face_color(type == DomainType::Cube ? f / 4 : f);
  }
  const SurfaceColor by_face = [&tri_color](Index f, const Vec3f&) { return tri_color[f]; };

  // Panel 1: the unfolded grid in the plane (image rows up), one vertex per triangle corner so
  // that the tetrahedron's wrapped last column can be drawn at its own place.
  Mesh flat;
  flat.name = domain_name(type) + " grid";
  for (const Face& t : tris) {
    std::array<Vec3, 3> p;
    for (int k = 0; k < 3; ++k) {
      const Index s = t[k];
      const int c = s / (g.width * g.height), r = s % (g.width * g.height);
      const double i = r % g.width, j = r / g.width;
      if (type == DomainType::Cube)
        p[k] = Vec3((c % 3) * (n + 2) + i, -(c / 3) * (n + 2) + (n - j), 0);
      else if (type == DomainType::Tetrahedron)
        p[k] = Vec3(i, n / 2.0 - j, 0);
      else
        p[k] = Vec3(i, j, 0);
    }
    if (type == DomainType::Tetrahedron)  // the last column wraps to column 0: draw it at 2n
      for (Vec3& q : p)
        if (std::max({p[0].x(), p[1].x(), p[2].x()}) - q.x() > n) q.x() = 2.0 * n;
    const Index b = flat.n_vertices();
    for (const Vec3& q : p) flat.positions.push_back(q);
    // CCW seen from +z, whatever the grid's own orientation.
    const bool ccw = (p[1] - p[0]).cross(p[2] - p[0]).z() > 0;
    flat.faces.push_back(ccw ? Face{b, b + 1, b + 2} : Face{b, b + 2, b + 1});
  }
  RenderOptions o = panel(options);
  o.view = parse_view("front");
  o.shading = Shading::Flat;
  o.wireframe = true;
  o.wire_width = 0.7f;
  o.surface_color = by_face;
  std::vector<Picture> panels;
  panels.push_back(render_mesh(flat, o).picture);

  // Panels 2 and 3: the samples on the sphere, gnomonic and optimized maps.
  for (DomainMapKind kind : {DomainMapKind::Gnomonic, DomainMapKind::Optimized}) {
    const DomainMap map(type, {.kind = kind});
    Mesh sphere;
    sphere.positions = grid_sphere_points(g, map);
    sphere.faces = tris;
    sphere.normals = sphere.positions;
    RenderOptions s = panel(options);
    s.frame = {Vec3::Zero(), 1.0};
    s.view = options.view;
    s.wireframe = true;
    s.wire_width = 0.7f;
    s.surface_color = by_face;
    s.cull_back_faces = true;
    panels.push_back(render_mesh(sphere, s).picture);
  }
  return side_by_side(panels, options.gap);
}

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

RenderResult render_files(std::span<const std::filesystem::path> inputs,
                          const std::filesystem::path& output, const RenderOptions& options,
                          int gap) {
  Stopwatch watch;
  if (inputs.empty()) throw_invalid_input("render: no input mesh");
  if (gap < 0 || gap > 4096)
    throw_invalid_input("render: gap " + std::to_string(gap) + " is outside 0 ... 4096 pixels");
  RenderOptions o = options;
  std::vector<Picture> panels;
  RenderResult r;
  for (const std::filesystem::path& input : inputs) {
    const Mesh mesh = read_render_input(input);
    if (o.frame.radius <= 0.0) o.frame = frame_of(mesh);  // the first input frames them all
    RenderResult one = render_mesh(mesh, o);
    r.drawn_faces += one.drawn_faces;
    r.covered_pixels += one.covered_pixels;
    panels.push_back(std::move(one.picture));
  }
  r.picture = panels.size() == 1 ? std::move(panels[0]) : side_by_side(panels, gap, o.background);
  write_picture(output, r.picture);
  r.seconds = watch.seconds();
  return r;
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
