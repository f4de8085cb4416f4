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

TEST(TriangleBvh, CandidatesWithinHoldEveryTriangleWithinTheRadius) {
  const Mesh m = bumpy_sphere();
  const TriangleBvh tree(m.positions, m.faces);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  for (int k = 0; k < 200; ++k) {
    const Vec3 p(u(rng), u(rng), u(rng));
    const double radius = 0.05 + 0.3 * (k % 4);
    std::vector<std::pair<double, Index>> near;
    ASSERT_TRUE(tree.candidates_within(p, radius, m.faces.size(), near));
    std::vector<Index> slots;
    for (const auto& [b, slot] : near) {
      EXPECT_LE(b, radius);
      // The box distance is a lower bound of the exact distance.
      EXPECT_LE(b * b, tree.squared_distance_to(slot, p) + 1e-15);
      slots.push_back(slot);
    }
    std::sort(slots.begin(), slots.end());
    EXPECT_EQ(std::adjacent_find(slots.begin(), slots.end()), slots.end());  // each once
    std::size_t within = 0;
    for (const Face& f : m.faces)
      if (reference_d2(p, m.positions[f[0]], m.positions[f[1]], m.positions[f[2]]) <=
          radius * radius)
        ++within;
    EXPECT_GE(near.size(), within);
    // Every triangle within the radius is a candidate: exact distances of the candidates
    // reproduce the brute-force count.
    std::size_t exact = 0;
    for (const auto& [b, slot] : near)
      if (tree.squared_distance_to(slot, p) <= radius * radius) ++exact;
    EXPECT_EQ(exact, within);
    if (near.size() > 2) {
      std::vector<std::pair<double, Index>> partial;
      EXPECT_FALSE(tree.candidates_within(p, radius, 2, partial));
    }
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

TEST(Compare, SharedCandidatesGiveTheSameDistances) {
  // X coarse (hundreds of samples per face: the shared path), Y fine and bumpy.
  const Mesh x = shapes::icosphere(1);
  const Mesh y = bumpy_sphere();
  const CompareOptions shared{.samples = 60000, .seed = 3};
  CompareOptions per_sample = shared;
  per_sample.shared_candidates = false;
  for (const auto& [a, b] : {std::pair{&x, &y}, std::pair{&y, &x}}) {
    const SurfaceDistance s1 = surface_distance(*a, *b, shared);
    const SurfaceDistance s2 = surface_distance(*a, *b, per_sample);
    EXPECT_GT(s1.rms, 0.01);
    EXPECT_NEAR(s1.rms, s2.rms, 1e-12 * s2.rms);
    EXPECT_NEAR(s1.mean, s2.mean, 1e-12 * s2.mean);
    EXPECT_NEAR(s1.max, s2.max, 1e-12 * s2.max);
  }
}

TEST(Compare, SharedCandidatesStayExactFarFromTheOrigin) {
  // The scan's rounding margins are relative: 10^3 away from the origin, where coordinates carry
  // 1e-13 of rounding, shared candidates must still find the same closest triangles.
  Mesh x = shapes::icosphere(1), y = bumpy_sphere();
  const Vec3 offset(1000.0, -2000.0, 500.0);
  for (Vec3& p : x.positions) p += offset;
  for (Vec3& p : y.positions) p += offset;
  const CompareOptions shared{.samples = 40000, .seed = 5};
  CompareOptions per_sample = shared;
  per_sample.shared_candidates = false;
  for (const auto& [a, b] : {std::pair{&x, &y}, std::pair{&y, &x}}) {
    const SurfaceDistance s1 = surface_distance(*a, *b, shared);
    const SurfaceDistance s2 = surface_distance(*a, *b, per_sample);
    EXPECT_GT(s1.rms, 0.01);
    EXPECT_NEAR(s1.rms, s2.rms, 1e-10 * s2.rms);
    EXPECT_NEAR(s1.max, s2.max, 1e-10 * s2.max);
  }
  // Translation moves a few samples between faces (areas round differently), nothing more.
  const SurfaceDistance far = surface_distance(x, y, shared);
  const SurfaceDistance near = surface_distance(shapes::icosphere(1), bumpy_sphere(), shared);
  EXPECT_NEAR(far.rms, near.rms, 1e-3 * near.rms);
}

}  // namespace
}  // namespace globe
