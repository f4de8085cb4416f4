#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "globe/core/error.h"
#include "globe/mesh/shapes.h"
#include "globe/metrics/compare.h"
#include "globe/metrics/triangle_bvh.h"

namespace globe {
namespace {

// Independent reference: the plane projection when it falls inside the triangle, else the
// nearest of the three edges.
double segment_d2(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 e = b - a;
  const double t = std::clamp((p - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * e)).squaredNorm();
}

double reference_d2(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a);
  const Vec3 q = p - n * ((p - a).dot(n) / n.squaredNorm());
  const double wa = (b - q).cross(c - q).dot(n), wb = (c - q).cross(a - q).dot(n),
               wc = (a - q).cross(b - q).dot(n);
  if (wa >= 0 && wb >= 0 && wc >= 0) return (p - q).squaredNorm();
  return std::min({segment_d2(p, a, b), segment_d2(p, b, c), segment_d2(p, c, a)});
}

double brute_force_d2(const Mesh& m, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Face& f : m.faces)
    best = std::min(best, reference_d2(p, m.positions[f[0]], m.positions[f[1]], m.positions[f[2]]));
  return best;
}

Mesh bumpy_sphere() {
  Mesh m = shapes::icosphere(3);
  for (Vec3& p : m.positions) p *= 1.0 + 0.2 * std::sin(5 * p.x()) * std::cos(3 * p.y());
  return m;
}

TEST(TriangleBvh, ClosestPointMatchesBruteForce) {
  const Mesh m = bumpy_sphere();
  const TriangleBvh tree(m.positions, m.faces);
  EXPECT_EQ(tree.n_triangles(), m.n_faces());
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.6, 1.6);
  Index hint = -1;
  for (int k = 0; k < 2000; ++k) {
    const Vec3 p(u(rng), u(rng), u(rng));
    const ClosestPoint c = tree.closest_point(p, hint);
    const double ref = brute_force_d2(m, p);
    ASSERT_NEAR(c.squared_distance, ref, 1e-12 * (1 + ref)) << "query " << k;
    // The reported point is on the reported face and at the reported distance.
    const Face& f = m.faces[c.face];
    EXPECT_NEAR(reference_d2(c.point, m.positions[f[0]], m.positions[f[1]], m.positions[f[2]]), 0.0,
                1e-20);
    EXPECT_NEAR((c.point - p).squaredNorm(), c.squared_distance, 1e-12);
    // A hint never changes the distance (here: the previous, unrelated query's slot).
    EXPECT_EQ(tree.closest_point(p).squared_distance, c.squared_distance);
    hint = c.slot;
  }
}

TEST(TriangleBvh, PointsOnTheSurfaceHaveZeroDistance) {
  const Mesh m = shapes::icosphere(2);
  const TriangleBvh tree(m.positions, m.faces);
  for (const Face& f : m.faces) {
    const Vec3 p = 0.2 * m.positions[f[0]] + 0.3 * m.positions[f[1]] + 0.5 * m.positions[f[2]];
    EXPECT_LT(tree.closest_point(p).squared_distance, 1e-28);
    EXPECT_LT(tree.closest_point(m.positions[f[1]]).squared_distance, 1e-28);
  }
}

TEST(TriangleBvh, SkipsDegenerateFacesAndRejectsBadInput) {
  Mesh m = shapes::tetrahedron();
  m.positions.push_back(m.positions[0]);
  m.faces.push_back({0, 1, 4});  // zero area: a and the new vertex coincide
  const TriangleBvh tree(m.positions, m.faces);
  EXPECT_EQ(tree.n_triangles(), 4);
  std::vector<Face> bad{{0, 1, 7}};
  try {
    TriangleBvh t(m.positions, bad);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("vertex index 7"), std::string::npos) << e.what();
  }
  std::vector<Face> flat{{0, 0, 1}};
  EXPECT_THROW(TriangleBvh(m.positions, flat), Error);
}

