#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <vector>

#include "globe/core/error.h"
#include "globe/mesh/shapes.h"
#include "globe/metrics/compare.h"
#include "globe/metrics/stretch_dm.h"

namespace globe {
namespace {

Mesh triangle(double z) {
  Mesh m;
  m.positions = {Vec3(0, 0, z), Vec3(1, 0, z), Vec3(0, 1, z)};
  m.faces = {Face{0, 1, 2}};
  m.name = "triangle";
  return m;
}

TEST(Compare, IdenticalMeshesHaveZeroDistanceAndHugePsnr) {
  const Mesh m = shapes::icosphere(2);
  const CompareResult r = compare_meshes(m, m, {.samples = 20000});
  EXPECT_LT(r.rms_symmetric, 1e-12);
  EXPECT_LT(r.hausdorff, 1e-12);
  EXPECT_GT(r.psnr_db, 200.0);  // only rounding error is left
  EXPECT_EQ(r.samples, 20000);  // the budget (each side draws ≤ 20000 + #F)
  EXPECT_NEAR(r.bbox_diagonal, bbox_diagonal(m), 1e-15);
}

// Each face weighs exactly its area share (issue 6: the statistics must be continuous in the
// geometry, or a translated input's PSNR differs). A: a triangle on the plane B and an equal one
// 1 above it; 3 samples give each a share of 1.5, so the mean squared distance is 1.5 / 3. Integer
// counts by cumulative rounding drew 1 and 2 samples instead: 2/3.
TEST(Compare, EachFaceWeighsItsAreaShare) {
  Mesh a;
  a.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0),
                 Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(0, 1, 1)};
  a.faces = {Face{0, 1, 2}, Face{3, 4, 5}};
  Mesh b;
  b.positions = {Vec3(-5, -5, 0), Vec3(5, -5, 0), Vec3(5, 5, 0), Vec3(-5, 5, 0)};
  b.faces = {Face{0, 1, 2}, Face{0, 2, 3}};
  const SurfaceDistance d = surface_distance(a, b, {.samples = 3});
  EXPECT_NEAR(d.rms, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(d.mean, 0.5, 1e-12);
  EXPECT_EQ(d.samples, 4);  // 2 per face, the second of each weighing 1/2
}

TEST(Compare, OffsetTriangleIsAtExactlyTheOffsetDistance) {
  const Mesh a = triangle(0.0), b = triangle(0.25);
  const CompareResult r = compare_meshes(a, b, {.samples = 5000});
  EXPECT_NEAR(r.rms_a_to_b, 0.25, 1e-12);
  EXPECT_NEAR(r.rms_b_to_a, 0.25, 1e-12);
  EXPECT_NEAR(r.rms_symmetric, 0.25, 1e-12);
  EXPECT_NEAR(r.hausdorff, 0.25, 1e-12);
  EXPECT_NEAR(r.psnr_db, 20.0 * std::log10(std::sqrt(2.0) / 0.25), 1e-9);
}

TEST(Compare, OneSidedDistancesDifferForASubset) {
  // B is the lower-left quarter of A: every sample of B lies on A (distance 0), but samples of A
  // far from B are not on B. The max distance of A to B is the far corner's, sqrt(2)/2 * ... > 0.
  Mesh a = triangle(0.0);
  Mesh b;
  b.positions = {Vec3(0, 0, 0), Vec3(0.5, 0, 0), Vec3(0, 0.5, 0)};
  b.faces = {Face{0, 1, 2}};
  const CompareResult r = compare_meshes(a, b, {.samples = 20000});
  EXPECT_LT(r.rms_b_to_a, 1e-12);
  EXPECT_GT(r.rms_a_to_b, 0.05);
  // The farthest point of A from B is (1,0) or (0,1): distance 0.5.
  EXPECT_LE(r.hausdorff, 0.5 + 1e-12);
  EXPECT_GT(r.hausdorff, 0.45);
}

TEST(Compare, ScaledSphereDistanceMatchesTheScale) {
  const Mesh a = shapes::icosphere(4);
  Mesh b = a;
  for (Vec3& p : b.positions) p *= 1.01;
  const CompareResult r = compare_meshes(a, b, {.samples = 100000});
  // Parallel faces 0.01·(distance of the face from the centre) apart: close to 0.01.
  EXPECT_NEAR(r.rms_a_to_b, 0.01, 5e-4);
  EXPECT_NEAR(r.rms_b_to_a, 0.01, 5e-4);
}

TEST(Compare, DeterministicForASeedWhateverTheThreadCount) {
  const Mesh a = shapes::icosphere(3);
  Mesh b = shapes::icosphere(2);
  for (Vec3& p : b.positions) p.x() *= 1.2;
  const CompareResult r1 = compare_meshes(a, b, {.samples = 50000, .seed = 7});
  CompareResult r2;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    r2 = compare_meshes(a, b, {.samples = 50000, .seed = 7});
  }
  EXPECT_EQ(r1.rms_a_to_b, r2.rms_a_to_b);
  EXPECT_EQ(r1.rms_b_to_a, r2.rms_b_to_a);
  EXPECT_EQ(r1.hausdorff, r2.hausdorff);
  const CompareResult r3 = compare_meshes(a, b, {.samples = 50000, .seed = 8});
  EXPECT_NE(r1.rms_a_to_b, r3.rms_a_to_b);
  EXPECT_NEAR(r1.rms_a_to_b, r3.rms_a_to_b, 0.05 * r1.rms_a_to_b);
}

