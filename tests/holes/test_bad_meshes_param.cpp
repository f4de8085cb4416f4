// Spherical parametrization on the bad triangles of real scans (issue 6): needles and caps with
// angles down to 0.01°, near-zero-area faces, near-duplicate vertices, valence-3 vertices and a
// vertex of valence 100+. The result must be an embedding (checked here independently: every
// spherical triangle positively oriented, spherical areas summing to 4π) without NaN.
#include <gtest/gtest.h>

#include <cmath>

#include "globe/mesh/holes.h"
#include "globe/mesh/io.h"
#include "globe/mesh/shapes.h"
#include "globe/sphere/parametrize.h"
#include "holes/mesh_checks.h"
#include "support/fixtures.h"
#include "support/procedural_bad_meshes.h"

namespace globe {
namespace {

// Area of the spherical triangle (a, b, c) (unit vectors), signed by orientation
// (Van Oosterom–Strackee).
double spherical_area(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double det = a.dot(b.cross(c));
  const double denom = 1.0 + a.dot(b) + b.dot(c) + c.dot(a);
  return 2.0 * std::atan2(det, denom);
}

struct EmbeddingFacts {
  Index nonfinite = 0, non_unit = 0, non_positive = 0;
  double total_area = 0.0;
};

EmbeddingFacts embedding_facts(const Mesh& mesh, const std::vector<Vec3>& s) {
  EmbeddingFacts e;
  for (const Vec3& p : s) {
    if (!std::isfinite(p.sum()))
      ++e.nonfinite;
    else if (std::abs(p.norm() - 1.0) > 1e-9)
      ++e.non_unit;
  }
  for (const Face& t : mesh.faces) {
    const double det = s[t[0]].dot(s[t[1]].cross(s[t[2]]));
    if (!(det > 0.0)) ++e.non_positive;
    e.total_area += spherical_area(s[t[0]], s[t[1]], s[t[2]]);
  }
  return e;
}

void expect_embedding(const Mesh& mesh, const SphereParamResult& r) {
  ASSERT_EQ(r.sphere_points.size(), mesh.positions.size());
  const auto e = embedding_facts(mesh, r.sphere_points);
  EXPECT_EQ(e.nonfinite, 0) << mesh.name;
  EXPECT_EQ(e.non_unit, 0) << mesh.name;
  EXPECT_EQ(e.non_positive, 0) << mesh.name << ": spherical triangles with det <= 0";
  EXPECT_NEAR(e.total_area / kFourPi, 1.0, 1e-6) << mesh.name;
  EXPECT_EQ(r.flipped_triangles, 0);
  EXPECT_TRUE(std::isfinite(r.stretch_efficiency));
  EXPECT_GT(r.stretch_efficiency, 0.0);
  EXPECT_LE(r.stretch_efficiency, 1.0 + 1e-9);
}

SphereParamOptions fast_options() {
  SphereParamOptions o;
  o.effort = 0;
  o.threads = 1;
  return o;
}

// The generators must really produce what their names say, or the tests below prove nothing.
TEST(BadMeshGenerators, ProduceValidMeshesWithTheRequestedDefects) {
  const Mesh needles = test::needle_mesh(0.01);
  EXPECT_NEAR(test::smallest_angle_deg(needles), 0.01, 1e-3);
  const Mesh caps = test::cap_mesh(0.01);
  EXPECT_NEAR(test::smallest_angle_deg(caps), 0.01, 1e-3);
  const Mesh dup = test::near_duplicate_mesh(1e-9);
  double closest = 1e300;
  for (Index v = 42; v < dup.n_vertices(); ++v)  // the split vertices come after icosphere(2)'s 162
    for (Index w = 0; w < 162; ++w)
      closest = std::min(closest, (dup.positions[v] - dup.positions[w]).norm());
  EXPECT_LT(closest, 1e-8);
  const Mesh v3 = test::valence3_mesh(40);
  EXPECT_EQ(v3.n_vertices(), 162 + 40);
  const Mesh high = test::high_valence_mesh(128);
  const Mesh soup = test::sliver_soup_mesh(0.01, 120);
  EXPECT_LT(test::smallest_angle_deg(soup), 0.011);
  Index max_valence = 0;
  std::vector<Index> valence(soup.n_vertices(), 0);
  for (const Face& t : soup.faces)
    for (Index v : t) max_valence = std::max(max_valence, ++valence[v]);
  EXPECT_GE(max_valence, 120);
  for (const Mesh* m : {&needles, &caps, &dup, &v3, &high, &soup}) {
    const auto facts = test::surface_facts(*m);
    EXPECT_TRUE(facts.closed_genus0()) << m->name << ": " << facts.problem;
  }
}

struct BadCase {
  const char* name;
  Mesh (*make)();
};

class BadMeshParam : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadMeshParam, IsAnEmbeddingWithoutNaN) {
  const Mesh mesh = GetParam().make();
  const auto r = parametrize_sphere(mesh, fast_options());
  expect_embedding(mesh, r);
}

INSTANTIATE_TEST_SUITE_P(
    Robustness, BadMeshParam,
    ::testing::Values(BadCase{"needles_0_01deg", [] { return test::needle_mesh(0.01); }},
                      BadCase{"caps_0_01deg", [] { return test::cap_mesh(0.01); }},
                      BadCase{"near_zero_area", [] { return test::cap_mesh(1e-7); }},
                      BadCase{"near_duplicates", [] { return test::near_duplicate_mesh(1e-9); }},
                      BadCase{"valence3", [] { return test::valence3_mesh(60); }},
                      BadCase{"valence128", [] { return test::high_valence_mesh(128); }},
                      BadCase{"sliver_soup", [] { return test::sliver_soup_mesh(0.01, 120); }}),
    [](const auto& info) { return std::string(info.param.name); });

// A procedural mesh with six filled holes parametrizes to an embedding (hole faces down-weighted).
TEST(HoleParam, FilledSixHoleSphereIsAnEmbedding) {
  // Caps around the six axes.
  const Mesh open =
      test::icosphere_with_holes(3, [](const Vec3& c) { return c.cwiseAbs().maxCoeff() > 0.88; });
  const auto filled = fill_holes(open);
  ASSERT_EQ(filled.boundary_loops, 6);
  SphereParamOptions o = fast_options();
  o.stretch.hole_face_weight = kDefaultHoleWeight;
  const auto r = parametrize_sphere(filled.mesh, o);
  expect_embedding(filled.mesh, r);
}

// The same on a shared model (one huge boundary); a few seconds at effort 0, 1 thread.
TEST(HoleParam, FilledCamelheadIsAnEmbedding) {
  GLOBE_REQUIRE_SHARED_MODELS();
  const Mesh open = read_mesh(test::shared_models_dir() / "with-holes" / "camelhead.obj");
  const auto filled = fill_holes(open);
  SphereParamOptions o = fast_options();
  o.stretch.hole_face_weight = kDefaultHoleWeight;
  const auto r = parametrize_sphere(filled.mesh, o);
  expect_embedding(filled.mesh, r);
}

}  // namespace
}  // namespace globe
