// The morph pipeline on small procedural models (effort 0, n = 16): files written, maps aligned,
// features on their common targets with an embedding checked here, bad input rejected.
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "globe/core/error.h"
#include "globe/mesh/io.h"
#include "globe/morph/morph.h"
#include "morph_fixtures.h"
#include "support/fixtures.h"

namespace globe {
namespace {

MorphOptions small_options() {
  MorphOptions o;
  o.n = 16;
  o.frames = 3;
  o.param.effort = 0;
  o.param.threads = 2;
  o.alignment.search_rotations = 512;
  o.alignment.samples = 1024;
  return o;
}

// Signed det[a, b, c] of every spherical triangle, computed here (not by the optimizer).
Index folded_triangles(const Mesh& mesh, const std::vector<Vec3>& s) {
  Index n = 0;
  for (const Face& f : mesh.faces)
    if (s[f[0]].dot(s[f[1]].cross(s[f[2]])) <= 0.0) ++n;
  return n;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(MorphPipeline, WritesFramesGlbAndReport) {
  const auto dir = test::temp_dir();
  const Mesh a = test::bumpy_shape(2, 0), b = test::bumpy_shape(2, 1);
  write_mesh(a, dir / "a.obj");
  write_mesh(b, dir / "b.obj");
  const std::vector<std::filesystem::path> inputs = {dir / "a.obj", dir / "b.obj"};
  const MorphResult r = morph_files(inputs, dir / "out", small_options());
  for (const char* f :
       {"frame_000.ply", "frame_001.ply", "frame_002.ply", "morph.glb", "report.json"})
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / f)) << f;
  std::ifstream in(dir / "out" / "report.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["n"], 16);
  ASSERT_EQ(j["models"].size(), 2u);
  EXPECT_EQ(j["remesh_vertices"], r.morph.n_vertices());
  // The middle frame is the average of the two geometry images.
  const Mesh mid = read_mesh(dir / "out" / "frame_001.ply");
  ASSERT_EQ(mid.n_vertices(), r.morph.n_vertices());
  double worst = 0.0;
  for (Index v = 0; v < mid.n_vertices(); ++v)
    worst = std::max(
        worst,
        (mid.positions[v] - 0.5 * (r.morph.positions[0][v] + r.morph.positions[1][v])).norm());
  EXPECT_LT(worst, 1e-5);  // binary PLY stores float
  EXPECT_LE(j["models"][1]["alignment_residual"].get<double>(),
            j["models"][1]["alignment_residual_identity"].get<double>());
}

TEST(MorphPipeline, FeaturesLandOnCommonTargetsAndMapsStayEmbeddings) {
  const Mesh a = test::bumpy_shape(3, 0), b = test::bumpy_shape(3, 1);
  MorphOptions o = small_options();
  o.frames = 0;
  // Vertices of a, and for b other vertices a few rings away (a mild correspondence change),
  // plus one face point.
  o.features = {
      {{.vertex = 0}, {.vertex = 5}, {.vertex = 17}, {.vertex = 100}},
      {{.vertex = 12}, {.vertex = 40}, {.vertex = 17}, {.face = 30, .bary = {0.2, 0.3, 0.5}}}};
  const std::vector<Mesh> meshes = {a, b};
  const MorphResult r = morph_models(meshes, o);
  ASSERT_EQ(r.feature_targets.size(), 4u);
  for (int m = 0; m < 2; ++m) {
    const auto& rep = r.models[m];
    Mesh refined = meshes[m];
    const auto fv = make_feature_vertices(refined, o.features[m]);
    ASSERT_EQ(r.sphere_points[m].size(), refined.positions.size());
    for (size_t i = 0; i < fv.size(); ++i)
      EXPECT_LT((r.sphere_points[m][fv[i]] - r.feature_targets[i]).norm(), 1e-9);
    EXPECT_EQ(folded_triangles(refined, r.sphere_points[m]), 0);
    const double ratio = rep.stretch_efficiency / rep.stretch_efficiency_free;
    EXPECT_GE(ratio, 0.8) << rep.name;
    RecordProperty("stretch_ratio_" + std::to_string(m), std::to_string(ratio));
  }
}

TEST(MorphPipeline, RejectsBadInputWithOneLine) {
  const Mesh a = test::bumpy_shape(2, 0), b = test::bumpy_shape(2, 1);
  const std::vector<Mesh> two = {a, b};
  MorphOptions o = small_options();
  EXPECT_NE(error_of([&] { morph_models(std::span(two).first(1), o); }).find("needs 2 or more"),
            std::string::npos);
  // The feature lists, named by their files when given (the CLI's messages, test_morph_cli).
  const std::string nv = std::to_string(b.n_vertices()), nf = std::to_string(b.n_faces());
  o.features = {{{.vertex = 0}, {.vertex = 1}}, {{.vertex = 0}}};
  o.feature_names = {"a.txt", "b.txt"};
  EXPECT_EQ(error_of([&] { morph_models(two, o); }),
            "morph: b.txt lists 1 features but a.txt lists 2; the lists must name corresponding "
            "points in the same order");
  o.features = {{{.vertex = 0}}, {{.vertex = 100000}}};
  EXPECT_EQ(error_of([&] { morph_models(two, o); }),
            "b.txt: feature 0 is vertex 100000 but " + b.name + " has " + nv +
                " vertices; indices count from 0 in the file's vertex order");
  o.features = {{{.vertex = 0}}, {{.face = 100000, .bary = {0.2, 0.3, 0.5}}}};
  EXPECT_EQ(error_of([&] { morph_models(two, o); }),
            "b.txt: feature 0 is in face 100000 but " + b.name + " has " + nf +
                " faces; indices count from 0 in the file's face order");
  o.features = {{{.vertex = 4}, {.vertex = 1}, {.vertex = 4}},
                {{.vertex = 1}, {.vertex = 2}, {.vertex = 3}}};
  EXPECT_EQ(error_of([&] { morph_models(two, o); }),
            "a.txt: features 0 and 2 are both vertex 4 of " + a.name +
                "; give each feature its own vertex");
  o.feature_names = {};
  o.features = {{{.vertex = 0}}, {{.vertex = 100000}}};
  EXPECT_EQ(error_of([&] { morph_models(two, o); }).rfind("the features of " + b.name, 0), 0u);
  o.features = {{{.vertex = 0}}};
  EXPECT_EQ(error_of([&] { morph_models(two, o); }),
            "morph: 1 feature lists for 2 models; give one per model, in the same order");
  o.features = {};
  o.align = AlignMode::Given;
  EXPECT_NE(error_of([&] { morph_models(two, o); }).find("rotations given"), std::string::npos);
  EXPECT_NE(error_of([] { parse_quaternion("1,0,0"); }).find("qw,qx,qy,qz"), std::string::npos);
}

TEST(Constrain, FoldingConstraintsNameTheFeature) {
  // Two neighbouring vertices asked to swap places cannot get there without a fold.
  const Mesh m = test::bumpy_shape(2);
  std::vector<Vec3> s = test::radial_map(m);
  const Face f = m.faces[0];
  const std::vector<Index> v = {f[0], f[1]};
  const std::vector<Vec3> t = {s[f[1]], s[f[0]]};
  const std::string e = error_of([&] { constrain_sphere_map(m, s, v, t); });
  EXPECT_NE(e.find("cannot reach its target without folding"), std::string::npos) << e;
  EXPECT_NE(e.find("feature "), std::string::npos) << e;
}

TEST(Constrain, PinsExactlyAndKeepsAnEmbedding) {
  const Mesh m = test::bumpy_shape(3);
  std::vector<Vec3> s = test::radial_map(m);
  const std::vector<Index> v = {3, 50, 200};
  std::vector<Vec3> t;
  for (Index i : v) t.push_back((s[i] + Vec3(0.3, -0.2, 0.1)).normalized());
  const ConstrainResult r = constrain_sphere_map(m, s, v, t);
  for (size_t i = 0; i < v.size(); ++i) EXPECT_LT((s[v[i]] - t[i]).norm(), 1e-9);
  EXPECT_EQ(folded_triangles(m, s), 0);
  EXPECT_GT(r.steps, 0);
  EXPECT_GT(r.stretch_efficiency, 0.5);
}

TEST(Features, FileFormatAndErrors) {
  const auto dir = test::temp_dir();
  {
    std::ofstream f(dir / "ok.txt");
    f << "# hooves\nv 12\n7  # bare index\nf 3 0.2 0.3 0.5\n";
  }
  const auto p = read_feature_file(dir / "ok.txt");
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0].vertex, 12);
  EXPECT_EQ(p[1].vertex, 7);
  EXPECT_EQ(p[2].face, 3);
  EXPECT_DOUBLE_EQ(p[2].bary[2], 0.5);
  {
    std::ofstream f(dir / "bad.txt");
    f << "v 1\nv x\n";
  }
  EXPECT_NE(error_of([&] { read_feature_file(dir / "bad.txt"); }).find("bad.txt:2: bad index"),
            std::string::npos);
  Mesh m = test::bumpy_shape(1);
  const std::vector<FeaturePoint> edge = {{.face = 0, .bary = {0.5, 0.5, 0.0}}};
  EXPECT_NE(error_of([&] { make_feature_vertices(m, edge); }).find("on an edge"),
            std::string::npos);
}

}  // namespace
}  // namespace globe