TEST(Compare, RejectsBadInput) {
  const Mesh a = triangle(0.0);
  EXPECT_THROW(compare_meshes(a, a, {.samples = 0}), Error);
  Mesh empty;
  EXPECT_THROW(compare_meshes(a, empty), Error);
  Mesh bad = a;
  bad.faces[0][2] = 9;
  try {
    compare_meshes(a, bad, {.samples = 10});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("vertex index 9"), std::string::npos) << e.what();
  }
}

std::vector<Vec3> flat_grid(int n, std::vector<Face>& faces) {
  std::vector<Vec3> pts;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) pts.emplace_back(double(i) / n, double(j) / n, 0.0);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      Index a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      faces.push_back({a, b, d});
      faces.push_back({a, d, c});
    }
  return pts;
}

TEST(StretchDm, SimilarityHasEfficiencyOne) {
  std::vector<Face> faces;
  const std::vector<Vec3> dom = flat_grid(6, faces);
  std::vector<Vec3> surf;
  const Mat3 rot = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  for (const Vec3& p : dom) surf.push_back(3.0 * (rot * p) + Vec3(1, 2, 3));
  const StretchDmResult r = stretch_efficiency_dm(dom, surf, faces);
  EXPECT_NEAR(r.efficiency, 1.0, 1e-12);
  EXPECT_NEAR(r.l2_stretch, 3.0, 1e-12);
  EXPECT_NEAR(r.domain_area, 1.0, 1e-12);
  EXPECT_NEAR(r.surface_area, 9.0, 1e-10);
  EXPECT_EQ(r.triangles, 72);
}

TEST(StretchDm, AnisotropicScalingLosesEfficiency) {
  std::vector<Face> faces;
  const std::vector<Vec3> dom = flat_grid(4, faces);
  std::vector<Vec3> surf;
  for (const Vec3& p : dom) surf.emplace_back(2.0 * p.x(), p.y(), p.z());
  // Γ = 2, γ = 1: L² = (4 + 1)/2, A_M/A_D = 2 → efficiency 0.8.
  EXPECT_NEAR(stretch_efficiency_dm(dom, surf, faces).efficiency, 0.8, 1e-12);
}

TEST(StretchDm, NonUniformSamplingOfAPolyhedronIsLessEfficient) {
  // Domain = octahedron faces in 3D; surface = same points pushed to the sphere: efficiency < 1,
  // still well above 0.5 (the paper's gnomonic octahedron is 0.893 in the other direction).
  Mesh octa = shapes::octahedron();
  std::vector<Vec3> dom(octa.positions.begin(), octa.positions.end());
  std::vector<Face> faces;
  std::vector<Vec3> surf;
  const int n = 16;
  for (const Face& f : octa.faces) {
    const Index base = static_cast<Index>(surf.size());
    std::vector<Vec3> local;
    auto id = [&](int i, int j) { return base + j * (n + 1) + i; };
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        const int ii = std::min(i, n - j);  // points outside the triangle collapse (unused)
        const Vec3 p = octa.positions[f[0]] +
                       (double(ii) / n) * (octa.positions[f[1]] - octa.positions[f[0]]) +
                       (double(j) / n) * (octa.positions[f[2]] - octa.positions[f[0]]);
        local.push_back(p);
      }
    for (const Vec3& p : local) surf.push_back(p.normalized());
    dom.resize(surf.size());
    for (std::size_t k = 0; k < local.size(); ++k) dom[base + k] = local[k];
    for (int j = 0; j < n; ++j)
      for (int i = 0; i + j < n; ++i) {
        faces.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
        if (i + j + 1 < n) faces.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      }
  }
  const StretchDmResult r = stretch_efficiency_dm(dom, surf, faces);
  EXPECT_LT(r.efficiency, 0.99);
  EXPECT_GT(r.efficiency, 0.8);
  EXPECT_NEAR(r.domain_area, 8 * std::sqrt(3.0) / 4 * 2, 1e-9);  // 8 faces of edge sqrt(2)
}

TEST(StretchDm, RejectsMismatchedArrays) {
  std::vector<Vec3> a(3), b(2);
  std::vector<Face> f{{0, 1, 2}};
  EXPECT_THROW(stretch_efficiency_dm(a, b, f), Error);
  std::vector<Vec3> c(3);
  std::vector<Face> g{{0, 1, 5}};
  EXPECT_THROW(stretch_efficiency_dm(a, c, g), Error);
}

}  // namespace
}  // namespace globe
