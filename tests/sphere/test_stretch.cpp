// Stretch metric (§3.4) and the embedding-preserving optimizer on procedural shapes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "globe/core/error.h"
#include "globe/mesh/shapes.h"
#include "globe/sphere/optimize.h"
#include "globe/sphere/stretch.h"
// Internal fast paths of the optimizer (src/ is private to the library target).
#include "../../src/sphere/detail/stretch_plan.h"

namespace globe {
namespace {

std::vector<Vec3> radial(const Mesh& m) {
  std::vector<Vec3> s;
  for (const Vec3& p : m.positions) s.push_back(p.normalized());
  return s;
}

// A smooth, embedding-preserving distortion: rotate points about z by an angle that depends on z.
std::vector<Vec3> twisted(const std::vector<Vec3>& s, double amount) {
  std::vector<Vec3> out;
  for (const Vec3& p : s) {
    const double a = amount * p.z();
    out.push_back(Vec3(std::cos(a) * p.x() - std::sin(a) * p.y(),
                       std::sin(a) * p.x() + std::cos(a) * p.y(), p.z()));
  }
  return out;
}

// Pushes points toward the north pole: (x, y, z) -> normalize(x, y, z + k).
std::vector<Vec3> squeezed(const std::vector<Vec3>& s, double k) {
  std::vector<Vec3> out;
  for (const Vec3& p : s) out.push_back((p + Vec3(0, 0, k)).normalized());
  return out;
}

TEST(Stretch, RoundSphereMappedRadiallyApproachesOne) {
  double previous = 0.0;
  for (int level = 1; level <= 4; ++level) {
    const Mesh m = shapes::icosphere(level);
    const StretchResult r = measure_stretch(m, radial(m));
    EXPECT_LE(r.stretch_efficiency, 1.0);
    EXPECT_GT(r.stretch_efficiency, previous);
    EXPECT_EQ(r.flipped_triangles, 0);
    EXPECT_NEAR(r.spherical_area, kFourPi, 1e-9);
    previous = r.stretch_efficiency;
  }
  EXPECT_GT(previous, 0.995);
}

TEST(Stretch, BothDirectionsAreBoundedAndScaleInvariant) {
  Mesh m = shapes::icosphere(3);
  const auto s = radial(m);
  for (auto dir : {StretchDirection::SphereToSurface, StretchDirection::SurfaceToSphere}) {
    StretchOptions o{.direction = dir};
    const double e1 = measure_stretch(m, s, o).stretch_efficiency;
    Mesh big = m;
    for (Vec3& p : big.positions) p *= 37.0;
    const double e2 = measure_stretch(big, s, o).stretch_efficiency;
    EXPECT_NEAR(e1, e2, 1e-12);
    EXPECT_LE(e1, 1.0);
    EXPECT_GT(e1, 0.99);
  }
}

TEST(Stretch, DropsForDistortedMaps) {
  const Mesh m = shapes::icosphere(4);
  const auto s = radial(m);
  for (auto dir : {StretchDirection::SphereToSurface, StretchDirection::SurfaceToSphere}) {
    StretchOptions o{.direction = dir};
    const double e0 = measure_stretch(m, s, o).stretch_efficiency;
    const double e1 = measure_stretch(m, twisted(s, 0.8), o).stretch_efficiency;
    const double e2 = measure_stretch(m, twisted(s, 2.0), o).stretch_efficiency;
    const double e3 = measure_stretch(m, squeezed(s, 0.6), o).stretch_efficiency;
    EXPECT_LT(e1, e0);
    EXPECT_LT(e2, e1);
    EXPECT_LT(e3, 0.9 * e0);
  }
}

TEST(Stretch, FlippedTrianglesAreCounted) {
  const Mesh m = shapes::octahedron();
  auto s = radial(m);
  for (Vec3& p : s) p.x() = -p.x();  // a reflection flips every triangle
  const StretchResult r = measure_stretch(m, s);
  EXPECT_EQ(r.flipped_triangles, 8);
  EXPECT_NEAR(r.spherical_area, -kFourPi, 1e-9);
}

TEST(Stretch, CoarseFaceIntegrationConverges) {
  // One octant: the integration must converge as pieces shrink, and caps are split into needles.
  const Vec3 a(1, 0, 0), b(0, 1, 0), c(0, 0, 1);
  const double s = std::sqrt(kFourPi / 8.0 / (std::sqrt(3.0) / 2.0));
  StretchOptions o;
  o.integration = StretchIntegration::PaperPieces;
  o.regularizer_epsilon = 0.0;
  double prev = 0.0, diff = 1e300;
  for (double h : {0.8, 0.4, 0.2, 0.1, 0.05}) {
    o.max_piece_chord = h;
    o.max_subdivision_levels = 10;
    const double e = face_stretch(s * a, s * b, s * c, a, b, c, o).energy;
    if (prev > 0.0) {
      EXPECT_LT(std::abs(e - prev), diff * 1.01);
      diff = std::abs(e - prev);
    }
    prev = e;
  }
  EXPECT_LT(diff / prev, 1e-3);
}

TEST(Stretch, ThinCapHasLargeStretch) {
  // A cap: C close to the arc AB. The exact integral (the plane through the corners approaches
  // the centre) and the paper's split (the cap becomes two needles) both blow up as it
  // degenerates, as the analytic stretch does.
  const Vec3 a = Vec3(1, -0.1, 0).normalized(), b = Vec3(1, 0.1, 0).normalized();
  const Vec3 p0(0, 0, 0), p1(0.2, 0, 0), p2(0.1, 0.17, 0);
  for (auto integration : {StretchIntegration::Exact, StretchIntegration::PaperPieces}) {
    StretchOptions o;
    o.integration = integration;
    double prev = 0.0;
    for (double z : {0.05, 0.01, 0.002}) {
      const Vec3 c = Vec3(1, 0, z).normalized();
      const double e = face_stretch(p0, p1, p2, a, b, c, o).energy;
      EXPECT_GT(e, 2.0 * prev) << static_cast<int>(integration) << " z " << z;
      prev = e;
    }
  }
}

// A random mesh triangle p and a spherical triangle s of the given size near a random unit
// vector, oriented positively; false if it is not positive to `tolerance` (relative).
bool random_face(std::mt19937_64& rng, double size, Vec3 p[3], Vec3 s[3], double tolerance = 1e-3) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 3; ++i) p[i] = Vec3(u(rng), u(rng), u(rng));
  s[0] = Vec3(u(rng), u(rng), u(rng)).normalized();
  s[1] = (s[0] + size * Vec3(u(rng), u(rng), u(rng))).normalized();
  s[2] = (s[0] + size * Vec3(u(rng), u(rng), u(rng))).normalized();
  if (!is_positive_spherical_triangle(s[0], s[1], s[2])) std::swap(s[1], s[2]);
  return is_positive_spherical_triangle(s[0], s[1], s[2], tolerance);
}

