// Progressive mesh on procedural shapes: every closed genus-0 input reaches exactly a tetrahedron,
// every intermediate mesh is a closed genus-0 manifold, full expansion reproduces the input
// (faces, corner order, positions, attributes), and bad inputs are rejected with clear messages.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "globe/core/error.h"
#include "globe/mesh/shapes.h"
#include "globe/pm/progressive_mesh.h"
#include "pm_test_util.h"

namespace globe {
namespace {

using test::closed_genus0_problem;
using test::expect_valid_pm;

// Rotates the corners of every face by a face-dependent amount and shuffles the face order, so
// that tests do not pass only because shapes.cpp happens to emit faces in a convenient order.
Mesh scrambled(Mesh m) {
  for (Index f = 0; f < m.n_faces(); ++f) {
    Face& t = m.faces[f];
    for (int r = 0; r < f % 3; ++r) t = {t[1], t[2], t[0]};
  }
  std::vector<Face> faces;
  for (Index f = m.n_faces() - 1; f >= 0; f -= 2) faces.push_back(m.faces[f]);
  for (Index f = m.n_faces() - 2; f >= 0; f -= 2) faces.push_back(m.faces[f]);
  m.faces = faces;
  return m;
}

// A mesh with many valence-3 vertices: every face of an octahedron gets a pyramid on it.
Mesh stellated_octahedron() {
  Mesh m = shapes::octahedron();
  std::vector<Face> faces;
  for (const Face& t : m.faces) {
    const Vec3 c = (m.positions[t[0]] + m.positions[t[1]] + m.positions[t[2]]) / 3.0;
    const Index apex = m.n_vertices();
    m.positions.push_back(c * 1.6);
    faces.push_back({t[0], t[1], apex});
    faces.push_back({t[1], t[2], apex});
    faces.push_back({t[2], t[0], apex});
  }
  m.faces = faces;
  return m;
}

TEST(ProgressiveMesh, TetrahedronIsItsOwnBase) {
  const Mesh tet = shapes::tetrahedron();
  auto result = build_progressive_mesh(tet);
  EXPECT_EQ(result.n_collapses, 0);
  EXPECT_EQ(result.pm.n_vsplits(), 0);
  expect_valid_pm(tet, result.pm);
}

TEST(ProgressiveMesh, Octahedron) {
  const Mesh m = shapes::octahedron();
  auto result = build_progressive_mesh(m);
  EXPECT_EQ(result.n_collapses, 2);
  expect_valid_pm(m, result.pm);
}

TEST(ProgressiveMesh, CubeAndIcosahedron) {
  for (const Mesh& m : {shapes::cube(), shapes::icosahedron()}) {
    auto result = build_progressive_mesh(m);
    expect_valid_pm(m, result.pm);
  }
}

TEST(ProgressiveMesh, IcospheresReachTetrahedron) {
  for (int k = 0; k <= 4; ++k) {
    SCOPED_TRACE("icosphere " + std::to_string(k));
    const Mesh m = shapes::icosphere(k);
    auto result = build_progressive_mesh(m);
    EXPECT_EQ(result.n_collapses, m.n_vertices() - 4);
    expect_valid_pm(m, result.pm, 4, k <= 3 ? 0 : 60);
  }
}

TEST(ProgressiveMesh, ScrambledFaceAndCornerOrderIsReproduced) {
  const Mesh m = scrambled(shapes::icosphere(3));
  ASSERT_EQ(closed_genus0_problem(m.faces, m.n_faces(), m.n_vertices()), "");
  auto result = build_progressive_mesh(m);
  expect_valid_pm(m, result.pm);
}

TEST(ProgressiveMesh, UvSphereWithHighValencePoles) {
  for (auto [rings, segments] : {std::pair{2, 3}, std::pair{3, 40}, std::pair{20, 64}}) {
    SCOPED_TRACE(std::to_string(rings) + "x" + std::to_string(segments));
    const Mesh m = shapes::uv_sphere(rings, segments);
    auto result = build_progressive_mesh(m);
    expect_valid_pm(m, result.pm, 4, m.n_vertices() > 700 ? 100 : 0);
  }
}

TEST(ProgressiveMesh, ValenceThreeVertices) {
  const Mesh m = stellated_octahedron();
  ASSERT_EQ(closed_genus0_problem(m.faces, m.n_faces(), m.n_vertices()), "");
  auto result = build_progressive_mesh(m);
  expect_valid_pm(m, result.pm);
}

TEST(ProgressiveMesh, StrictTestsCanBeTooStrictButTheBaseIsStillReached) {
  // With absurd geometric thresholds almost nothing passes the strict pass: the relaxed and
  // topology-only passes must still take the mesh down to a tetrahedron.
  const Mesh m = shapes::icosphere(2);
  ProgressiveMeshOptions options;
  options.max_normal_change_deg = 0.001;
  options.min_triangle_quality = 0.999;
  options.relaxed_max_normal_change_deg = 0.001;
  auto result = build_progressive_mesh(m, options);
  EXPECT_GT(result.n_topology_collapses, 0);
  expect_valid_pm(m, result.pm);
}

TEST(ProgressiveMesh, DefaultsNeedNoFallbackOnAWellShapedSphere) {
  const Mesh m = shapes::icosphere(4);
  auto result = build_progressive_mesh(m);
  EXPECT_GT(result.n_collapses - result.n_topology_collapses - result.n_relaxed_collapses,
            m.n_vertices() - 20)
      << "strict pass stopped early";
}

TEST(ProgressiveMesh, TargetVerticesKeepsALargerBase) {
  const Mesh m = shapes::icosphere(2);
  ProgressiveMeshOptions options;
  options.target_vertices = 30;
  auto result = build_progressive_mesh(m, options);
  expect_valid_pm(m, result.pm, 30);
}

TEST(ProgressiveMesh, ShapePenaltyImprovesTriangleQuality) {
  // The aspect-ratio penalty (§3.5 "favoring triangles with good aspect ratios") must show: the
  // mean of the worst 10% triangle qualities at 200 vertices is higher with it than without it.
  const Mesh m = shapes::uv_sphere(40, 80);
  auto worst_decile = [&](double weight) {
    ProgressiveMeshOptions options;
    options.shape_weight = weight;
    auto pm = build_progressive_mesh(m, options).pm;
    Mesh coarse = expand_progressive_mesh(pm, 200);
    std::vector<double> q;
    for (const Face& t : coarse.faces) {
      const Vec3 &a = coarse.positions[t[0]], &b = coarse.positions[t[1]],
                 &c = coarse.positions[t[2]];
      const double s = (b - a).squaredNorm() + (c - b).squaredNorm() + (a - c).squaredNorm();
      q.push_back(2.0 * std::sqrt(3.0) * (b - a).cross(c - a).norm() / s);
    }
    std::sort(q.begin(), q.end());
    double sum = 0.0;
    const std::size_t n = q.size() / 10;
    for (std::size_t i = 0; i < n; ++i) sum += q[i];
    return sum / n;
  };
  const double with = worst_decile(1.0), without = worst_decile(0.0);
  EXPECT_GT(with, without + 0.02) << "with " << with << " without " << without;
}

TEST(ProgressiveMesh, AttributesAreCarried) {
  Mesh m = shapes::icosphere(2);
  for (Index v = 0; v < m.n_vertices(); ++v) {
    m.normals.push_back(m.positions[v].normalized());
    m.colors.push_back(Vec3f(0.1f * (v % 10), 0.5f, 1.0f - 0.01f * (v % 100)));
    m.texcoords.push_back(Vec2(v * 0.5, -v));
  }
  for (Index f = 0; f < m.n_faces(); ++f) m.hole_faces.push_back(f % 7 == 0);
  auto pm = build_progressive_mesh(m).pm;
  Mesh full = expand_progressive_mesh(pm);
  EXPECT_EQ(full.normals, m.normals);
  EXPECT_EQ(full.colors, m.colors);
  EXPECT_EQ(full.texcoords, m.texcoords);
  EXPECT_EQ(full.hole_faces, m.hole_faces);
  PmRefiner r(pm);
  r.set_n_vertices(50);
  Mesh partial = r.mesh();
  ASSERT_EQ(partial.n_vertices(), 50);
  for (Index v = 0; v < 50; ++v) {
    EXPECT_EQ(partial.normals[v], m.normals[pm.vertex_to_input[v]]);
    EXPECT_EQ(partial.positions[v], m.positions[pm.vertex_to_input[v]]);
  }
}

TEST(ProgressiveMesh, Deterministic) {
  const Mesh m = shapes::uv_sphere(12, 24);
  auto a = build_progressive_mesh(m).pm, b = build_progressive_mesh(m).pm;
  ASSERT_EQ(a.n_vsplits(), b.n_vsplits());
  for (Index i = 0; i < a.n_vsplits(); ++i) {
    EXPECT_EQ(a.vsplits[i].vs, b.vsplits[i].vs);
    EXPECT_EQ(a.vsplits[i].vl, b.vsplits[i].vl);
    EXPECT_EQ(a.vsplits[i].vr, b.vsplits[i].vr);
  }
  EXPECT_EQ(a.vertex_to_input, b.vertex_to_input);
}

// Issue 6: units and placement must not change the result. A mirror-symmetric mesh has collapse
// costs that are equal in exact arithmetic; scaling by 1e6 or translating by 1e6 changes only
// their last bits, which used to reorder them (the cow x 1e6 got another base tetrahedron).
TEST(ProgressiveMesh, ScaledOrTranslatedSymmetricMeshGivesTheSamePm) {
  Mesh m = shapes::icosphere(3);
  for (Vec3& p : m.positions) p = Vec3(2.0 * p.x(), p.y(), 0.5 * p.z()) + Vec3(0.3, 0.1, 0.2);
  const auto reference = build_progressive_mesh(m).pm;
  for (const auto& [scale, offset] :
       {std::pair{1e6, 0.0}, std::pair{1e-6, 0.0}, std::pair{1.0, 1e6}, std::pair{1e6, 1e6}}) {
    Mesh t = m;
    for (Vec3& p : t.positions) p = scale * p + Vec3::Constant(offset);
    const auto pm = build_progressive_mesh(t).pm;
    EXPECT_EQ(pm.vertex_to_input, reference.vertex_to_input) << scale << " " << offset;
    EXPECT_EQ(pm.face_to_input, reference.face_to_input) << scale << " " << offset;
  }
}

TEST(ProgressiveMesh, RefinerRingsAndFacesAgree) {
  const Mesh m = shapes::icosphere(2);
  auto pm = build_progressive_mesh(m).pm;
  PmRefiner r(pm);
  r.set_n_vertices(100);
  EXPECT_EQ(r.n_vertices(), 100);
  EXPECT_EQ(r.n_faces(), 196);
  EXPECT_EQ(r.n_applied(), 96);
  for (Index v = 0; v < r.n_vertices(); ++v) {
    auto ring = r.ring(v);
    ASSERT_EQ(ring.size(), r.vertex_faces(v).size());
    // Consecutive ring vertices (CCW) form a face (v, a, b) of the current mesh.
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const Index a = ring[k], b = ring[(k + 1) % ring.size()];
      bool found = false;
      for (Index f : r.vertex_faces(v)) {
        Face t = r.faces()[f];
        while (t[0] != v) t = {t[1], t[2], t[0]};
        found |= t[1] == a && t[2] == b;
      }
      EXPECT_TRUE(found) << "vertex " << v;
    }
  }
  r.set_n_vertices(1000000);
  EXPECT_EQ(r.n_vertices(), m.n_vertices());
  r.set_n_vertices(0);
  EXPECT_EQ(r.n_vertices(), 4);
}

TEST(ProgressiveMesh, RejectsNonGenus0AndOpenMeshes) {
  auto message = [](const Mesh& m) {
    try {
      build_progressive_mesh(m);
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::InvalidInput);
      return std::string(e.what());
    }
    return std::string("no error");
  };
  Mesh torus = shapes::torus(12, 8);
  torus.name = "torus";
  EXPECT_NE(message(torus).find("genus 1"), std::string::npos) << message(torus);
  EXPECT_NE(message(shapes::open_cone(8)).find("boundary"), std::string::npos);
  Mesh flipped = shapes::icosphere(1);
  std::swap(flipped.faces[3][0], flipped.faces[3][1]);
  EXPECT_NE(message(flipped).find("oriented"), std::string::npos) << message(flipped);
  Mesh two = shapes::icosphere(1);
  Mesh other = shapes::octahedron();
  const Index off = two.n_vertices();
  for (const Vec3& p : other.positions) two.positions.push_back(p);
  for (const Face& t : other.faces) two.faces.push_back({t[0] + off, t[1] + off, t[2] + off});
  EXPECT_NE(message(two).find("components"), std::string::npos) << message(two);
  Mesh nan = shapes::icosphere(1);
  nan.positions[5].x() = std::nan("");
  EXPECT_NE(message(nan).find("NaN"), std::string::npos);
  Mesh range = shapes::icosphere(1);
  range.faces[0][1] = 1000;
  EXPECT_NE(message(range).find("out of range"), std::string::npos);
  ProgressiveMeshOptions bad;
  bad.target_vertices = 3;
  EXPECT_THROW(build_progressive_mesh(shapes::icosphere(1), bad), Error);
}

TEST(ProgressiveMesh, ProgressIsReportedAndCanCancel) {
  const Mesh m = shapes::icosphere(3);
  double last = -1.0;
  int calls = 0;
  build_progressive_mesh(m, {}, [&](std::string_view, double f) {
    EXPECT_GE(f, last);
    last = f;
    ++calls;
    return true;
  });
  EXPECT_GT(calls, 10);
  EXPECT_EQ(last, 1.0);
  EXPECT_THROW(build_progressive_mesh(m, {}, [](std::string_view, double f) { return f < 0.5; }),
               Error);
}

}  // namespace
}  // namespace globe
