// The shipped GLSL evaluator (shaders/) through Mesa's software OpenGL against the CPU
// evaluator: ≤ 1e-5 relative on positions (to the surface's size), derivatives (to their
// largest magnitude) and normals, on the whole R × R grid including the cuts and cone points.
#include <gtest/gtest.h>

#include <cmath>

#include "globe/gim/domain_grid.h"
#include "globe/smooth/glsl.h"
#include "globe/smooth/smooth_surface.h"
#include "smooth_test_util.h"

namespace globe {
namespace {

TEST(Glsl, SourcesAreTheShippedFiles) {
  EXPECT_NE(smooth_glsl_library().find("globe_control_point"), std::string_view::npos);
  EXPECT_NE(smooth_glsl_evaluate_fragment().find("out_normal"), std::string_view::npos);
  EXPECT_NE(smooth_glsl_surface_vertex().find("globe_evaluate(globe_uv)"), std::string_view::npos);
  EXPECT_EQ(smooth_glsl_program("void main() {}").rfind("#version 330 core\n", 0), 0u);
}

TEST(Glsl, ShaderMatchesCpuEvaluatorUnderMesa) {
  const int n = 32, R = 129;
  const SmoothSurface cpu = smooth_surface_as_float(
      fit_smooth_surface(n, test::bumpy_flat_octa_image(n, Vec3(3, -2, 1))).surface);
  const GlEvaluation gpu = evaluate_smooth_surface_gl(cpu, R);
  if (!gpu.available) GTEST_SKIP() << "no OpenGL stack: " << gpu.unavailable_reason;
  std::printf("renderer: %s, OpenGL %s\n", gpu.renderer.c_str(), gpu.version.c_str());
  ASSERT_EQ(gpu.points.size(), static_cast<std::size_t>(R) * R);
  double size = 0, dmax = 0;
  std::vector<SurfacePoint> ref(gpu.points.size());
  for (int j = 0; j < R; ++j)
    for (int i = 0; i < R; ++i) {
      ref[j * R + i] = cpu.evaluate(double(i) / (R - 1), double(j) / (R - 1));
      size = std::max(size, ref[j * R + i].position.norm());
      dmax = std::max({dmax, ref[j * R + i].du.norm(), ref[j * R + i].dv.norm()});
    }
  double ep = 0, ed = 0, en = 0;
  for (std::size_t s = 0; s < ref.size(); ++s) {
    ep = std::max(ep, (gpu.points[s].position - ref[s].position).norm() / size);
    ed = std::max({ed, (gpu.points[s].du - ref[s].du).norm() / dmax,
                   (gpu.points[s].dv - ref[s].dv).norm() / dmax});
    en = std::max(en, (gpu.points[s].normal - ref[s].normal).norm());
  }
  std::printf("max relative error: position %.2e, derivatives %.2e, normal %.2e\n", ep, ed, en);
  EXPECT_LT(ep, 1e-5);
  EXPECT_LT(ed, 1e-5);
  EXPECT_LT(en, 1e-5);
  // The four cone points got the second-derivative normal in both.
  for (const Vec2& c : SmoothSurface::cone_points()) {
    const std::size_t s =
        static_cast<std::size_t>(c.y() * (R - 1)) * R + static_cast<std::size_t>(c.x() * (R - 1));
    EXPECT_LT((gpu.points[s].normal - ref[s].normal).norm(), 1e-5);
    EXPECT_NEAR(gpu.points[s].normal.norm(), 1.0, 1e-6);
  }
}

}  // namespace
}  // namespace globe