// The closed form is the limit of the paper's integration as its pieces shrink: Richardson
// extrapolation of two fine piece integrations (error O(chord²)) agrees with it to 1e-6, from
// faces of 0.01 rad to faces of a whole radian, while the paper's default pieces nearly always
// overestimate it.
TEST(Stretch, ExactIntegralIsThePaperIntegrationsLimit) {
  std::mt19937_64 rng(11);
  int tested = 0, overestimated = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const double size = std::pow(10.0, -2.0 + 2.0 * (trial % 6) / 5.0);
    Vec3 p[3], s[3];
    if (!random_face(rng, size, p, s)) continue;
    StretchOptions exact;
    exact.regularizer_epsilon = 0.0;
    StretchOptions pieces = exact;
    pieces.integration = StretchIntegration::PaperPieces;
    pieces.max_subdivision_levels = 12;
    auto plain = [&](const StretchOptions& o) {
      return face_stretch(p[0], p[1], p[2], s[0], s[1], s[2], o).energy_plain;
    };
    const double e = plain(exact);
    ASSERT_TRUE(std::isfinite(e) && e > 0.0);
    const double coarse = plain(pieces);
    pieces.max_piece_chord = 0.004 * size;
    const double fine = plain(pieces);
    pieces.max_piece_chord = 0.002 * size;
    const double finer = plain(pieces);
    EXPECT_NEAR((4.0 * finer - fine) / 3.0, e, 1e-6 * e) << "trial " << trial << " size " << size;
    if (coarse > e) ++overestimated;
    ++tested;
  }
  EXPECT_GT(tested, 40);
  EXPECT_GE(overestimated, tested - 3);
}

