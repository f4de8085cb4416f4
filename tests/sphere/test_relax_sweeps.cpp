// The one-vertex relaxation in parallel sweeps (relax_sweeps, src/sphere/detail/relax.h) and the
// large-mesh path of parametrize_sphere that uses it (levels above newton_max_vertices, with
// exact insertion batches): the map must not depend on the thread count, stay an embedding,
// lower the energy, and reach what the one-vertex-at-a-time priority queue reaches.
#include <gtest/gtest.h>

#include <vector>

#include "../../src/sphere/detail/relax.h"
#include "bent_ellipsoid.h"
#include "globe/core/spherical.h"
#include "globe/sphere/parametrize.h"
#include "globe/sphere/stretch.h"

namespace globe {
namespace {

Mesh mild_ellipsoid() {
  Mesh m = shapes::icosphere(5);
  for (Vec3& p : m.positions) p = Vec3(1.3 * p.x(), p.y() + 0.1 * p.x() * p.x(), 0.9 * p.z());
  return m;
}

// A 10,242-vertex ellipsoid, mildly bent, mapped to the sphere by central projection (an
// embedding near the stretch minimum, as after insertion), with its per-vertex face lists.
struct Problem {
  Mesh mesh = mild_ellipsoid();
  std::vector<std::vector<Index>> vf;
  std::vector<Vec3> sphere;
  std::vector<double> weight;

  Problem() {
    vf.resize(mesh.positions.size());
    for (Index f = 0; f < mesh.n_faces(); ++f)
      for (Index v : mesh.faces[f]) vf[v].push_back(f);
    for (const Vec3& p : mesh.positions) sphere.push_back(p.normalized());
    weight.assign(mesh.faces.size(), 1.0);
  }
  detail::RelaxProblem relax_problem() {
    detail::RelaxProblem pr;
    pr.faces = &mesh.faces;
    pr.vertex_faces = [this](Index v) { return std::span<const Index>(vf[v]); };
    pr.positions = mesh.positions.data();
    pr.sphere = sphere.data();
    pr.face_weight = weight.data();
    pr.n_vertices = mesh.n_vertices();
    return pr;
  }
  double energy() const {
    double e = 0.0;
    for (const Face& t : mesh.faces)
      e += face_stretch(mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]],
                        sphere[t[0]], sphere[t[1]], sphere[t[2]])
               .energy;
    return e;
  }
  bool embedding() const {
    for (const Face& t : mesh.faces)
      if (!is_positive_spherical_triangle(sphere[t[0]], sphere[t[1]], sphere[t[2]])) return false;
    return true;
  }
};

detail::VertexRelaxer newton_relaxer() {
  return detail::VertexRelaxer({}, VertexOptimizer::Newton, 4, 1);
}

constexpr double kThreshold = 1e-4;
constexpr std::int64_t kVisitsPerVertex = 4;

TEST(RelaxSweeps, SameMapForOneAndTwoThreads) {
  std::vector<std::vector<Vec3>> maps;
  for (int threads : {1, 2}) {
    Problem p;
    detail::VertexRelaxer rx = newton_relaxer();
    const detail::RelaxStats s = detail::relax_sweeps(
        p.relax_problem(), rx, kThreshold, kVisitsPerVertex * p.mesh.n_vertices(), threads);
    EXPECT_GT(s.moves, p.mesh.n_vertices() / 2);
    maps.push_back(p.sphere);
  }
  for (std::size_t k = 1; k < maps.size(); ++k)
    for (std::size_t v = 0; v < maps[0].size(); ++v) ASSERT_EQ(maps[0][v], maps[k][v]) << k << v;
}

TEST(RelaxSweeps, KeepsTheEmbeddingAndMatchesTheQueue) {
  Problem sweeps, queue;
  const double e0 = sweeps.energy();
  ASSERT_TRUE(sweeps.embedding());
  const std::int64_t cap = kVisitsPerVertex * sweeps.mesh.n_vertices();
  detail::VertexRelaxer a = newton_relaxer(), b = newton_relaxer();
  const detail::RelaxStats ss = detail::relax_sweeps(sweeps.relax_problem(), a, kThreshold, cap, 2);
  const detail::RelaxStats qs =
      detail::relax_vertices(queue.relax_problem(), b, {}, kThreshold, cap);
  EXPECT_TRUE(sweeps.embedding());
  const double es = sweeps.energy(), eq = queue.energy();
  // Both stop at the visit cap here (the start is far from converged): the sweeps must get
  // most of the queue's decrease (measured: 92 %; sweeping all pending vertices: 68 %).
  EXPECT_LT(es, e0 - 0.85 * (e0 - eq));
  EXPECT_GT(es, eq - 0.5 * (e0 - eq));
  EXPECT_LE(ss.visits, cap);
  EXPECT_EQ(qs.visits, cap);
}

TEST(RelaxSweeps, StopsAtTheVisitCap) {
  Problem p;
  detail::VertexRelaxer rx = newton_relaxer();
  const std::int64_t cap = p.mesh.n_vertices() + 100;  // one sweep and a bit
  const detail::RelaxStats s = detail::relax_sweeps(p.relax_problem(), rx, 1e-12, cap, 2);
  EXPECT_EQ(s.visits, cap);
  EXPECT_FALSE(s.converged);
  EXPECT_TRUE(p.embedding());
}

// The large-mesh path of parametrize_sphere (exact insertion batches, then relax_sweeps in place
// of the Newton steps) on both cores and on one: the same map.
TEST(RelaxSweeps, ParametrizeAboveNewtonCapIsIndependentOfThreadCount) {
  const Mesh m = test::bent_ellipsoid(4);
  SphereParamOptions o{.effort = 0, .threads = 1};
  o.newton_max_vertices = 300;
  const SphereParamResult a = parametrize_sphere(m, o);
  o.threads = 2;
  const SphereParamResult b = parametrize_sphere(m, o);
  ASSERT_EQ(a.sphere_points.size(), b.sphere_points.size());
  for (std::size_t v = 0; v < a.sphere_points.size(); ++v)
    ASSERT_EQ(a.sphere_points[v], b.sphere_points[v]) << v;
  EXPECT_EQ(a.flipped_triangles, 0);
  EXPECT_GT(a.stretch_efficiency, 0.5);
}

}  // namespace
}  // namespace globe
