// The smooth flat-octa B-spline surface on a procedural geometry image: the evaluator against a
// brute-force sum of B-spline basis functions and finite differences, the two fits' defining
// properties, continuity across the cuts and at the four cone points, watertight tessellations,
// and the one-line errors.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "globe/core/error.h"
#include "globe/gim/domain_grid.h"
#include "globe/gim/geometry_image.h"
#include "globe/mesh/analysis.h"
#include "globe/smooth/smooth_surface.h"
#include "globe/smooth/tessellate.h"
#include "smooth_test_util.h"

namespace globe {
namespace {

// The centred cubic B-spline.
double bspline(double t) {
  t = std::abs(t);
  if (t >= 2) return 0;
  if (t >= 1) return (2 - t) * (2 - t) * (2 - t) / 6;
  return (4 - 6 * t * t + 3 * t * t * t) / 6;
}

// S(u, v) summed over every lattice point within reach, through extended_index (independent of the
// evaluator's padded lattice and segment weights).
Vec3 brute_force(const SmoothSurface& s, double u, double v) {
  const int N = 2 * s.n();
  const double x = u * N, y = v * N;
  Vec3 p = Vec3::Zero();
  for (int l = static_cast<int>(std::floor(y)) - 2; l <= static_cast<int>(std::floor(y)) + 2; ++l)
    for (int k = static_cast<int>(std::floor(x)) - 2; k <= static_cast<int>(std::floor(x)) + 2; ++k)
      p += bspline(x - k) * bspline(y - l) *
           s.control_points()[extended_index(DomainType::FlatOctahedron, s.n(), 0, k, l)];
  return p;
}

double rel(const Vec3& a, const Vec3& b, double scale) {
  return (a - b).norm() / scale;
}

class SmoothSurfaceTest : public ::testing::Test {
 protected:
  static constexpr int kN = 16;
  void SetUp() override {
    image = test::bumpy_flat_octa_image(kN);
    fit = fit_smooth_surface(kN, image);
  }
  std::vector<Vec3> image;
  SmoothFitResult fit;
};

TEST_F(SmoothSurfaceTest, EvaluatorMatchesBruteForceSumAndFiniteDifferences) {
  const SmoothSurface& s = fit.surface;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    const double u = U(rng), v = U(rng);
    const SurfacePoint p = s.evaluate(u, v);
    EXPECT_LT(rel(p.position, brute_force(s, u, v), 1.0), 1e-13);
    const double h = 1e-6;
    if (u < h || u > 1 - h || v < h || v > 1 - h) continue;
    const Vec3 fu = (s.evaluate(u + h, v).position - s.evaluate(u - h, v).position) / (2 * h);
    const Vec3 fv = (s.evaluate(u, v + h).position - s.evaluate(u, v - h).position) / (2 * h);
    EXPECT_LT(rel(p.du, fu, p.du.norm() + 1), 1e-6);
    EXPECT_LT(rel(p.dv, fv, p.dv.norm() + 1), 1e-6);
    const SurfaceSecondDerivatives d = s.second_derivatives(u, v);
    const Vec3 fuu = (s.evaluate(u + h, v).du - s.evaluate(u - h, v).du) / (2 * h);
    const Vec3 fuv = (s.evaluate(u, v + h).du - s.evaluate(u, v - h).du) / (2 * h);
    const Vec3 fvv = (s.evaluate(u, v + h).dv - s.evaluate(u, v - h).dv) / (2 * h);
    EXPECT_LT(rel(d.duu, fuu, d.duu.norm() + 100), 1e-5);
    EXPECT_LT(rel(d.duv, fuv, d.duv.norm() + 100), 1e-5);
    EXPECT_LT(rel(d.dvv, fvv, d.dvv.norm() + 100), 1e-5);
    EXPECT_NEAR(p.normal.norm(), 1.0, 1e-12);
    EXPECT_NEAR(p.normal.dot(p.du.cross(p.dv).normalized()), 1.0, 1e-12);
  }
}

TEST_F(SmoothSurfaceTest, InterpolationPassesThroughEverySample) {
  EXPECT_TRUE(fit.converged);
  EXPECT_LT(fit.iterations, 60);  // condition number ≤ 9
  const int W = 2 * kN + 1;
  double worst = 0;
  for (int j = 0; j < W; ++j)
    for (int i = 0; i < W; ++i)
      worst =
          std::max(worst, (fit.surface.evaluate(double(i) / (W - 1), double(j) / (W - 1)).position -
                           image[j * W + i])
                              .norm());
  EXPECT_LT(worst, 1e-11);
  EXPECT_LT(fit.max_sample_error, 1e-11);
  // ... and it is not the "samples as control points" surface, which shrinks (the samples are
  // its control points, the surface lies inside them).
  SmoothSurface naive = SmoothSurface::from_control_points(kN, image);
  EXPECT_GT((naive.evaluate(0.5, 0.5).position - image[kN * W + kN]).norm(), 1e-3);
}

TEST_F(SmoothSurfaceTest, LeastSquaresIsAMinimumOfTheWeightedSampleError) {
  const SmoothFitResult l = fit_smooth_surface(kN, image, {.fit = SmoothFit::LeastSquares});
  ASSERT_TRUE(l.converged);
  ASSERT_EQ(l.surface.n(), kN / 2);
  const int W = 2 * kN + 1;
  const DomainGrid g = make_domain_grid(DomainType::FlatOctahedron, kN);
  // J(C) = Σ over distinct samples of w·|S(sample) − sample|², w = ½ at the cone points.
  auto J = [&](const SmoothSurface& s) {
    std::vector<char> seen(g.n_unique(), 0);
    double sum = 0;
    for (int j = 0; j < W; ++j)
      for (int i = 0; i < W; ++i) {
        const Index id = g.unique_id[j * W + i];
        if (seen[id]) continue;
        seen[id] = 1;
        const bool cone = (i == 0 || i == W - 1) ? j == kN : (j == 0 || j == W - 1) && i == kN;
        sum += (cone ? 0.5 : 1.0) *
               (s.evaluate(double(i) / (W - 1), double(j) / (W - 1)).position - image[j * W + i])
                   .squaredNorm();
      }
    return sum;
  };
  const double J0 = J(l.surface);
  EXPECT_GT(J0, 0.0);
  std::mt19937 rng(3);
  const int Wc = l.surface.size();
  for (int trial = 0; trial < 10; ++trial) {
    // Move one distinct control point (and its duplicates, so the grid stays a flat-octa grid).
    const DomainGrid gc = make_domain_grid(DomainType::FlatOctahedron, l.surface.n());
    const Index id = gc.unique_id[std::uniform_int_distribution<int>(0, Wc * Wc - 1)(rng)];
    for (const double eps : {1e-4, -1e-4}) {
      std::vector<Vec3> c = l.surface.control_points();
      for (std::size_t k = 0; k < c.size(); ++k)
        if (gc.unique_id[k] == id) c[k] += Vec3(eps, -eps, 0.5 * eps);
      EXPECT_GT(J(SmoothSurface::from_control_points(l.surface.n(), c)), J0);
    }
  }
}

// Across every cut edge: S(0, v) = S(0, 1 − v), S_u and S_v flip sign, second derivatives agree,
// normals agree (left side; the other three sides alike).
TEST_F(SmoothSurfaceTest, CutsAreC2AwayFromTheFourPoints) {
  const SmoothSurface& s = fit.surface;
  struct Side {
    Vec2 (*at)(double);
    Vec2 (*partner)(double);
  };
  const Side sides[] = {
      {[](double t) { return Vec2(0, t); }, [](double t) { return Vec2(0, 1 - t); }},
      {[](double t) { return Vec2(1, t); }, [](double t) { return Vec2(1, 1 - t); }},
      {[](double t) { return Vec2(t, 0); }, [](double t) { return Vec2(1 - t, 0); }},
      {[](double t) { return Vec2(t, 1); }, [](double t) { return Vec2(1 - t, 1); }},
  };
  for (const Side& side : sides)
    for (double t = 0.013; t < 0.49; t += 0.0171) {
      const Vec2 a = side.at(t), b = side.partner(t);
      const SurfacePoint p = s.evaluate(a.x(), a.y()), q = s.evaluate(b.x(), b.y());
      const SurfaceSecondDerivatives dp = s.second_derivatives(a.x(), a.y()),
                                     dq = s.second_derivatives(b.x(), b.y());
      EXPECT_LT(rel(p.position, q.position, p.position.norm()), 1e-9);
      EXPECT_LT(rel(p.du, -q.du, p.du.norm()), 1e-9);
      EXPECT_LT(rel(p.dv, -q.dv, p.dv.norm()), 1e-9);
      EXPECT_LT(rel(dp.duu, dq.duu, dp.duu.norm()), 1e-9);
      EXPECT_LT(rel(dp.duv, dq.duv, dp.duv.norm()), 1e-9);
      EXPECT_LT(rel(dp.dvv, dq.dvv, dp.dvv.norm()), 1e-9);
      EXPECT_LT((p.normal - q.normal).norm(), 1e-9);
    }
}

// The four cone points (side midpoints): S_u = S_v = 0 and the normal is the mean of the normals
// around them; the four corners are one regular point whose derivatives agree under the
// rotations.
TEST_F(SmoothSurfaceTest, FourConePointsAndTheCornerHaveAgreeingDerivativesAndNormals) {
  const SmoothSurface& s = fit.surface;
  for (const Vec2& c : SmoothSurface::cone_points()) {
    const SurfacePoint p = s.evaluate(c.x(), c.y());
    EXPECT_LT(p.du.norm(), 1e-12);
    EXPECT_LT(p.dv.norm(), 1e-12);
    EXPECT_NEAR(p.normal.norm(), 1.0, 1e-12);
    // Mean of S_u × S_v on the half circle of radius r inside the square.
    const double r = 1e-4;
    const Vec2 inward = c.x() == 0   ? Vec2(1, 0)
                        : c.x() == 1 ? Vec2(-1, 0)
                        : c.y() == 0 ? Vec2(0, 1)
                                     : Vec2(0, -1);
    const Vec2 along(-inward.y(), inward.x());
    Vec3 mean = Vec3::Zero();
    for (int k = 0; k < 64; ++k) {  // midpoint rule: exact for the quadratic form's cos², sin²
      const double th = kPi * (k + 0.5) / 64;
      const Vec2 uv = c + r * (std::sin(th) * inward + std::cos(th) * along);
      const SurfacePoint q = s.evaluate(uv.x(), uv.y());
      mean += q.du.cross(q.dv);
    }
    EXPECT_GT(mean.normalized().dot(p.normal), 1.0 - 1e-6);
    // positions from both sides of the cut converge to the point
    const Vec2 e = 1e-7 * along;
    EXPECT_LT((s.evaluate((c + e).x(), (c + e).y()).position -
               s.evaluate((c - e).x(), (c - e).y()).position)
                  .norm(),
              1e-9);
  }
  const SurfacePoint c00 = s.evaluate(0, 0), c10 = s.evaluate(1, 0), c01 = s.evaluate(0, 1),
                     c11 = s.evaluate(1, 1);
  for (const SurfacePoint* q : {&c10, &c01, &c11})
    EXPECT_LT(rel(q->position, c00.position, c00.position.norm()), 1e-12);
  // S(u, v) = S(−u, 1 − v) = S(1 − u, −v) = S(1 + u, 1 + v).
  EXPECT_LT(rel(c01.du, -c00.du, c00.du.norm()), 1e-9);
  EXPECT_LT(rel(c01.dv, -c00.dv, c00.dv.norm()), 1e-9);
  EXPECT_LT(rel(c10.du, -c00.du, c00.du.norm()), 1e-9);
  EXPECT_LT(rel(c10.dv, -c00.dv, c00.dv.norm()), 1e-9);
  EXPECT_LT(rel(c11.du, c00.du, c00.du.norm()), 1e-9);
  EXPECT_LT(rel(c11.dv, c00.dv, c00.dv.norm()), 1e-9);
  EXPECT_LT((c11.normal - c00.normal).norm(), 1e-9);
  EXPECT_LT((c01.normal - c00.normal).norm(), 1e-9);
}

TEST_F(SmoothSurfaceTest, TessellationsAreClosedGenus0WithOutwardAnalyticNormals) {
  for (const int R : {3, 4, 5, 16, 17, 64, 257}) {
    const SmoothTessellation t = tessellate_smooth_surface(fit.surface, R);
    const MeshInfo info = analyze_mesh(t.mesh);
    EXPECT_TRUE(info.is_closed_genus0()) << "R = " << R;
    EXPECT_TRUE(info.consistently_oriented) << "R = " << R;
    EXPECT_GT(info.signed_volume, 0.0) << "R = " << R;
    const int M = R - 1;
    // V = M² + 2 for odd R (the flat-octa grid at n = M / 2); even R has no side midpoints: M².
    EXPECT_EQ(t.mesh.n_vertices(), R % 2 ? M * M + 2 : M * M) << "R = " << R;
    if (R < 16) continue;
    // Analytic normals agree with the mesh's face normals around each vertex.
    std::vector<Vec3> area_normal(t.mesh.n_vertices(), Vec3::Zero());
    for (const Face& f : t.mesh.faces) {
      const Vec3 c = (t.mesh.positions[f[1]] - t.mesh.positions[f[0]])
                         .cross(t.mesh.positions[f[2]] - t.mesh.positions[f[0]]);
      for (Index v : f) area_normal[v] += c;
    }
    double worst = 1;
    for (Index v = 0; v < t.mesh.n_vertices(); ++v)
      worst = std::min(worst, area_normal[v].normalized().dot(t.mesh.normals[v]));
    EXPECT_GT(worst, R == 16 ? 0.9 : 0.99) << "R = " << R;
  }
}

TEST(SmoothSurfaceErrors, OneLineMessages) {
  const std::vector<Vec3> image = test::bumpy_flat_octa_image(4);
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message([&] { fit_smooth_surface(5, image); }).find("flat-octa image at n = 5 has"),
            std::string::npos);
  std::vector<Vec3> torn = image;
  torn[0] += Vec3(0.1, 0, 0);  // a corner: one point with three others
  EXPECT_NE(message([&] { fit_smooth_surface(4, torn); }).find("not a flat-octa geometry image"),
            std::string::npos);
  const std::vector<Vec3> odd = test::bumpy_flat_octa_image(3);
  EXPECT_NE(message([&] {
              fit_smooth_surface(3, odd, {.fit = SmoothFit::LeastSquares});
            }).find("must be even"),
            std::string::npos);
  const SmoothSurface s = fit_smooth_surface(4, image).surface;
  EXPECT_NE(message([&] { tessellate_smooth_surface(s, 2); }).find("at least 3 x 3"),
            std::string::npos);
  EXPECT_NE(message([&] { tessellate_smooth_surface(s, 100000); }).find("the limit is 4097"),
            std::string::npos);
  EXPECT_NE(message([&] { parse_smooth_fit("cubic"); }).find("'interpolate' or 'least-squares'"),
            std::string::npos);
  for (const std::string& m : {message([&] { tessellate_smooth_surface(s, 100000); })})
    EXPECT_EQ(m.find('\n'), std::string::npos);
}

}  // namespace
}  // namespace globe
