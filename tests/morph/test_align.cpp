// Rigid alignment of sphere maps: a surface against a randomly rotated copy of its own map must
// give back the rotation; the residual is compared with random rotations measured here.
#include <gtest/gtest.h>

#include "globe/core/error.h"
#include "globe/core/random.h"
#include "globe/morph/align.h"
#include "morph_fixtures.h"

namespace globe {
namespace {

Eigen::Quaterniond random_rotation(SplitMix& rng) {
  // Shoemake's uniform quaternion.
  const double u1 = rng.uniform(), u2 = 2 * kPi * rng.uniform(), u3 = 2 * kPi * rng.uniform();
  return Eigen::Quaterniond(std::sqrt(1 - u1) * std::sin(u2), std::sqrt(1 - u1) * std::cos(u2),
                            std::sqrt(u1) * std::sin(u3), std::sqrt(u1) * std::cos(u3));
}

TEST(Align, UniformRotationsCoverSO3) {
  const auto q = uniform_rotations(2000);
  ASSERT_EQ(q.size(), 2000u);
  // Every random rotation has a set member within 0.35 rad (mean spacing ~0.2 rad).
  SplitMix rng{7};
  double worst = 0.0;
  for (int t = 0; t < 200; ++t) {
    const Eigen::Quaterniond r = random_rotation(rng);
    double best = 10.0;
    for (const auto& p : q) best = std::min(best, p.angularDistance(r));
    worst = std::max(worst, best);
  }
  EXPECT_LT(worst, 0.35);
  for (const auto& p : q) EXPECT_NEAR(p.norm(), 1.0, 1e-12);
  EXPECT_THROW(uniform_rotations(0), Error);
}

TEST(Align, RecoversTheRotationOfARotatedCopyOfItsOwnMap) {
  const Mesh mesh = test::bumpy_shape(4);
  const std::vector<Vec3> map = test::radial_map(mesh);
  SplitMix rng{2026};
  const SphereMapSurface a(mesh, map);
  for (int trial = 0; trial < 2; ++trial) {
    Eigen::Quaterniond q = random_rotation(rng);
    if (q.w() < 0) q.coeffs() = -q.coeffs();
    // b's map is a's turned by Qᵀ: b(Qᵀ s) = a(s), so the answer is R = Qᵀ.
    const std::vector<Vec3> rotated = rotate_sphere_points(map, q);
    const SphereMapSurface b(mesh, rotated);
    const AlignResult r = align_sphere_maps(a, b);
    EXPECT_LT(r.rotation.angularDistance(q.conjugate()), 1e-6)
        << "trial " << trial << ": residual " << r.residual;
    EXPECT_LT(r.residual, 1e-12);
    EXPECT_GT(r.residual_identity, 1e-3);
  }
}

TEST(Align, RotatingBackGivesTheMapsThatCorrespond) {
  const Mesh m0 = test::bumpy_shape(3, 0);
  const Mesh m1 = test::bumpy_shape(3, 1);
  const SphereMapSurface a(m0, test::radial_map(m0));
  SplitMix rng{5};
  const Eigen::Quaterniond q = random_rotation(rng);
  const std::vector<Vec3> turned = rotate_sphere_points(test::radial_map(m1), q);
  const SphereMapSurface b(m1, turned);
  const AlignResult r = align_sphere_maps(a, b);
  // The unrotated pair is the natural correspondence; the alignment must do at least as well.
  const SphereMapSurface b0(m1, test::radial_map(m1));
  const auto samples = fibonacci_sphere(4096);
  EXPECT_LE(r.residual, alignment_residual(a, b0, Mat3::Identity(), samples) * (1 + 1e-9));
  const std::vector<Vec3> back = rotate_sphere_points(turned, r.rotation);
  const SphereMapSurface aligned(m1, back);
  EXPECT_NEAR(alignment_residual(a, aligned, Mat3::Identity(), samples,
                                 r.surface_rotation.toRotationMatrix()),
              r.residual, 1e-9);
}

TEST(Align, RecoversTheTurnInSpaceOfARotatedCopy) {
  // b is a turned in space by P, with its map turned by q: the answer is R = qᵀ and Q = Pᵀ
  // (a(s) = Q b(R s)); without rotate_surfaces the residual stays far from 0.
  const Mesh mesh = test::bumpy_shape(4);
  const std::vector<Vec3> map = test::radial_map(mesh);
  SplitMix rng{99};
  Eigen::Quaterniond q = random_rotation(rng), P = random_rotation(rng);
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  if (P.w() < 0) P.coeffs() = -P.coeffs();
  Mesh turned = mesh;
  for (Vec3& p : turned.positions) p = P * p;
  const SphereMapSurface a(mesh, map);
  const SphereMapSurface b(turned, rotate_sphere_points(map, q));
  const AlignResult r = align_sphere_maps(a, b);
  EXPECT_LT(r.rotation.angularDistance(q.conjugate()), 1e-6) << "residual " << r.residual;
  EXPECT_LT(r.surface_rotation.angularDistance(P.conjugate()), 1e-6);
  EXPECT_LT(r.residual, 1e-12);
  AlignOptions fixed;
  fixed.rotate_surfaces = false;
  EXPECT_GT(align_sphere_maps(a, b, fixed).residual, 1e-3);
}

}  // namespace
}  // namespace globe
