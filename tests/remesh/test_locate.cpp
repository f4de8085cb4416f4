#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "globe/core/error.h"
#include "globe/mesh/shapes.h"
#include "globe/sphere/locate.h"

namespace globe {
namespace {

std::vector<Vec3> unit_points(const Mesh& m) {
  std::vector<Vec3> s;
  for (const Vec3& p : m.positions) s.push_back(p.normalized());
  return s;
}

double brute_force_best(std::span<const Vec3> s, std::span<const Face> faces, const Vec3& p) {
  double best = -1e300;
  for (const Face& t : faces) {
    double m = 1e300;
    for (int k = 0; k < 3; ++k) {
      const Vec3 n = s[t[k]].cross(s[t[(k + 1) % 3]]);
      m = std::min(m, n.dot(p) / n.norm());
    }
    best = std::max(best, m);
  }
  return best;
}

// Queries: random directions plus every vertex, edge midpoint and the cube-map seams.
std::vector<Vec3> queries(const std::vector<Vec3>& s, const std::vector<Face>& faces) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g;
  std::vector<Vec3> q;
  for (int i = 0; i < 3000; ++i) q.push_back(Vec3(g(rng), g(rng), g(rng)).normalized());
  for (const Vec3& p : s) q.push_back(p);
  for (const Face& t : faces)
    for (int k = 0; k < 3; ++k) q.push_back((s[t[k]] + s[t[(k + 1) % 3]]).normalized());
  for (int i = -4; i <= 4; ++i) {
    const double x = i / 4.0;
    q.push_back(Vec3(1, 1, x).normalized());
    q.push_back(Vec3(-1, x, 1).normalized());
    q.push_back(Vec3(x, -1, -1).normalized());
  }
  return q;
}

void check_locator(const Mesh& m, int resolution = 0) {
  const std::vector<Vec3> s = unit_points(m);
  SphereLocator loc(s, m.faces, {.resolution = resolution});
  for (const Vec3& p : queries(s, m.faces)) {
    const SphereLocation l = loc.locate(p);
    ASSERT_GE(l.face, 0);
    EXPECT_GE(l.inside_margin, -1e-12) << m.name << " p=" << p.transpose();
    if (m.n_faces() <= 2000) {
      EXPECT_GE(l.inside_margin, brute_force_best(s, m.faces, p) - 1e-12);
    }
    const Face& t = m.faces[l.face];
    double sum = 0;
    Vec3 x = Vec3::Zero();
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(l.bary[k], 0.0);
      sum += l.bary[k];
      x += l.bary[k] * s[t[k]];
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);
    // Gnomonic: the barycentric combination of the corners projects back to the query.
    EXPECT_LT((x.normalized() - p).norm(), 1e-9) << m.name;
  }
}

TEST(SphereLocator, FindsTheContainingTriangleOnPlatonicSolids) {
  check_locator(shapes::tetrahedron());
  check_locator(shapes::octahedron());
  check_locator(shapes::cube());
  check_locator(shapes::icosahedron());
}

TEST(SphereLocator, FindsTheContainingTriangleOnFineAndHighValenceMeshes) {
  check_locator(shapes::icosphere(4));
  check_locator(shapes::uv_sphere(20, 40));
  check_locator(shapes::icosphere(3), 64);  // many cells per triangle
  check_locator(shapes::icosphere(3), 1);   // one cell per cube face
}

TEST(SphereLocator, BucketsStayLocalOnFineMeshes) {
  const Mesh m = shapes::icosphere(5);
  const std::vector<Vec3> s = unit_points(m);
  SphereLocator loc(s, m.faces);
  EXPECT_LT(loc.mean_cell_occupancy(), 8.0);
  EXPECT_GT(loc.resolution(), 20);
}

TEST(SphereLocator, VertexQueriesReturnThatVertexWithWeightOne) {
  const Mesh m = shapes::icosphere(2);
  const std::vector<Vec3> s = unit_points(m);
  SphereLocator loc(s, m.faces);
  for (Index v = 0; v < m.n_vertices(); ++v) {
    const SphereLocation l = loc.locate(s[v]);
    const Face& t = m.faces[l.face];
    double w = 0;
    for (int k = 0; k < 3; ++k)
      if (t[k] == v) w = l.bary[k];
    EXPECT_NEAR(w, 1.0, 1e-9) << "vertex " << v;
  }
}

TEST(SphereLocator, RejectsInvalidTriangulations) {
  std::vector<Vec3> s{Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
  std::vector<Face> none;
  EXPECT_THROW(SphereLocator(s, none), Error);
  std::vector<Face> bad{{0, 1, 3}};
  EXPECT_THROW(SphereLocator(s, bad), Error);
}

}  // namespace
}  // namespace globe
