// Renders a spherical parametrization to PNG (the pictures of docs/sphere.md) with the library's
// renderer (render/render.h):
//   PREFIX-model.png  the model with a latitude/longitude checkerboard in sphere coordinates
//   PREFIX-sphere.png the mesh's edges drawn on the sphere
// (render/figures.h sphere_figure draws both side by side; `globe remesh` writes it as
// sphere.png.) Usage: example_render_sphere_param MESH PREFIX [EFFORT] [SIZE]
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "globe/mesh/io.h"
#include "globe/render/render.h"
#include "globe/sphere/parametrize.h"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s MESH PREFIX [EFFORT] [SIZE]\n", argv[0]);
    return 2;
  }
  try {
    const globe::Mesh mesh = globe::read_mesh(argv[1]);
    globe::SphereParamOptions options;
    if (argc > 3) options.effort = std::atoi(argv[3]);
    const int size = argc > 4 ? std::atoi(argv[4]) : 640;
    const globe::SphereParamResult r = globe::parametrize_sphere(mesh, options);
    std::printf("%s: efficiency %.4f, %d flipped\n", mesh.name.c_str(), r.stretch_efficiency,
                r.flipped_triangles);

    globe::RenderOptions model;
    model.width = model.height = size;
    model.surface_color = globe::sphere_checkerboard(r.sphere_points, mesh.faces);
    globe::write_picture(std::string(argv[2]) + "-model.png",
                         globe::render_mesh(mesh, model).picture);

    globe::Mesh sphere;
    sphere.positions = r.sphere_points;
    sphere.normals = r.sphere_points;
    sphere.faces = mesh.faces;
    globe::RenderOptions edges;
    edges.width = edges.height = size;
    edges.wireframe = true;
    edges.color = globe::Vec3f(0.55f, 0.7f, 0.9f);
    edges.cull_back_faces = true;
    globe::write_picture(std::string(argv[2]) + "-sphere.png",
                         globe::render_mesh(sphere, edges).picture);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
