// The smooth surface on five shared models (effort-0 parametrizations, flat-octa n = 32): across
// every cut edge positions, first and second derivatives agree to 1e-9 relative; at the four
// cone points and the corner positions and first derivatives agree and normals are defined;
// tessellations at R = 17 and 257 are closed genus-0 manifolds (1025: tests/smooth_long).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "globe/mesh/analysis.h"
#include "globe/mesh/io.h"
#include "globe/remesh/remesh.h"
#include "globe/smooth/smooth.h"
#include "globe/sphere/parametrize.h"
#include "smooth/smooth_test_util.h"
#include "support/fixtures.h"

namespace globe {
namespace {

const char* const kModels[] = {"spot", "cow", "bunny-7k", "dinosaur-4k", "fandisk"};

const std::vector<Vec3>& model_image(const std::string& name, int n) {
  return test::flat_octa_model_image(name, n);
}

double rel(const Vec3& a, const Vec3& b, double scale) {
  return (a - b).norm() / scale;
}

class SmoothModels : public ::testing::TestWithParam<const char*> {};

TEST_P(SmoothModels, CutsAreC2AndTheFourPointsC1) {
  GLOBE_REQUIRE_SHARED_MODELS();
  const int n = 32;
  const SmoothFitResult fit = fit_smooth_surface(n, model_image(GetParam(), n));
  ASSERT_TRUE(fit.converged);
  const SmoothSurface& s = fit.surface;
  // Scales of the quantities compared (relative agreement, not absolute).
  double size = 0, d1 = 0, d2 = 0;
  for (double u = 0; u <= 1; u += 1.0 / 64)
    for (double v = 0; v <= 1; v += 1.0 / 64) {
      const SurfacePoint p = s.evaluate(u, v);
      const SurfaceSecondDerivatives d = s.second_derivatives(u, v);
      size = std::max(size, p.position.norm());
      d1 = std::max({d1, p.du.norm(), p.dv.norm()});
      d2 = std::max({d2, d.duu.norm(), d.duv.norm(), d.dvv.norm()});
    }
  double worst[3] = {0, 0, 0};
  int checked = 0;
  // Each side (s, t) ≡ (s, 1 − t); sample every side away from its midpoint and the corners,
  // including points on the lattice and between.
  for (int side = 0; side < 4; ++side)
    for (double t = 0.004; t < 0.496; t += 0.0037) {
      auto at = [&](double w) {
        return side == 0   ? Vec2(0, w)
               : side == 1 ? Vec2(1, w)
               : side == 2 ? Vec2(w, 0)
                           : Vec2(w, 1);
      };
      const Vec2 a = at(t), b = at(1 - t);
      const SurfacePoint p = s.evaluate(a.x(), a.y()), q = s.evaluate(b.x(), b.y());
      const SurfaceSecondDerivatives dp = s.second_derivatives(a.x(), a.y()),
                                     dq = s.second_derivatives(b.x(), b.y());
      worst[0] = std::max(worst[0], rel(p.position, q.position, size));
      worst[1] = std::max({worst[1], rel(p.du, -q.du, d1), rel(p.dv, -q.dv, d1)});
      worst[2] = std::max(
          {worst[2], rel(dp.duu, dq.duu, d2), rel(dp.duv, dq.duv, d2), rel(dp.dvv, dq.dvv, d2)});
      ++checked;
    }
  EXPECT_GT(checked, 500);
  EXPECT_LT(worst[0], 1e-9) << "positions";
  EXPECT_LT(worst[1], 1e-9) << "first derivatives";
  EXPECT_LT(worst[2], 1e-9) << "second derivatives";
  // The four cone points: both one-sided limits of the position and of the (vanishing) first
  // derivatives agree; the normal is the direction of the mean of S_u × S_v on a small circle
  // around the point (within 0.1°). (The unit normals on that circle can spread widely: the
  // second derivatives at a cone point are not coplanar in general — docs/smooth.md.)
  for (const Vec2& c : SmoothSurface::cone_points()) {
    const SurfacePoint p = s.evaluate(c.x(), c.y());
    const Vec2 along = c.x() == 0 || c.x() == 1 ? Vec2(0, 1) : Vec2(1, 0);
    const Vec2 lo = c - 1e-9 * along, hi = c + 1e-9 * along;
    const SurfacePoint pl = s.evaluate(lo.x(), lo.y()), ph = s.evaluate(hi.x(), hi.y());
    EXPECT_LT(rel(pl.position, ph.position, size), 1e-9);
    EXPECT_LT(rel(pl.du, -ph.du, d1), 1e-7);
    EXPECT_LT(rel(pl.dv, -ph.dv, d1), 1e-7);
    EXPECT_LT(p.du.norm() / d1, 1e-12);
    EXPECT_LT(p.dv.norm() / d1, 1e-12);
    EXPECT_NEAR(p.normal.norm(), 1.0, 1e-12);
    Vec3 mean = Vec3::Zero();
    const Vec2 inward = c.x() == 0   ? Vec2(1, 0)
                        : c.x() == 1 ? Vec2(-1, 0)
                        : c.y() == 0 ? Vec2(0, 1)
                                     : Vec2(0, -1);
    for (int k = 0; k < 32; ++k) {  // midpoint rule: exact for the quadratic form's cos², sin²
      const double th = kPi * (k + 0.5) / 32;
      const Vec2 uv = c + 1e-5 * (std::sin(th) * inward + std::cos(th) * along);
      const SurfacePoint q = s.evaluate(uv.x(), uv.y());
      mean += q.du.cross(q.dv);
    }
    EXPECT_GT(mean.normalized().dot(p.normal), std::cos(0.1 * kPi / 180)) << GetParam();
  }
  const SurfacePoint c00 = s.evaluate(0, 0), c01 = s.evaluate(0, 1), c10 = s.evaluate(1, 0),
                     c11 = s.evaluate(1, 1);
  EXPECT_LT(rel(c01.position, c00.position, size), 1e-12);
  EXPECT_LT(rel(c10.position, c00.position, size), 1e-12);
  EXPECT_LT(rel(c11.position, c00.position, size), 1e-12);
  EXPECT_LT(rel(c01.du, -c00.du, d1), 1e-9);
  EXPECT_LT(rel(c10.dv, -c00.dv, d1), 1e-9);
  EXPECT_LT(rel(c11.du, c00.du, d1), 1e-9);
}

TEST_P(SmoothModels, TessellationsAt17And257AreClosedGenus0) {
  GLOBE_REQUIRE_SHARED_MODELS();
  const SmoothSurface s = fit_smooth_surface(32, model_image(GetParam(), 32)).surface;
  for (const int R : {17, 257}) {
    const SmoothTessellation t = tessellate_smooth_surface(s, R);
    const MeshInfo info = analyze_mesh(t.mesh);
    EXPECT_TRUE(info.is_closed_genus0()) << GetParam() << " R = " << R;
    EXPECT_GT(info.signed_volume, 0.0) << GetParam() << " R = " << R;
  }
}

INSTANTIATE_TEST_SUITE_P(Models, SmoothModels, ::testing::ValuesIn(kModels), [](const auto& info) {
  std::string s = info.param;
  for (char& c : s)
    if (c == '-') c = '_';
  return s;
});

}  // namespace
}  // namespace globe
