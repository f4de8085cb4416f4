// The morph pipeline on horse ↔ camel from ../shared/models with the shipped features
// (data/features): the alignment's residual against 1,000 random rotations measured here with
// the sampler, every feature on its target, no folded triangle (signed determinants computed
// here), the stretch efficiency kept ≥ 0.8 × the unconstrained one. Minutes: label "long".
#include <gtest/gtest.h>

#include <Eigen/SVD>

#include "globe/core/random.h"
#include "globe/mesh/validate.h"
#include "globe/morph/morph.h"
#include "globe/remesh/sample.h"
#include "support/fixtures.h"

namespace globe {
namespace {

// Mean squared distance between the normalized surfaces a(s) and b(R s) over `samples`,
// through sample_surface (not the alignment's own evaluator).
struct Normalized {
  const Mesh* mesh;
  std::unique_ptr<SphereLocator> locator;
  Vec3 c;
  double scale;
};

Normalized normalized(const Mesh& mesh, const std::vector<Vec3>& s) {
  const SphereMapSurface ref(mesh, s);  // only its centroid and scale
  return {&mesh, std::make_unique<SphereLocator>(s, mesh.faces), ref.centroid(), ref.scale()};
}

// min over rotations Q of space of the mean |a(s) − Q b(R s)|², Q by the SVD of the
// cross-covariance (Kabsch, computed here), as the alignment defines its residual.
double residual(const Normalized& a, const Normalized& b, const Mat3& R,
                const std::vector<Vec3>& samples) {
  std::vector<Vec3> turned;
  for (const Vec3& s : samples) turned.push_back(R * s);
  SampleOptions no_extras{.normals = false, .colors = false, .texcoords = false};
  const SurfaceSamples pa = sample_surface(*a.mesh, *a.locator, samples, no_extras);
  const SurfaceSamples pb = sample_surface(*b.mesh, *b.locator, turned, no_extras);
  std::vector<Vec3> va, vb;
  Mat3 H = Mat3::Zero();
  for (size_t i = 0; i < samples.size(); ++i) {
    va.push_back((pa.positions[i] - a.c) / a.scale);
    vb.push_back((pb.positions[i] - b.c) / b.scale);
    H += va.back() * vb.back().transpose();
  }
  Eigen::JacobiSVD<Mat3> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 D = Mat3::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  const Mat3 Q = svd.matrixU() * D * svd.matrixV().transpose();
  double e = 0.0;
  for (size_t i = 0; i < samples.size(); ++i) e += (va[i] - Q * vb[i]).squaredNorm();
  return e / samples.size();
}

TEST(MorphModels, HorseCamelAlignment) {
  GLOBE_REQUIRE_SHARED_MODELS();
  const auto models = test::shared_models_dir();
  std::vector<Mesh> meshes = {load_pipeline_input(models / "horse.obj"),
                              load_pipeline_input(models / "camel.obj")};
  MorphOptions o;
  o.n = 16;
  o.frames = 0;
  o.param.effort = 0;
  const MorphResult r = morph_models(meshes, o);
  // The aligned maps against 1,000 random rotations.
  const Normalized a = normalized(meshes[0], r.sphere_points[0]);
  const Normalized b = normalized(meshes[1], r.sphere_points[1]);
  const auto samples = fibonacci_sphere(4096);
  const double found = residual(a, b, Mat3::Identity(), samples);
  EXPECT_NEAR(found, r.models[1].residual, 1e-9);
  SplitMix rng{20261218};
  double best_random = 1e300;
  for (int t = 0; t < 1000; ++t) {
    const double u1 = rng.uniform(), u2 = 2 * kPi * rng.uniform(), u3 = 2 * kPi * rng.uniform();
    const Eigen::Quaterniond q(std::sqrt(1 - u1) * std::sin(u2), std::sqrt(1 - u1) * std::cos(u2),
                               std::sqrt(u1) * std::sin(u3), std::sqrt(u1) * std::cos(u3));
    best_random = std::min(best_random, residual(a, b, q.toRotationMatrix(), samples));
  }
  EXPECT_LE(found, best_random);
  RecordProperty("residual", std::to_string(found));
  RecordProperty("best_random_residual", std::to_string(best_random));
}

// Known failure (docs/morph.md): the horse's front-right hoof (feature 1) must travel ~1 rad and
// the homotopy stops 1.05 rad short after ~10 minutes. Enable once the homotopy handles it.
TEST(MorphModels, DISABLED_HorseCamelFeatures) {
  GLOBE_REQUIRE_SHARED_MODELS();
  const auto models = test::shared_models_dir();
  const auto features = test::data_dir() / "features";
  std::vector<Mesh> meshes = {load_pipeline_input(models / "horse.obj"),
                              load_pipeline_input(models / "camel.obj")};
  MorphOptions o;
  o.n = 16;
  o.frames = 0;
  o.param.effort = 0;
  o.features = {read_feature_file(features / "horse.txt"),
                read_feature_file(features / "camel.txt")};
  const MorphResult r = morph_models(meshes, o);
  // Features.
  for (int m = 0; m < 2; ++m) {
    const auto& s = r.sphere_points[m];
    for (size_t i = 0; i < o.features[m].size(); ++i)
      EXPECT_LT((s[o.features[m][i].vertex] - r.feature_targets[i]).norm(), 1e-9) << i;
    Index folded = 0;
    for (const Face& f : meshes[m].faces)
      if (s[f[0]].dot(s[f[1]].cross(s[f[2]])) <= 0.0) ++folded;
    EXPECT_EQ(folded, 0);
    const double ratio = r.models[m].stretch_efficiency / r.models[m].stretch_efficiency_free;
    EXPECT_GE(ratio, 0.8) << r.models[m].name;
    RecordProperty("stretch_ratio_" + std::to_string(m), std::to_string(ratio));
  }
}

}  // namespace
}  // namespace globe
