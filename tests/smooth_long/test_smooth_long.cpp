// Long smooth-surface tests (CTest label `long`): the R = 1025 tessellation of a shared model.
#include <gtest/gtest.h>

#include <map>

#include "globe/mesh/analysis.h"
#include "globe/mesh/io.h"
#include "globe/remesh/remesh.h"
#include "globe/smooth/smooth.h"
#include "globe/sphere/parametrize.h"
#include "smooth/smooth_test_util.h"
#include "support/fixtures.h"

namespace globe {
namespace {

const std::vector<Vec3>& model_image(const std::string& name, int n) {
  return test::flat_octa_model_image(name, n);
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
