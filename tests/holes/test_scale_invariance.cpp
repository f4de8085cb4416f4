// Results must not depend on the input's units or placement (issue 6): a model scaled by 1e-6 or
// 1e6, or translated by 1e6, should give the same stretch efficiency and PSNR to 1e-6.
//
// Scaling by a power of two is bit-exact (no absolute epsilon anywhere in PM +
// parametrization) and the progressive mesh is the same under any scale or translation. Beyond
// that, copies agree only where they reach the same minimum: the unconverged levels let
// ulp-level differences grow until a decision (healing order, line search) flips. So the tight
// bounds are asserted where they hold (knight at the default effort and at effort 5,
// `reproducible` on bunny-7k and spot) and loose ones
// elsewhere; per-model spreads are in docs/robustness.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "globe/mesh/io.h"
#include "globe/mesh/shapes.h"
#include "globe/remesh/remesh.h"
#include "globe/sphere/parametrize.h"
#include "support/fixtures.h"

namespace globe {
namespace {

Mesh transformed(const Mesh& in, double scale, const Vec3& offset) {
  Mesh out = in;
  for (Vec3& p : out.positions) p = scale * p + offset;
  return out;
}

SphereParamOptions one_thread(int effort) {
  SphereParamOptions o;
  o.effort = effort;
  o.threads = 1;
  return o;
}

double efficiency(const Mesh& mesh, int effort = 0) {
  return parametrize_sphere(mesh, one_thread(effort)).stretch_efficiency;
}

Mesh ellipsoid() {
  Mesh m = shapes::icosphere(3);
  for (Vec3& p : m.positions) p = Vec3(2.0 * p.x(), p.y(), 0.5 * p.z()) + Vec3(0.3, 0.1, 0.2);
  m.name = "ellipsoid";
  return m;
}

struct Case {
  const char* what;
  double scale;
  Vec3 offset;
};
const Case kIssueCases[] = {{"scaled by 1e-6", 1e-6, Vec3::Zero()},
                            {"scaled by 1e6", 1e6, Vec3::Zero()},
                            {"translated by 1e6", 1.0, Vec3(1e6, 1e6, 1e6)},
                            {"scaled by 1e6, translated by 1e6", 1e6, Vec3(1e6, -1e6, 1e6)}};

// Parametrizes `base` and its four kIssueCases copies with `o` and expects the copies'
// efficiencies within `tolerance` of the original's, which it returns.
double expect_copies_agree(const Mesh& base, const SphereParamOptions& o, double tolerance) {
  const double reference = parametrize_sphere(base, o).stretch_efficiency;
  EXPECT_TRUE(std::isfinite(reference));
  for (const Case& c : kIssueCases)
    EXPECT_NEAR(parametrize_sphere(transformed(base, c.scale, c.offset), o).stretch_efficiency,
                reference, tolerance)
        << base.name << " " << c.what;
  return reference;
}

TEST(ScaleInvariance, PowerOfTwoScalingIsBitExact) {
  const Mesh m = ellipsoid();
  const double reference = efficiency(m);
  EXPECT_EQ(efficiency(transformed(m, std::ldexp(1.0, -20), Vec3::Zero())), reference);
  EXPECT_EQ(efficiency(transformed(m, std::ldexp(1.0, 20), Vec3::Zero())), reference);
}

void expect_close_scaled(const Mesh& base, double tolerance) {
  const double reference = efficiency(base);
  for (double scale : {1e-6, 1e6})
    EXPECT_NEAR(efficiency(transformed(base, scale, Vec3::Zero())), reference, tolerance)
        << base.name << " scaled by " << scale;
}

// Loose bounds that catch gross scale bugs (today's optimizer is far inside them:
// docs/robustness.md).
TEST(ScaleInvariance, KnightScaledAgreesWithin5e2) {
  GLOBE_REQUIRE_SHARED_MODELS();
  expect_close_scaled(read_mesh(test::shared_models_dir() / "knight.obj"), 5e-2);
}

TEST(ScaleInvariance, EllipsoidAgreesWithin1e2) {
  expect_copies_agree(ellipsoid(), one_thread(0), 1e-2);
}

// Knight translated by (1e6, 1e6, 1e6) at effort 0: the rounding of the far coordinates must
// stay a small perturbation (an early optimizer gave 0.031 instead of 0.272).
TEST(ScaleInvariance, KnightTranslatedBy1e6AgreesWithin5e2) {
  GLOBE_REQUIRE_SHARED_MODELS();
  const Mesh knight = read_mesh(test::shared_models_dir() / "knight.obj");
  EXPECT_NEAR(efficiency(transformed(knight, 1.0, Vec3(1e6, 1e6, 1e6))), efficiency(knight), 5e-2);
}

// Cow scaled by 1e6 at the default effort: the final level used to stop after 7 steps, on a
// step backtracked to t = 1/8 whose gain was below the tolerance while the Newton decrement was
// still 1.4 %, giving 0.411 instead of 0.436. Since the stopping rule ignores short steps, 0.4346.
TEST(ScaleInvariance, CowScaledBy1e6ConvergesLikeTheOriginal) {
  GLOBE_REQUIRE_SHARED_MODELS();
  const Mesh cow = read_mesh(test::shared_models_dir() / "cow.obj");
  const int default_effort = SphereParamOptions{}.effort;
  EXPECT_NEAR(efficiency(transformed(cow, 1e6, Vec3::Zero()), default_effort),
              efficiency(cow, default_effort), 3e-3);
}

// Issue 6's requirement, at the most thorough effort: the progressive mesh is the same under
// scaling and translation (costs compared at 16 bits) and the final level converges to 1e-6, so
// the four copies agree to 6e-10 (measured). At the default effort they agree only to about its
// final tolerance, 2e-4 (docs/robustness.md).
TEST(ScaleInvariance, KnightAgreesTo1e6AtEffort5) {
  GLOBE_REQUIRE_SHARED_MODELS();
  expect_copies_agree(read_mesh(test::shared_models_dir() / "knight.obj"), one_thread(5), 1e-6);
}

// At the default effort the final level's projected steps end linearly, at a gain of 2e-4, so
// the copies agree only to about that where they reach the same minimum (docs/robustness.md);
// the 1e-6 of issue 6 is the job of effort 5 and of `reproducible` (the tests below). 1e-4 still
// rejects a copy that reaches another of the knight's minima (1.3e-3 apart).
TEST(ScaleInvariance, KnightDefaultEffortAgreesTo1e4) {
  GLOBE_REQUIRE_SHARED_MODELS();
  expect_copies_agree(read_mesh(test::shared_models_dir() / "knight.obj"),
                      one_thread(SphereParamOptions{}.effort), 1e-4);
}

// One cap face of this copy had a corner 1.7e-4 from flipping (its chords 0.16-0.33), where the
// face energy has a pole. The Newton gradient's finite-difference step of 1e-4 × the chord went a
// tenth of the way there, and the gradient came out 1.6 % wrong. The final level then stopped
// after 6 steps, because no step length lowered the energy along the predicted descent (0.409,
// against 0.434-0.437 for every other copy). The step is now also short of the flip.
TEST(ScaleInvariance, CowFarFromTheOriginIsNotStoppedByAWrongGradient) {
  GLOBE_REQUIRE_SHARED_MODELS();
  const Mesh cow = read_mesh(test::shared_models_dir() / "cow.obj");
  EXPECT_GT(
      efficiency(transformed(cow, 1.0, Vec3(-12345.678, 1.0, 2.0)), SphereParamOptions{}.effort),
      0.43);
}

// SphereParamOptions::reproducible: the final level's projected steps run to a gain of 1e-6,
// then exact Newton steps polish it to the minimum. At the default effort bunny-7k's copies
// spread ~1e-6; reproducible ones agree to ~1e-10 and the spot's (data/) to ~1e-11, with higher
// efficiencies. 2e-9 rejects the projected steps without the polish. Not every model's copies
// reach one minimum (cow, horse: docs/robustness.md), so these two are the ones tested.
TEST(ScaleInvariance, Bunny7kAndSpotReproducibleAgreeTo2e9) {
  GLOBE_REQUIRE_SHARED_MODELS();
  SphereParamOptions o = one_thread(SphereParamOptions{}.effort);
  o.reproducible = true;
  for (const auto& path :
       {test::shared_models_dir() / "bunny-7k.obj", test::data_dir() / "spot.obj"}) {
    const Mesh m = read_mesh(path);
    EXPECT_GT(expect_copies_agree(m, o, 2e-9), efficiency(m, SphereParamOptions{}.effort)) << path;
  }
}

}  // namespace
}  // namespace globe