// No discrete choice: along a path that moves a corner across the ties of the paper's rule
// (which edge is longest, how deep to subdivide), the exact energy's largest second difference
// shrinks like the step squared (smooth), the pieces' does not (it jumps).
TEST(Stretch, ExactIntegralIsSmoothWhereThePiecesJump) {
  const Vec3 p0(0, 0, 0), p1(1, 0, 0), p2(0.5, 0.8, 0);
  const Vec3 a = Vec3(-0.1, 0, 1).normalized(), b = Vec3(0.1, 0, 1).normalized();
  auto worst_second_difference = [&](const StretchOptions& o, double step) {
    double worst = 0.0;
    auto e = [&](double y) {
      return face_stretch(p0, p1, p2, a, b, Vec3(0.02, y, 1).normalized(), o).energy;
    };
    for (double y = 0.1; y <= 0.3; y += step)
      worst = std::max(worst, std::abs(e(y + step) - 2.0 * e(y) + e(y - step)));
    return worst;
  };
  StretchOptions exact;
  StretchOptions pieces;
  pieces.integration = StretchIntegration::PaperPieces;
  pieces.max_piece_chord = 0.15;
  const double exact_ratio =
      worst_second_difference(exact, 0.002) / worst_second_difference(exact, 0.0005);
  const double pieces_ratio =
      worst_second_difference(pieces, 0.002) / worst_second_difference(pieces, 0.0005);
  EXPECT_GT(exact_ratio, 12.0);  // 16 for a smooth function
  EXPECT_LT(pieces_ratio, 4.0);  // 1 for a jump
}

// The optimizer's fast paths: the precomputed mesh triangle agrees bit for bit with
// face_stretch, and a plan (made from chord lengths, without evaluating the pieces) evaluated
// where it was made is the adaptive quadrature, or a uniformly finer one where that subdivided.
TEST(Stretch, PlannedAndPrecomputedEvaluationsMatchFaceStretch) {
  std::mt19937_64 rng(7);
  StretchOptions o;
  o.integration = StretchIntegration::PaperPieces;
  o.max_piece_chord = 0.1;
  int unsubdivided = 0, subdivided = 0;
  for (int trial = 0; trial < 200; ++trial) {
    // Small to large spherical triangles, so that 0 to max_subdivision_levels levels are used.
    const double size = std::pow(10.0, -2.0 + 2.0 * (trial % 10) / 9.0);
    Vec3 p[3], s[3];
    if (!random_face(rng, size, p, s, 1e-12)) continue;
    const Vec3 &p0 = p[0], &p1 = p[1], &p2 = p[2], &a = s[0], &b = s[1], &c = s[2];
    const FaceStretch ref = face_stretch(p0, p1, p2, a, b, c, o);
    const detail::MeshTriangleData m = detail::mesh_triangle(p0, p1, p2);
    const FaceStretch pre = detail::face_stretch(m, a, b, c, o);
    const detail::FaceStretchPlan plan = detail::plan_face_stretch(m, a, b, c, o);
    const FaceStretch planned = detail::face_stretch_planned(m, a, b, c, o, nullptr, plan);
    EXPECT_EQ(ref.energy, pre.energy);
    for (int h = 0; h < 2; ++h) {
      EXPECT_GE(plan.depth[h], 0);
      EXPECT_LE(plan.depth[h], o.max_subdivision_levels);
    }
    if (plan.depth[0] == 0 && plan.depth[1] == 0) {
      // No subdivision: the plan is the adaptive rule's quadrature itself.
      EXPECT_EQ(ref.energy, planned.energy) << "trial " << trial << " size " << size;
      ++unsubdivided;
    } else {
      // Uniform to the deepest level the adaptive rule used: at least as fine, nearly equal.
      EXPECT_NEAR(planned.energy, ref.energy, 0.05 * ref.energy) << "trial " << trial;
      ++subdivided;
    }
  }
  EXPECT_GT(unsubdivided, 20);
  EXPECT_GT(subdivided, 20);
}

// The smooth line search of the all-vertex Newton steps (issue 6) evaluates a face with the
// quadrature planned at the step's start. When the planned split's foot leaves its edge (an
// angle at the edge's end turns obtuse) the energy was infinite; a `continuous` plan takes the
// limit instead, so the planned energy has no jump along a path across that point.
TEST(Stretch, ContinuousPlanHasNoJumpWhereTheSplitFootLeavesItsEdge) {
  StretchOptions o;
  o.integration = StretchIntegration::PaperPieces;
  const Vec3 p0(0, 0, 0), p1(1, 0, 0), p2(0.5, 0.8, 0);
  const detail::MeshTriangleData m = detail::mesh_triangle(p0, p1, p2);
  const Vec3 a = Vec3(-0.1, 0, 1).normalized(), b = Vec3(0.1, 0, 1).normalized();
  auto corner = [](double cx) { return Vec3(cx, 0.08, 1).normalized(); };
  detail::FaceStretchPlan plan = detail::plan_face_stretch(m, a, b, corner(0.06), o);
  ASSERT_TRUE(plan.split);
  plan.continuous = true;
  detail::FaceStretchPlan strict = plan;
  strict.continuous = false;
  std::vector<double> e;
  int beyond = 0;  // positions where the foot has left the edge (strict plan: infinite)
  for (double cx = 0.06; cx <= 0.14 + 1e-12; cx += 0.0005) {
    const Vec3 c = corner(cx);
    ASSERT_TRUE(is_positive_spherical_triangle(a, b, c));
    e.push_back(detail::face_stretch_planned(m, a, b, c, o, nullptr, plan).energy);
    ASSERT_TRUE(std::isfinite(e.back())) << cx;
    if (!std::isfinite(detail::face_stretch_planned(m, a, b, c, o, nullptr, strict).energy))
      ++beyond;
  }
  ASSERT_GT(beyond, 20);                               // the path does cross
  ASSERT_LT(beyond, static_cast<int>(e.size()) - 20);  // ... from inside the edge
  std::vector<double> d;
  for (std::size_t i = 1; i < e.size(); ++i) d.push_back(std::abs(e[i] - e[i - 1]));
  std::vector<double> sorted = d;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted[sorted.size() / 2];
  for (std::size_t i = 0; i < d.size(); ++i) EXPECT_LT(d[i], 3.0 * median) << "step " << i;
}

