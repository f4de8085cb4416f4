// Feature constraints through the coarse-to-fine scheme (sphere/constrain.h) and pin files
// (globe param / globe remesh --pin): the features survive the progressive mesh's
// simplification, pins land exactly, the map stays an embedding (orientations computed here),
// the common targets undo rotations, and bad pin files get one exact line.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <fstream>

#include "globe/core/error.h"
#include "globe/mesh/io.h"
#include "globe/morph/features.h"
#include "globe/pm/progressive_mesh.h"
#include "globe/sphere/param_job.h"
#include "morph_fixtures.h"
#include "support/fixtures.h"

namespace globe {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

Index folded(const Mesh& m, const std::vector<Vec3>& s) {
  Index n = 0;
  for (const Face& f : m.faces)
    if (s[f[0]].dot(s[f[1]].cross(s[f[2]])) <= 0.0) ++n;
  return n;
}

TEST(ProtectedVertices, SurviveSimplificationToTheCoarsestLevels) {
  const Mesh m = test::bumpy_shape(3);  // 642 vertices
  const std::vector<Index> keep = {5, 77, 140, 300, 420, 511, 600, 641};
  auto pm_ids = [&](const ProgressiveMeshOptions& o) {
    const ProgressiveMesh pm = build_progressive_mesh(m, o).pm;
    std::vector<Index> pm_of(pm.n_vertices());
    for (Index v = 0; v < pm.n_vertices(); ++v) pm_of[pm.vertex_to_input[v]] = v;
    Index worst = 0;
    for (Index v : keep) worst = std::max(worst, pm_of[v]);
    return worst;
  };
  ProgressiveMeshOptions o;
  EXPECT_GT(pm_ids(o), 100);  // unprotected, some go early
  o.protected_vertices.assign(m.n_vertices(), 0);
  for (Index v : keep) o.protected_vertices[v] = 1;
  // Every protected vertex is in every level with at least 12 vertices.
  EXPECT_LT(pm_ids(o), 12);
  o.protected_vertices.resize(3);
  EXPECT_NE(error_of([&] { build_progressive_mesh(m, o); }).find("protected_vertices has 3"),
            std::string::npos);
}

TEST(FeatureTargets, UndoEachModelsRotation) {
  // Model 1's images are model 0's turned by R: the targets meet both exactly.
  const std::vector<Vec3> a = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1),
                               Vec3(1, 1, 1).normalized()};
  const Mat3 r = Eigen::AngleAxisd(1.2, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  std::vector<Vec3> b;
  for (const Vec3& p : a) b.push_back(r * p);
  const FeatureTargets t = choose_feature_targets({a, b});
  EXPECT_LT(t.max_angle, 1e-9);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_LT((t.rotations[0] * a[i] - t.targets[i]).norm(), 1e-9);
    EXPECT_LT((t.rotations[1] * b[i] - t.targets[i]).norm(), 1e-9);
  }
}

TEST(Constrain, FarTargetsReachedThroughTheCoarseLevel) {
  // Targets a quarter turn away from where the features are: reached exactly, no fold, and the
  // stretch stays close to the unconstrained map's.
  const Mesh m = test::bumpy_shape(3);
  std::vector<Vec3> s = test::radial_map(m);
  const std::vector<Index> v = {0, 100, 200, 300, 400, 500};
  const Mat3 turn = Eigen::AngleAxisd(1.5, Vec3(0, 0, 1)).toRotationMatrix();
  std::vector<Vec3> t;
  for (size_t i = 0; i < v.size(); ++i)
    t.push_back(((i % 2 ? turn : Mat3::Identity()) * s[v[i]]).normalized());
  const ConstrainResult r = constrain_sphere_map(m, s, v, t);
  for (size_t i = 0; i < v.size(); ++i) EXPECT_LT((s[v[i]] - t[i]).norm(), 1e-9) << i;
  EXPECT_EQ(folded(m, s), 0);
  EXPECT_GE(r.coarse_vertices, 8);
  EXPECT_GT(r.stretch_efficiency, 0.5 * r.stretch_efficiency_before);
}

class PinFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::temp_dir();
    mesh_ = test::bumpy_shape(2);  // 162 vertices
    write_mesh(mesh_, dir_ / "shape.obj");
  }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  std::string run(const std::string& pins) {
    ParamJobOptions o;
    o.pin_file = pins;
    return error_of([&] { param_job(dir_ / "shape.obj", o); });
  }
  std::filesystem::path dir_;
  Mesh mesh_;
};

TEST_F(PinFiles, PinsLandExactlyOnTheirTargets) {
  const std::string pins =
      write("ok.pins", "# pins\nv 0 1 0 0\n40 0 1 0  # bare index\nv 90 0 0 1\n");
  ParamJobOptions o;
  o.pin_file = pins;
  const ParamJobResult r = param_job(dir_ / "shape.obj", o);
  const std::vector<Index> v = {0, 40, 90};
  const std::vector<Vec3> t = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  for (size_t i = 0; i < 3; ++i) EXPECT_LT((r.result.sphere_points[v[i]] - t[i]).norm(), 1e-9) << i;
  EXPECT_EQ(folded(mesh_, r.result.sphere_points), 0);
  EXPECT_GE(r.result.stretch_efficiency, 0.8 * r.stretch_efficiency_free);
  EXPECT_EQ(r.report()["pin"]["pins"].size(), 3u);
}

TEST_F(PinFiles, BadPinFilesGetOneExactLine) {
  const std::string oor = write("oor.pins", "v 0 1 0 0\nv 5000 0 1 0\n");
  EXPECT_EQ(run(oor), oor + ":2: vertex 5000 is out of range (the input has 162 vertices, 0..161)");
  const std::string dup = write("dup.pins", "v 3 1 0 0\n# again\nv 3 0 1 0\n");
  EXPECT_EQ(run(dup), dup + ":3: vertex 3 is already pinned on line 1; pin each vertex once");
  const std::string bad = write("bad.pins", "v 0 1 0 0\nv 3 zero 1 0\n");
  EXPECT_EQ(run(bad), bad +
                          ":2: bad number 'zero' in 'v 3 zero 1 0' (expected \"v INDEX x y z\", "
                          "\"INDEX x y z\" or \"f FACE b0 b1 b2 x y z\")");
  const std::string fields = write("fields.pins", "v 1 2 3\n");
  EXPECT_EQ(run(fields), fields +
                             ":1: 4 fields in 'v 1 2 3' (expected \"v INDEX x y z\", \"INDEX x y "
                             "z\" or \"f FACE b0 b1 b2 x y z\")");
  const std::string same = write("same.pins", "v 1 0 0 1\nv 2 0 0 2\n");
  EXPECT_EQ(run(same), same + ":2: the same target as line 1; pins need distinct target points");
  const std::string face = write("face.pins", "f 3 0.2 0.3 0.5 1 0 0\n");
  EXPECT_NE(run(face).find(face + ":1: a face pin;"), std::string::npos);
  EXPECT_EQ(run((dir_ / "missing.pins").string()),
            (dir_ / "missing.pins").string() + ": cannot open the pin file");
}

}  // namespace
}  // namespace globe
