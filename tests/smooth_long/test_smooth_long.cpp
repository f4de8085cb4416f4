// Long smooth-surface tests (CTest label `long`): the R = 1025 tessellation of a shared model.
#include <gtest/gtest.h>

#include <map>

#include "globe/mesh/analysis.h"
#include "globe/mesh/io.h"
#include "globe/remesh/remesh.h"
#include "globe/smooth/smooth.h"
#include "globe/sphere/parametrize.h"
#include "support/fixtures.h"

namespace globe {
namespace {

// The flat-octa geometry image of a shared model at n (effort-0 parametrization), cached.
const std::vector<Vec3>& model_image(const std::string& name, int n) {
  static std::map<std::pair<std::string, int>, std::vector<Vec3>> cache;
  auto& img = cache[{name, n}];
  if (img.empty()) {
    const Mesh mesh = read_mesh(test::shared_models_dir() / (name + ".obj"));
    const auto param = parametrize_sphere(mesh, {.effort = 0});
    RemeshOptions ro;
    ro.domain = DomainType::FlatOctahedron;
    ro.n = n;
    ro.metrics = false;
    ro.stretch_sm = false;
    img = remesh_geometry_image(mesh, param.sphere_points, ro).samples.positions;
  }
  return img;
}

// Long (label `long`): R = 1025 is a closed genus-0 manifold too.
TEST(SmoothLong, TessellationAt1025IsClosedGenus0) {
  GLOBE_REQUIRE_SHARED_MODELS();
  const SmoothSurface s = fit_smooth_surface(32, model_image("spot", 32)).surface;
  const SmoothTessellation t = tessellate_smooth_surface(s, 1025);
  EXPECT_EQ(t.mesh.n_vertices(), 1024 * 1024 + 2);
  EXPECT_TRUE(analyze_mesh(t.mesh).is_closed_genus0());
}

}  // namespace
}  // namespace globe
