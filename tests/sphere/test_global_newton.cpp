// The all-vertex projected-Newton step (src/sphere/detail/global_newton.cpp): the variants
// (nested-dissection or AMD ordering, chord-space or 6×6 Hessian projection) all lower the
// energy of a radial map of an ellipsoid, keep it an embedding, and reach the same minimum.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "../../src/sphere/detail/global_newton.h"
#include "../../src/sphere/detail/newton_assembly.h"
#include "../../src/sphere/detail/tangent_basis.h"
#include "bent_ellipsoid.h"
#include "globe/mesh/shapes.h"
#include "globe/sphere/stretch.h"

namespace globe {
namespace {

struct NewtonRun {
  detail::GlobalNewtonStats stats;
  std::vector<Vec3> sphere;
};

NewtonRun run(const Mesh& m, const detail::GlobalNewtonOptions& o,
              detail::PreparedNewtonSystem* prepared = nullptr,
              const Index* prepared_vertex = nullptr, const Vec3& start_shift = Vec3::Zero()) {
  const double scale = std::sqrt(kFourPi / surface_area(m));
  std::vector<Vec3> pos(m.positions.size());
  NewtonRun r;
  for (std::size_t v = 0; v < pos.size(); ++v) {
    pos[v] = scale * m.positions[v];
    // start_shift ≠ 0: the radial map seen from an interior point (still an embedding).
    r.sphere.push_back((m.positions[v].normalized() + start_shift).normalized());
  }
  const std::vector<double> weight(m.faces.size(), 1.0);
  detail::GlobalNewtonProblem p;
  p.faces = &m.faces;
  p.n_faces = m.n_faces();
  p.n_vertices = m.n_vertices();
  p.positions = pos.data();
  p.sphere = r.sphere.data();
  p.face_weight = weight.data();
  p.prepared = prepared;
  p.prepared_vertex = prepared_vertex;
  StretchOptions s;
  s.max_piece_chord = 0.3;
  s.max_subdivision_levels = 3;
  r.stats = detail::global_newton(p, s, o);
  return r;
}

// One thread (reproducible step counts), at most `max_iterations` steps to `relative_tolerance`.
detail::GlobalNewtonOptions serial(int max_iterations, double relative_tolerance) {
  detail::GlobalNewtonOptions o;
  o.max_iterations = max_iterations;
  o.relative_tolerance = relative_tolerance;
  o.threads = 1;
  return o;
}

TEST(GlobalNewton, OrderingsAndProjectionsReachTheSameMinimum) {
  const Mesh m = test::bent_ellipsoid(4);  // 2562 vertices
  detail::GlobalNewtonOptions base;
  base.max_iterations = 30;
  base.relative_tolerance = 1e-7;
  base.threads = 2;
  base.nested_dissection_vertices = 1 << 30;  // AMD
  detail::GlobalNewtonOptions nd = base;
  nd.nested_dissection_vertices = 1;
  detail::GlobalNewtonOptions full = base;
  full.chord_space_projection = false;
  const NewtonRun a = run(m, base), b = run(m, nd), c = run(m, full);
  for (const NewtonRun* r : {&a, &b, &c}) {
    EXPECT_LT(r->stats.energy_after, 0.9 * r->stats.energy_before);
    EXPECT_GE(r->stats.factorizations, 2);
    double area = 0.0;
    for (const Face& f : m.faces) {
      const Vec3 &x = r->sphere[f[0]], &y = r->sphere[f[1]], &z = r->sphere[f[2]];
      ASSERT_TRUE(is_positive_spherical_triangle(x, y, z, 0.0));
      area += spherical_triangle_area(x, y, z);
    }
    EXPECT_NEAR(area, kFourPi, 1e-6 * kFourPi);
  }
  EXPECT_NEAR(a.stats.energy_after, b.stats.energy_after, 1e-6 * a.stats.energy_after);
  EXPECT_NEAR(a.stats.energy_after, c.stats.energy_after, 1e-5 * a.stats.energy_after);
}

// The projected Hessian converges only linearly, because each face's clamped indefinite part
// cancels only in the sum (docs/robustness.md); the exact end phase (exact_hessian_below: the
// unprojected assembled Hessian + 0.01‖g‖·I with the rotations pinned, central mixed
// differences) converges quadratically on a smooth problem and reaches at least as low an
// energy.
TEST(GlobalNewton, ExactEndPhaseConvergesInFewerSteps) {
  const Mesh m = test::bent_ellipsoid(3);  // 642 vertices
  detail::GlobalNewtonOptions projected = serial(200, 1e-13);
  detail::GlobalNewtonOptions exact = projected;
  exact.exact_hessian_below = 1e-2;
  const NewtonRun converged = run(m, projected);
  projected.max_iterations = exact.max_iterations = 8;
  const NewtonRun a = run(m, projected), b = run(m, exact);
  const double e_min = converged.stats.energy_after;
  std::printf(
      "projected: %d steps to %.15g, 8 steps %.3e above; exact: 8 steps (%d exact, %d failed) "
      "%.3e\n",
      converged.stats.iterations, e_min, a.stats.energy_after / e_min - 1.0, b.stats.exact_attempts,
      b.stats.exact_failures, b.stats.energy_after / e_min - 1.0);
  EXPECT_GT(b.stats.exact_attempts, b.stats.exact_failures);
  EXPECT_LT(b.stats.energy_after, e_min * (1.0 + 1e-11));
  EXPECT_GT(a.stats.energy_after, e_min * (1.0 + 1e-9));
}

// polish: once the projected steps meet a loose stop rule (1e-4 here), exact steps
// go on to a Newton decrement of 1e-14, i.e. to the minimum itself; without it the run stops
// where the rule leaves it, ~1e-6 above.
TEST(GlobalNewton, PolishGoesOnFromTheStopRuleToTheMinimum) {
  const Mesh m = test::bent_ellipsoid(3);
  const double e_min = run(m, serial(200, 1e-13)).stats.energy_after;
  detail::GlobalNewtonOptions loose = serial(200, 1e-4);
  detail::GlobalNewtonOptions polished = loose;
  polished.polish = true;
  const NewtonRun a = run(m, loose), b = run(m, polished);
  std::printf("stop rule: %d steps, %.3e above; polished: %d steps (%d exact), %.3e\n",
              a.stats.iterations, a.stats.energy_after / e_min - 1.0, b.stats.iterations,
              b.stats.exact_attempts, b.stats.energy_after / e_min - 1.0);
  EXPECT_GT(a.stats.energy_after, e_min * (1.0 + 1e-8));
  EXPECT_GT(b.stats.exact_attempts, 0);
  EXPECT_LT(b.stats.iterations, a.stats.iterations + 8);
  EXPECT_NEAR(b.stats.energy_after, e_min, 1e-12 * e_min);
  for (const Face& f : m.faces)
    ASSERT_TRUE(
        is_positive_spherical_triangle(b.sphere[f[0]], b.sphere[f[1]], b.sphere[f[2]], 0.0));
}

TEST(GlobalNewton, NestedDissectionIsThreadIndependent) {
  Mesh m = shapes::icosphere(4);
  for (Vec3& p : m.positions) p = Vec3(1.5 * p.x(), p.y(), p.z() + 0.2 * p.y() * p.y());
  detail::GlobalNewtonOptions o;
  o.max_iterations = 5;
  o.nested_dissection_vertices = 1;
  o.threads = 1;
  const NewtonRun a = run(m, o);
  o.threads = 2;
  const NewtonRun b = run(m, o);
  ASSERT_EQ(a.sphere.size(), b.sphere.size());
  for (std::size_t v = 0; v < a.sphere.size(); ++v) ASSERT_EQ(a.sphere[v], b.sphere[v]) << v;
}

// The final level of parametrize_sphere uses a system prepared on the input mesh while the
// progressive mesh (another vertex numbering) is built: with the vertices relabelled and the
// faces in the same order, the steps must be exactly those of the system set up in place.
TEST(GlobalNewton, PreparedSystemInAnotherNumberingGivesTheSameSteps) {
  Mesh m = shapes::icosphere(4);
  for (Vec3& p : m.positions) p = Vec3(1.5 * p.x(), p.y() + 0.2 * p.z() * p.z(), p.z());
  const Index nv = m.n_vertices();
  std::vector<Index> to_original(nv);  // relabelled vertex i is original vertex to_original[i]
  for (Index i = 0; i < nv; ++i) to_original[i] = (i * 5 + 3) % nv;  // nv = 2562, gcd(5, nv) = 1
  std::vector<Index> to_relabelled(nv);
  for (Index i = 0; i < nv; ++i) to_relabelled[to_original[i]] = i;
  Mesh r = m;
  for (Index i = 0; i < nv; ++i) r.positions[i] = m.positions[to_original[i]];
  for (Face& f : r.faces)
    for (Index& c : f) c = to_relabelled[c];
  detail::GlobalNewtonOptions o;
  o.max_iterations = 4;
  o.nested_dissection_vertices = 1;
  o.threads = 2;
  const NewtonRun a = run(m, o);
  detail::PreparedNewtonSystemPtr prepared = detail::prepare_newton_system(m.faces, nv, o);
  const NewtonRun b = run(r, o, prepared.get(), to_original.data());
  EXPECT_GE(b.stats.factorizations, 2);
  EXPECT_EQ(a.stats.iterations, b.stats.iterations);
  for (Index i = 0; i < nv; ++i) ASSERT_EQ(b.sphere[i], a.sphere[to_original[i]]) << i;
}

// The face Hessian from 10 evaluations along the triangle's shape directions (rotation
// invariance, newton_assembly.cpp) against the plain 28-evaluation differences in the six tangent
// coordinates: the same gradient and Hessian to the differences' accuracy on a well-shaped
// triangle, needles (apex angles of 5° and 1.2°, which the earlier canonical-triangle reduction
// could not take), a right angle, an angle of 115° and a large triangle.
TEST(GlobalNewton, ShapeDirectionHessianMatchesTheSixCoordinateOne) {
  const Vec3 p[3] = {Vec3(0.0, 0.0, 0.0), Vec3(0.31, 0.02, 0.0), Vec3(0.12, 0.27, 0.05)};
  auto needle = [](double apex_deg) {
    const double half = 0.2 * std::tan(0.5 * apex_deg * M_PI / 180.0);
    return std::array<Vec3, 3>{Vec3(1.0, -half, 0.0), Vec3(1.0, half, 0.0), Vec3(1.0, 0.0, 0.2)};
  };
  auto obtuse = [](double angle_deg) {  // the angle at the third corner
    const double height = 0.2 * std::tan(0.5 * (M_PI - angle_deg * M_PI / 180.0));
    return std::array<Vec3, 3>{Vec3(1.0, -0.2, 0.0), Vec3(1.0, 0.2, 0.0), Vec3(1.0, 0.0, height)};
  };
  const std::vector<std::array<Vec3, 3>> triangles = {
      {Vec3(1.0, 0.05, 0.0), Vec3(0.98, 0.25, 0.1), Vec3(0.9, 0.1, 0.3)},
      needle(5.0),
      needle(1.2),
      obtuse(90.0),
      obtuse(115.0),
      {Vec3(1.0, 0.0, 0.0), Vec3(0.2, 1.0, 0.1), Vec3(0.3, 0.2, 1.0)},
  };
  StretchOptions stretch;
  for (const auto& tri : triangles) {
    Vec3 s[3], u[3], w[3];
    for (int i = 0; i < 3; ++i) s[i] = tri[i].normalized();
    if (s[0].dot(s[1].cross(s[2])) < 0.0) std::swap(s[0], s[1]);
    for (int i = 0; i < 3; ++i) detail::tangent_basis(s[i], u[i], w[i]);
    detail::Vec6 g_shape, g_full;
    detail::Mat6 h_shape, h_full;
    ASSERT_TRUE(detail::face_derivatives(p, s, u, w, 1.0, stretch, nullptr,
                                         detail::FaceDerivativeMethod::ShapeDirections, g_shape,
                                         h_shape));
    ASSERT_TRUE(detail::face_derivatives(p, s, u, w, 1.0, stretch, nullptr,
                                         detail::FaceDerivativeMethod::SixCoordinates, g_full,
                                         h_full));
    EXPECT_LT((g_shape - g_full).norm(), 1e-6 * g_full.norm());
    EXPECT_LT((h_shape - h_full).norm(), 2e-3 * h_full.norm());
  }
}

}  // namespace
}  // namespace globe
