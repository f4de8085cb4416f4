// Example: parametrize a closed genus-0 mesh onto the unit sphere (paper §3) and write the
// spherical mesh. Usage: example_param_sphere MESH [OUT.obj] [EFFORT]
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "globe/mesh/io.h"
#include "globe/sphere/parametrize.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s MESH [OUT.obj] [EFFORT]\n", argv[0]);
    return 2;
  }
  try {
    const globe::Mesh mesh = globe::read_mesh(argv[1]);
    globe::SphereParamOptions options;
    if (argc > 3) options.effort = std::atoi(argv[3]);
    const globe::SphereParamResult r = globe::parametrize_sphere(mesh, options);
    std::printf(
        "%s: %d vertices, efficiency %.4f, rms %.4f, flipped %d, min area %.3g, "
        "area/4pi-1 %.2g, pm %.2f s, param %.2f s, visits %lld\n",
        mesh.name.c_str(), mesh.n_vertices(), r.stretch_efficiency, r.rms_stretch,
        r.flipped_triangles, r.min_spherical_area, r.spherical_area / globe::kFourPi - 1.0,
        r.seconds_pm, r.seconds_param, static_cast<long long>(r.vertex_visits));
    if (argc > 2) {
      globe::Mesh sphere = mesh;
      sphere.positions = r.sphere_points;
      sphere.normals.clear();
      globe::write_mesh(sphere, argv[2]);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