// Points on the surface of m moved off it by random offsets from 1e-6 to 1 mean edge (the range
// of `compare`'s distances), plus `shift`.
std::vector<Vec3> near_surface_points(const Mesh& m, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0), g(-1.0, 1.0);
  std::uniform_int_distribution<std::size_t> face(0, m.faces.size() - 1);
  double edge = 0.0;
  for (const Face& f : m.faces) edge += (m.positions[f[1]] - m.positions[f[0]]).norm();
  edge /= static_cast<double>(m.faces.size());
  std::vector<Vec3> out;
  for (int k = 0; k < count; ++k) {
    const Face& f = m.faces[face(rng)];
    double r1 = u(rng), r2 = u(rng);
    if (r1 + r2 > 1.0) r1 = 1.0 - r1, r2 = 1.0 - r2;
    const Vec3& a = m.positions[f[0]];
    const Vec3 p = a + r1 * (m.positions[f[1]] - a) + r2 * (m.positions[f[2]] - a);
    const double size = edge * std::pow(10.0, -6.0 * u(rng));
    out.push_back(p + size * Vec3(g(rng), g(rng), g(rng)));
  }
  return out;
}

TEST(TriangleBvh, GridGivesTheTreesExactDistances) {
  // The grid answers most near-surface queries in their cell; it must give bit for bit the
  // distances of the tree alone (the same per-triangle minimum), here and 10^3 away from the
  // origin, where coordinates carry 1e-13 of rounding against the cell walls.
  for (const Vec3& shift : {Vec3(0, 0, 0), Vec3(1000.0, -2000.0, 500.0)}) {
    Mesh m = bumpy_sphere();
    for (Vec3& p : m.positions) p += shift;
    const TriangleBvh grid(m.positions, m.faces);
    const TriangleBvh tree(m.positions, m.faces, {.grid_cell_edges = 0.0});
    EXPECT_GT(grid.n_grid_cells(), 0);
    EXPECT_EQ(tree.n_grid_cells(), 0);
    const std::vector<Vec3> points = near_surface_points(m, 4000, 11);
    Index hint = -1;
    for (std::size_t k = 0; k < points.size(); ++k) {
      const ClosestPoint a = grid.closest_point(points[k], hint);
      const ClosestPoint b = tree.closest_point(points[k]);
      ASSERT_EQ(a.squared_distance, b.squared_distance) << "query " << k;
      if (k % 20 == 0) {
        const double ref = brute_force_d2(m, points[k]);
        // The reference rounds differently: 1e-16 of the coordinates' size.
        const double tol = 1e-12 * (1e-6 + ref) + 1e-13 * shift.norm() * std::sqrt(ref);
        ASSERT_NEAR(a.squared_distance, ref, tol) << "query " << k;
      }
      hint = a.slot;
    }
  }
}

TEST(TriangleBvh, SparseInputsKeepTheGridSmall) {
  // Two small triangles far apart: the cell grows until the grid has ≤ 8 cells per triangle
  // (+ 64), and queries between them (outside every listed cell) still find the exact answer.
  Mesh m;
  m.positions = {{0, 0, 0},    {1e-3, 0, 0},     {0, 1e-3, 0},
                 {50, 40, 30}, {50, 40.001, 30}, {50, 40, 30.001}};
  m.faces = {{0, 1, 2}, {3, 4, 5}};
  const TriangleBvh tree(m.positions, m.faces);
  EXPECT_GT(tree.n_grid_cells(), 0);
  EXPECT_LE(tree.n_grid_cells(), 8 * 2 + 64);
  for (const Vec3& p : {Vec3(1, 1, 1), Vec3(25, 20, 15), Vec3(49, 40, 30), Vec3(1e-4, 1e-4, 1e-9)})
    EXPECT_NEAR(tree.closest_point(p).squared_distance, brute_force_d2(m, p), 1e-12);
  EXPECT_THROW(TriangleBvh(m.positions, m.faces, {.grid_cell_edges = -1.0}), Error);
}

}  // namespace
}  // namespace globe