TEST(Stretch, RejectsBadInput) {
  const Mesh m = shapes::tetrahedron();
  std::vector<Vec3> s(3, Vec3::UnitX());
  EXPECT_THROW(measure_stretch(m, s), Error);
}

TEST(Stretch, HoleFacesAreDownWeighted) {
  Mesh m = shapes::icosphere(2);
  m.hole_faces.assign(m.faces.size(), 0);
  m.hole_faces[0] = 1;
  const auto w = stretch_face_weights(m);
  EXPECT_DOUBLE_EQ(w[0], kDefaultHoleWeight);
  EXPECT_DOUBLE_EQ(w[1], 1.0);
  StretchOptions o;
  o.hole_face_weight = 1e-6;  // the paper's example weight
  EXPECT_DOUBLE_EQ(stretch_face_weights(m, o)[0], 1e-6);
}

void expect_embedding(const Mesh& m, const std::vector<Vec3>& s) {
  const StretchResult r = measure_stretch(m, s);
  EXPECT_EQ(r.flipped_triangles, 0);
  EXPECT_GT(r.min_spherical_area, 0.0);
  EXPECT_NEAR(r.spherical_area / kFourPi, 1.0, 1e-6);
  for (const Vec3& p : s) ASSERT_TRUE(p.allFinite());
}

TEST(Optimize, ImprovesDistortedMapAndKeepsEmbedding) {
  for (auto method : {VertexOptimizer::Newton, VertexOptimizer::PaperLineSearch}) {
    for (auto dir : {StretchDirection::SphereToSurface, StretchDirection::SurfaceToSphere}) {
      const Mesh m = shapes::icosphere(2);
      auto s = squeezed(twisted(radial(m), 0.6), 0.15);
      SphereOptimizeOptions o;
      o.method = method;
      o.stretch.direction = dir;
      o.max_visits_per_vertex = 12;
      const double before = measure_stretch(m, s, o.stretch).stretch_efficiency;
      const auto r = optimize_sphere_map(m, s, o);
      const double after = measure_stretch(m, s, o.stretch).stretch_efficiency;
      EXPECT_LT(r.energy_after, r.energy_before);
      EXPECT_GT(after, before + 0.02) << r.vertex_visits << " visits";
      EXPECT_GT(after, 0.9);
      expect_embedding(m, s);
    }
  }
}

TEST(Optimize, FixedVerticesDoNotMove) {
  const Mesh m = shapes::icosphere(2);
  auto s = squeezed(radial(m), 0.4);
  const auto s0 = s;
  SphereOptimizeOptions o;
  o.fixed_vertices.assign(m.positions.size(), 0);
  for (std::size_t v = 0; v < 12; ++v) o.fixed_vertices[v] = 1;
  optimize_sphere_map(m, s, o);
  for (std::size_t v = 0; v < 12; ++v) EXPECT_EQ(s[v], s0[v]);
  bool moved = false;
  for (std::size_t v = 12; v < s.size(); ++v) moved = moved || s[v] != s0[v];
  EXPECT_TRUE(moved);
  expect_embedding(m, s);
}

TEST(Optimize, HighValenceUvSphereStaysEmbedded) {
  const Mesh m = shapes::uv_sphere(12, 40);
  auto s = twisted(radial(m), 1.0);
  optimize_sphere_map(m, s);
  expect_embedding(m, s);
}

TEST(Optimize, RejectsNonEmbedding) {
  const Mesh m = shapes::octahedron();
  auto s = radial(m);
  for (Vec3& p : s) p.x() = -p.x();
  EXPECT_THROW(optimize_sphere_map(m, s), Error);
}

}  // namespace
}  // namespace globe