namespace globe {
namespace {

// The whole pipeline, as issue 6 states it: the octahedral n = 128 remesh of the knight's copies,
// each parametrized with `reproducible`, has the same PSNR to 1e-6 dB (measured: within 1.1e-7
// dB, the translated copy furthest; without the polish the translated copy was 6.7e-3 dB off, and
// at the default effort the copies spread 3.3e-3 dB).
TEST(ScaleInvariance, KnightReproduciblePsnrAgreesTo1e6) {
  GLOBE_REQUIRE_SHARED_MODELS();
  const Mesh knight = read_mesh(test::shared_models_dir() / "knight.obj");
  SphereParamOptions po = one_thread(SphereParamOptions{}.effort);
  po.reproducible = true;
  auto psnr = [&](const Mesh& m) {
    const auto param = parametrize_sphere(m, po);
    return remesh_geometry_image(m, param.sphere_points, RemeshOptions{}).accuracy.psnr_db;
  };
  const double reference = psnr(knight);
  ASSERT_GT(reference, 70.0);
  for (const Case& c : kIssueCases)
    EXPECT_NEAR(psnr(transformed(knight, c.scale, c.offset)), reference, 1e-6) << c.what;
}

// The knight (../shared/models) and its effort-0 parametrization, for the remesh-stage tests.
struct ParametrizedMesh {
  Mesh mesh;
  std::vector<Vec3> sphere;
};
ParametrizedMesh knight_at_effort_0() {
  Mesh knight = read_mesh(test::shared_models_dir() / "knight.obj");
  std::vector<Vec3> sphere = parametrize_sphere(knight, one_thread(0)).sphere_points;
  return {std::move(knight), std::move(sphere)};
}

// The remesh stage alone: with the same parametrization, scaling and translating the input must
// not change PSNR (relative to the bounding-box diagonal) or the D→M stretch efficiency.
TEST(ScaleInvariance, RemeshPsnrIsInvariantForAFixedParametrization) {
  GLOBE_REQUIRE_SHARED_MODELS();
  const auto [knight, sphere] = knight_at_effort_0();
  RemeshOptions ro;
  ro.n = 32;
  const auto reference = remesh_geometry_image(knight, sphere, ro);
  ASSERT_GT(reference.accuracy.psnr_db, 20.0);
  for (const Case& c : kIssueCases) {
    const auto r = remesh_geometry_image(transformed(knight, c.scale, c.offset), sphere, ro);
    EXPECT_NEAR(r.accuracy.psnr_db, reference.accuracy.psnr_db, 1e-6) << c.what;
    EXPECT_NEAR(r.stretch_dm.efficiency, reference.stretch_dm.efficiency, 1e-6) << c.what;
  }
}

// ... and the remesh's PSNR is continuous in the parametrization: the knight's map moved by
// ~1e-7 changes it by 3.9e-6 dB (measured; 3.9e-5 at 1e-6, so about linearly). With integer
// per-face sample counts in compare the remesh's areas, changing in the last bits, moved samples
// between faces: 3.7e-4 dB here, and 5.5e-5 dB for two copies' maps 3.4e-9 apart.
TEST(ScaleInvariance, RemeshPsnrIsContinuousInTheParametrization) {
  GLOBE_REQUIRE_SHARED_MODELS();
  const auto [knight, sphere] = knight_at_effort_0();
  std::vector<Vec3> moved = sphere;
  for (std::size_t v = 0; v < moved.size(); ++v) {
    const double k = static_cast<double>(v);
    moved[v] =
        (moved[v] + 1e-7 * Vec3(std::sin(k), std::cos(3.0 * k), std::sin(7.0 * k))).normalized();
  }
  const double a = remesh_geometry_image(knight, sphere, {}).accuracy.psnr_db;
  const double b = remesh_geometry_image(knight, moved, {}).accuracy.psnr_db;
  std::printf("PSNR %.10f, moved map %.10f\n", a, b);
  EXPECT_NEAR(a, b, 2e-5);
}

}  // namespace
}  // namespace globe
