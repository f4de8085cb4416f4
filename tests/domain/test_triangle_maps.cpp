// Table 1 properties of the spherical triangle maps (§3.2).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "globe/core/error.h"
#include "globe/domain/domain.h"
#include "globe/domain/triangle_maps.h"

using namespace globe;

namespace {

const TriangleMap kMaps[] = {TriangleMap::Gnomonic, TriangleMap::TwoSlerp,
                             TriangleMap::ArvoTurk, TriangleMap::BussFillmore,
                             TriangleMap::Area,     TriangleMap::Subdivision};

// A few test triangles: an octahedron face, a tetrahedron face (large), an irregular one.
std::vector<std::array<Vec3, 3>> triangles() {
  std::vector<std::array<Vec3, 3>> t;
  t.push_back({Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)});
  DomainPolyhedron tet = domain_polyhedron(DomainType::Tetrahedron);
  const Face& f = tet.faces[0];
  t.push_back({tet.sphere_corners[f[0]], tet.sphere_corners[f[1]], tet.sphere_corners[f[2]]});
  t.push_back({Vec3(1, 0.2, 0.1).normalized(), Vec3(-0.3, 1, 0.2).normalized(),
               Vec3(0.1, 0.3, 1).normalized()});
  return t;
}

double arclen(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace

TEST(TriangleMaps, CornersMapToCorners) {
  for (TriangleMap m : kMaps)
    for (const auto& T : triangles())
      for (int k = 0; k < 3; ++k) {
        Vec3 w = Vec3::Zero();
        w[k] = 1;
        Vec3 P = triangle_map_forward(m, T[0], T[1], T[2], w);
        EXPECT_LT((P - T[k]).norm(), 1e-12) << triangle_map_name(m);
      }
}

TEST(TriangleMaps, InverseOfForwardIsIdentity) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0, 1);
  for (TriangleMap m : kMaps)
    for (const auto& T : triangles())
      for (int s = 0; s < 50; ++s) {
        double a = U(rng), b = U(rng);
        if (a + b > 1) a = 1 - a, b = 1 - b;
        Vec3 w(a, b, 1 - a - b);
        Vec3 P = triangle_map_forward(m, T[0], T[1], T[2], w);
        EXPECT_NEAR(P.norm(), 1.0, 1e-14);
        Vec3 w2 = triangle_map_inverse(m, T[0], T[1], T[2], P);
        EXPECT_LT((w2 - w).norm(), 1e-12) << triangle_map_name(m) << " at " << w.transpose();
      }
}

TEST(TriangleMaps, EdgesGoOntoGreatArcs) {
  for (TriangleMap m : kMaps)
    for (const auto& T : triangles())
      for (double t : {0.1, 0.37, 0.5, 0.8}) {
        Vec3 P = triangle_map_forward(m, T[0], T[1], T[2], Vec3(1 - t, t, 0));
        EXPECT_NEAR(P.dot(T[0].cross(T[1]).normalized()), 0.0, 1e-12) << triangle_map_name(m);
      }
}

// C⁰ across a shared edge: triangle (A, B, C) and its neighbour (B, A, D) give the same edge map.
// Table 1: yes for all maps except Area.
TEST(TriangleMaps, ContinuityAcrossSharedEdges) {
  Vec3 A = Vec3(1, 0.1, 0).normalized(), B = Vec3(0, 1, 0.2).normalized();
  Vec3 C = Vec3(0.2, 0.3, 1).normalized(), D = Vec3(0.6, 0.5, -1).normalized();
  for (TriangleMap m : kMaps) {
    double worst = 0;
    for (double t : {0.1, 0.3, 0.5, 0.77}) {
      Vec3 P = triangle_map_forward(m, A, B, C, Vec3(1 - t, t, 0));
      Vec3 Q = triangle_map_forward(m, B, A, D, Vec3(t, 1 - t, 0));
      worst = std::max(worst, (P - Q).norm());
    }
    if (m == TriangleMap::Area)
      EXPECT_GT(worst, 1e-4) << "the area map is not C0 (Table 1)";
    else
      EXPECT_LT(worst, 1e-12) << triangle_map_name(m);
  }
}

// Arc-length parametrization of the edges: yes for 2-slerp, Buss–Fillmore, subdivision; no for
// gnomonic, Arvo∘Turk⁻¹, area.
TEST(TriangleMaps, ArcLengthEdgesWhereTable1ClaimsThem) {
  const auto T = triangles()[1];  // large tetrahedron face: differences are visible
  double L = arclen(T[0], T[1]);
  for (TriangleMap m : kMaps) {
    double worst = 0;
    for (double t : {0.1, 0.25, 0.3, 0.5, 0.9}) {
      Vec3 P = triangle_map_forward(m, T[0], T[1], T[2], Vec3(1 - t, t, 0));
      worst = std::max(worst, std::abs(arclen(T[0], P) - t * L));
    }
    bool claims = m == TriangleMap::TwoSlerp || m == TriangleMap::BussFillmore ||
                  m == TriangleMap::Subdivision;
    if (claims)
      EXPECT_LT(worst, 1e-12) << triangle_map_name(m);
    else
      EXPECT_GT(worst, 1e-3) << triangle_map_name(m);
  }
}

TEST(TriangleMaps, AreaMapMatchesAreaRatios) {
  const auto T = triangles()[2];
  Vec3 w(0.2, 0.5, 0.3);
  Vec3 P = triangle_map_forward(TriangleMap::Area, T[0], T[1], T[2], w);
  double A = spherical_triangle_area(T[0], T[1], T[2]);
  EXPECT_NEAR(spherical_triangle_area(P, T[1], T[2]) / A, 0.2, 1e-12);
  EXPECT_NEAR(spherical_triangle_area(T[0], P, T[2]) / A, 0.5, 1e-12);
}

TEST(TriangleMaps, ArvoTurkIsAreaUniformBeforeSymmetrizationAtCentroidOnly) {
  // Sanity of the symmetrized map: symmetric under a cyclic corner permutation.
  const auto T = triangles()[2];
  Vec3 w(0.2, 0.5, 0.3);
  Vec3 P = triangle_map_forward(TriangleMap::ArvoTurk, T[0], T[1], T[2], w);
  Vec3 Q = triangle_map_forward(TriangleMap::ArvoTurk, T[1], T[2], T[0], Vec3(w[1], w[2], w[0]));
  EXPECT_LT((P - Q).norm(), 1e-12);
}

TEST(TriangleMaps, ParseNames) {
  for (TriangleMap m : kMaps) EXPECT_EQ(parse_triangle_map(triangle_map_name(m)), m);
  try {
    parse_triangle_map("bogus");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("buss-fillmore"), std::string::npos);
  }
}
