// parametrize_sphere (§3.5): embedding on procedural shapes and shipped models, efficiency above
// measured thresholds, determinism across thread counts.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "bent_ellipsoid.h"
#include "globe/core/error.h"
#include "globe/mesh/io.h"
#include "globe/mesh/shapes.h"
#include "globe/sphere/parametrize.h"
#include "support/fixtures.h"

namespace globe {
namespace {

void expect_embedding(const Mesh& m, const SphereParamResult& r) {
  ASSERT_EQ(r.sphere_points.size(), m.positions.size());
  for (const Vec3& p : r.sphere_points) {
    ASSERT_TRUE(p.allFinite());
    EXPECT_NEAR(p.norm(), 1.0, 1e-12);
  }
  const StretchResult s = measure_stretch(m, r.sphere_points);
  EXPECT_EQ(s.flipped_triangles, 0) << m.name;
  EXPECT_EQ(r.flipped_triangles, 0) << m.name;
  EXPECT_GT(s.min_spherical_area, 0.0) << m.name;
  for (const Face& f : m.faces)
    EXPECT_TRUE(is_positive_spherical_triangle(r.sphere_points[f[0]], r.sphere_points[f[1]],
                                               r.sphere_points[f[2]], 0.0));
  EXPECT_LT(std::abs(s.spherical_area / kFourPi - 1.0), 1e-6) << m.name;
  EXPECT_GT(r.stretch_efficiency, 0.0);
  EXPECT_LE(r.stretch_efficiency, 1.0);
  EXPECT_NEAR(r.stretch_efficiency, s.stretch_efficiency, 1e-12);
}

// icosphere(4) stretched to a 2 : 1 : 0.7 ellipsoid (5120 faces, several levels).
Mesh ellipsoid_5k() {
  Mesh m = shapes::icosphere(4);
  for (Vec3& p : m.positions) p = Vec3(2.0 * p.x(), p.y(), 0.7 * p.z());
  return m;
}

TEST(Parametrize, PlatonicSolidsAndSpheres) {
  for (const Mesh& m :
       {shapes::tetrahedron(), shapes::octahedron(), shapes::cube(), shapes::icosahedron(),
        shapes::icosphere(1), shapes::icosphere(3), shapes::uv_sphere(8, 40)}) {
    SCOPED_TRACE(m.name);
    const SphereParamResult r = parametrize_sphere(m, {.effort = 1});
    expect_embedding(m, r);
  }
}

TEST(Parametrize, RoundSphereIsNearlyIsometric) {
  const Mesh m = shapes::icosphere(3);
  const SphereParamResult r = parametrize_sphere(m);
  expect_embedding(m, r);
  EXPECT_GT(r.stretch_efficiency, 0.99);
}

TEST(Parametrize, ElongatedShapeKeepsEmbedding) {
  Mesh m = shapes::icosphere(3);
  for (Vec3& p : m.positions) p = Vec3(6.0 * p.x(), p.y(), 0.3 * p.z());
  const SphereParamResult r = parametrize_sphere(m, {.effort = 0});
  expect_embedding(m, r);
  EXPECT_GT(r.stretch_efficiency, 0.3);
}

// Every level is recorded, coarse to fine, ending at the full mesh; Newton never raises the
// energy; the last level's energy is within a few per mille of the measured plain energy
// (it adds the regularizer and integrates more coarsely).
TEST(Parametrize, LevelsAreRecordedAndDescend) {
  const Mesh m = ellipsoid_5k();
  const SphereParamResult r = parametrize_sphere(m, {.effort = 0});
  expect_embedding(m, r);
  ASSERT_GE(r.levels.size(), 3u);
  EXPECT_EQ(r.levels.front().vertices, 4);
  EXPECT_EQ(r.levels.back().vertices, m.n_vertices());
  int steps = 0;
  for (std::size_t i = 0; i < r.levels.size(); ++i) {
    if (i > 0) {
      EXPECT_GT(r.levels[i].vertices, r.levels[i - 1].vertices);
    }
    EXPECT_LE(r.levels[i].energy_after, r.levels[i].energy_before) << i;
    steps += r.levels[i].newton_iterations;
  }
  EXPECT_EQ(steps, r.global_newton_iterations);
  EXPECT_GT(steps, 0);
  EXPECT_NEAR(r.levels.back().energy_after, kFourPi / r.stretch_efficiency,
              0.02 * kFourPi / r.stretch_efficiency);
}

// Above newton_max_vertices a level relaxes one vertex at a time instead (the large-mesh
// path): still an embedding, close in quality on a smooth shape.
TEST(Parametrize, LevelsAboveNewtonCapRelaxVertices) {
  const Mesh m = ellipsoid_5k();
  SphereParamOptions o{.effort = 0};
  const SphereParamResult newton = parametrize_sphere(m, o);
  o.newton_max_vertices = 300;
  const SphereParamResult capped = parametrize_sphere(m, o);
  expect_embedding(m, capped);
  EXPECT_LT(capped.global_newton_iterations, newton.global_newton_iterations);
  EXPECT_GT(capped.stretch_efficiency, newton.stretch_efficiency - 0.05);
}

// sphere_metric = the tangent projector I − s sᵀ is the plain metric: same quality as no metric
// (a different path — full-difference Hessians — so not bit-identical). Before the chords were
// rotated into the metric's tangent plane this gave the cow 0.23 instead of 0.43. A metric that
// doubles the tangent plane scales the energy's plain part by 2 and gives a similar map too.
TEST(Parametrize, TangentIdentityMetricMatchesPlain) {
  const Mesh m = test::bent_ellipsoid(4);
  const SphereParamResult plain = parametrize_sphere(m, {.effort = 0});
  SphereParamOptions o{.effort = 0};
  o.sphere_metric = [](const Vec3& s) -> Mat3 { return Mat3::Identity() - s * s.transpose(); };
  const SphereParamResult tangent = parametrize_sphere(m, o);
  expect_embedding(m, tangent);
  EXPECT_NEAR(tangent.stretch_efficiency, plain.stretch_efficiency, 0.01);
}

TEST(Parametrize, CowTangentIdentityMetricMatchesPlain) {
  GLOBE_REQUIRE_SHARED_MODELS();
  const Mesh m = read_mesh(test::shared_models_dir() / "cow.obj");
  SphereParamOptions o;
  o.sphere_metric = [](const Vec3& s) -> Mat3 { return Mat3::Identity() - s * s.transpose(); };
  const SphereParamResult r = parametrize_sphere(m, o);
  expect_embedding(m, r);
  EXPECT_GT(r.stretch_efficiency, 0.42);  // plain: 0.4355
}

TEST(Parametrize, DeterministicAcrossThreadCounts) {
  // 5120 faces: large enough for the parallel face loops.
  const Mesh m = test::bent_ellipsoid(4, 1.0);
  const SphereParamResult a = parametrize_sphere(m, {.effort = 0, .threads = 1});
  const SphereParamResult b = parametrize_sphere(m, {.effort = 0, .threads = 2});
  ASSERT_EQ(a.sphere_points.size(), b.sphere_points.size());
  for (std::size_t v = 0; v < a.sphere_points.size(); ++v)
    ASSERT_EQ(a.sphere_points[v], b.sphere_points[v]) << v;
  EXPECT_EQ(a.stretch_efficiency, b.stretch_efficiency);
}

// Above 8192 vertices the final level's Newton system is set up ahead: on a second thread
// while the progressive mesh is built (threads = 2), inline otherwise, and by the overload
// taking a ready progressive mesh. All three must give the same map.
TEST(Parametrize, FinalSystemAheadGivesTheSameMapEveryWay) {
  Mesh m = shapes::icosphere(5);  // 10,242 vertices
  for (Vec3& p : m.positions) p = Vec3(1.6 * p.x(), p.y() + 0.2 * p.x() * p.x(), 0.8 * p.z());
  const SphereParamOptions o2{.effort = 0, .threads = 2};
  const SphereParamResult a = parametrize_sphere(m, o2);
  const SphereParamResult b = parametrize_sphere(m, {.effort = 0, .threads = 1});
  const ProgressiveMeshResult pmr = build_progressive_mesh(m, o2.pm);
  const SphereParamResult c = parametrize_sphere(m, pmr.pm, o2);
  expect_embedding(m, a);
  ASSERT_EQ(a.sphere_points.size(), b.sphere_points.size());
  ASSERT_EQ(a.sphere_points.size(), c.sphere_points.size());
  for (std::size_t v = 0; v < a.sphere_points.size(); ++v) {
    ASSERT_EQ(a.sphere_points[v], b.sphere_points[v]) << v;
    ASSERT_EQ(a.sphere_points[v], c.sphere_points[v]) << v;
  }
}

TEST(Parametrize, PaperLineSearchMethodWorks) {
  const Mesh m = shapes::icosphere(2);
  SphereParamOptions o{.effort = 0};
  o.method = VertexOptimizer::PaperLineSearch;
  ParamSchedule paper = param_schedule(0);
  paper.level_newton_steps = 0;
  paper.final_newton_steps = 0;
  o.schedule = paper;
  const SphereParamResult r = parametrize_sphere(m, o);
  expect_embedding(m, r);
  EXPECT_GT(r.stretch_efficiency, 0.9);
}

// The first path's fields of two rows are the same: insertion, level growth, level steps.
void expect_same_path(const ParamSchedule& a, const ParamSchedule& b, std::size_t e) {
  EXPECT_EQ(a.ring_passes, b.ring_passes) << e;
  EXPECT_EQ(a.level_growth, b.level_growth) << e;
  EXPECT_EQ(a.level_newton_steps, b.level_newton_steps) << e;
  EXPECT_EQ(a.level_tolerance, b.level_tolerance) << e;
}

// Each effort's row is at least as thorough as the one below it, in every field.
TEST(Parametrize, ScheduleRowsAreOrderedByThoroughness) {
  for (std::size_t e = 1; e < kParamSchedules.size(); ++e) {
    const ParamSchedule& lo = kParamSchedules[e - 1];
    const ParamSchedule& hi = kParamSchedules[e];
    EXPECT_GE(hi.ring_passes, lo.ring_passes) << e;
    EXPECT_LE(hi.level_growth, lo.level_growth) << e;
    EXPECT_GE(hi.level_newton_steps, lo.level_newton_steps) << e;
    EXPECT_LE(hi.level_tolerance, lo.level_tolerance) << e;
    EXPECT_GE(hi.final_newton_steps, lo.final_newton_steps) << e;
    EXPECT_LE(hi.final_tolerance, lo.final_tolerance) << e;
    EXPECT_LE(hi.final_pass_threshold, lo.final_pass_threshold) << e;
    EXPECT_LE(hi.max_piece_chord, lo.max_piece_chord) << e;
    EXPECT_GE(hi.polish_newton_steps, lo.polish_newton_steps) << e;
    EXPECT_LE(hi.polish_tolerance, lo.polish_tolerance) << e;
    if (lo.second_path_growth > 0.0) {  // a higher row keeps the lower row's second path
      EXPECT_EQ(hi.second_path_growth, lo.second_path_growth) << e;
      EXPECT_EQ(hi.second_path_ring_passes, lo.second_path_ring_passes) << e;
      EXPECT_EQ(hi.second_path_level_steps, lo.second_path_level_steps) << e;
      EXPECT_EQ(hi.second_path_level_tolerance, lo.second_path_level_tolerance) << e;
    }
  }
  EXPECT_THROW(param_schedule(6), Error);
  EXPECT_THROW(param_schedule(-1), Error);
}

// Efforts 0..2 follow one path and differ only in the final level's length, so each one's final
// steps continue those of the one below.
TEST(Parametrize, LowEffortsShareOnePath) {
  for (std::size_t e = 1; e <= 2; ++e) {
    const ParamSchedule& lo = kParamSchedules[e - 1];
    const ParamSchedule& hi = kParamSchedules[e];
    expect_same_path(hi, lo, e);
    EXPECT_EQ(hi.max_piece_chord, lo.max_piece_chord) << e;
    EXPECT_EQ(hi.second_path_growth, 0.0) << e;
    EXPECT_EQ(hi.polish_newton_steps, 0) << e;
  }
}

// What makes each effort from the default up end at least as high as the one below it: a row
// with a second path or a polish follows the default's path (its final level at least as long
// and tight), and a row above such a row has the same paths and final level, adding only polish.
// (The map of the kept path's final level is the start of every higher row's polish; Newton
// steps and one-vertex moves only lower the energy.)
TEST(Parametrize, HigherEffortsContinueTheDefaultsPath) {
  const ParamSchedule& d = kParamSchedules[2];
  for (std::size_t e = 3; e < kParamSchedules.size(); ++e) {
    const ParamSchedule& hi = kParamSchedules[e];
    expect_same_path(hi, d, e);
    EXPECT_GE(hi.final_newton_steps, d.final_newton_steps) << e;
    EXPECT_LE(hi.final_tolerance, d.final_tolerance) << e;
    EXPECT_GT(hi.second_path_growth, 1.0) << e;
    if (e == 3) continue;
    const ParamSchedule& lo = kParamSchedules[e - 1];
    EXPECT_EQ(hi.final_newton_steps, lo.final_newton_steps) << e;
    EXPECT_EQ(hi.final_tolerance, lo.final_tolerance) << e;
    EXPECT_EQ(lo.final_pass_threshold, 1.0) << e << ": only the last row may end with a pass";
  }
}

// A second path runs from the base again: its levels follow the first path's, each path
// reaching the input's #V, and its Newton steps count in the run's; the polish is the last
// level. The kept map is the better one: at least the first path's alone.
TEST(Parametrize, SecondPathAndPolishAreRecorded) {
  const Mesh m = ellipsoid_5k();
  ParamSchedule one = param_schedule(3);
  one.second_path_growth = 0.0;
  ParamSchedule two = param_schedule(3);
  const SphereParamResult a = parametrize_sphere(m, {.threads = 1, .schedule = one});
  const SphereParamResult b = parametrize_sphere(m, {.threads = 1, .schedule = two});
  const SphereParamResult c = parametrize_sphere(m, {.effort = 4, .threads = 1});
  expect_embedding(m, b);
  expect_embedding(m, c);
  const auto at_full = [&](const SphereParamResult& r) {
    int n = 0;
    for (const SphereParamLevel& l : r.levels) n += l.vertices == m.n_vertices() ? 1 : 0;
    return n;
  };
  EXPECT_EQ(at_full(a), 1);  // the final level
  EXPECT_EQ(at_full(b), 2);  // the final levels of both paths
  EXPECT_EQ(at_full(c), 3);  // ... and the polish
  EXPECT_GT(c.levels.back().newton_iterations, 0);
  int sum = 0;
  for (const SphereParamLevel& l : b.levels) sum += l.newton_iterations;
  EXPECT_EQ(sum, b.global_newton_iterations);
  EXPECT_GT(b.global_newton_iterations, a.global_newton_iterations);
  EXPECT_GE(b.stretch_efficiency, a.stretch_efficiency);
  EXPECT_GE(c.stretch_efficiency, b.stretch_efficiency - 1e-9);
  two.second_path_growth = 1.0;
  EXPECT_THROW(parametrize_sphere(m, {.threads = 1, .schedule = two}), Error);
}

// A schedule passed explicitly is the whole schedule: the effort's own row gives the effort's
// map, bit for bit, and another row changes it.
TEST(Parametrize, ExplicitScheduleReplacesTheEffortsRow) {
  const Mesh m = shapes::icosphere(3);
  SphereParamOptions o{.effort = 1, .threads = 1};
  const SphereParamResult a = parametrize_sphere(m, o);
  o.schedule = param_schedule(1);
  o.effort = 4;  // ignored
  const SphereParamResult b = parametrize_sphere(m, o);
  o.schedule->final_newton_steps = 0;
  const SphereParamResult c = parametrize_sphere(m, o);
  ASSERT_EQ(a.sphere_points.size(), b.sphere_points.size());
  for (std::size_t v = 0; v < a.sphere_points.size(); ++v)
    ASSERT_EQ(a.sphere_points[v], b.sphere_points[v]) << v;
  EXPECT_EQ(c.levels.back().newton_iterations, 0);
  EXPECT_GT(a.levels.back().newton_iterations, 0);
  o.schedule->level_growth = 1.0;
  EXPECT_THROW(parametrize_sphere(m, o), Error);
}

TEST(Parametrize, RejectsBadInput) {
  EXPECT_THROW(parametrize_sphere(shapes::torus(12, 8)), Error);
  EXPECT_THROW(parametrize_sphere(shapes::open_cone(8)), Error);
  EXPECT_THROW(parametrize_sphere(shapes::icosahedron(), {.effort = 6}), Error);
  try {
    parametrize_sphere(shapes::icosahedron(), {.effort = -1});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("effort"), std::string::npos);
  }
}

TEST(Parametrize, CancelThrows) {
  const Mesh m = shapes::icosphere(2);
  EXPECT_THROW(parametrize_sphere(m, {}, [](std::string_view, double) { return false; }), Error);
}

// The reference implementation's default effort reaches 0.433 on the cow; ours must too
// (measured 0.4341).
TEST(Parametrize, CowDefaultEffortBeatsReference) {
  GLOBE_REQUIRE_SHARED_MODELS();
  const Mesh m = read_mesh(test::shared_models_dir() / "cow.obj");
  const SphereParamResult r = parametrize_sphere(m);
  expect_embedding(m, r);
  EXPECT_GE(r.stretch_efficiency, 0.433);
}

// Small shipped models at effort 0 (embedding on every one, including camel's and max-planck's
// slivers); thresholds are measured values minus a margin.
struct ModelCase {
  const char* file;
  double min_efficiency;
};

class ShippedModel : public ::testing::TestWithParam<ModelCase> {};

TEST_P(ShippedModel, EmbeddingAndEfficiency) {
  GLOBE_REQUIRE_SHARED_MODELS();
  const ModelCase c = GetParam();
  const Mesh m = read_mesh(test::shared_models_dir() / c.file);
  const SphereParamResult r = parametrize_sphere(m, {.effort = 0});
  expect_embedding(m, r);
  EXPECT_GE(r.stretch_efficiency, c.min_efficiency) << c.file;
}

INSTANTIATE_TEST_SUITE_P(Small, ShippedModel,
                         ::testing::Values(ModelCase{"knight.obj", 0.15},
                                           ModelCase{"cow.obj", 0.28}, ModelCase{"spot.obj", 0.5},
                                           ModelCase{"bunny-7k.obj", 0.65},
                                           ModelCase{"dinosaur-4k.obj", 0.24},
                                           ModelCase{"camel.obj", 0.24},
                                           ModelCase{"max-planck.obj", 0.3}),
                         [](const auto& info) {
                           std::string n = info.param.file;
                           n = n.substr(0, n.find('.'));
                           for (char& ch : n)
                             if (ch == '-') ch = '_';
                           return n;
                         });

}  // namespace
}  // namespace globe
