// Morphable geometry images: blending, shared connectivity, frames closed genus-0, glTF export
// read back with tinygltf and checked by the Khronos validator when it is installed.
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cstdio>
#include <fstream>

#include "globe/core/error.h"
#include "globe/mesh/analysis.h"
#include "globe/morph/morphable.h"
#include "globe/remesh/remesh.h"
#include "morph_fixtures.h"
#include "support/fixtures.h"

namespace globe {
namespace {

MorphableGeometryImage two_model_morph(int n, bool colors) {
  RemeshOptions ro;
  ro.n = n;
  ro.split = CellSplit::Domain;
  const RemeshDomain domain = prepare_remesh_domain(ro);
  std::vector<SurfaceSamples> samples;
  std::vector<std::string> names;
  for (int v = 0; v < 2; ++v) {
    Mesh m = test::bumpy_shape(3, v);
    if (colors) m.colors.assign(m.positions.size(), Vec3f(float(v), 0.5f, 1.0f - float(v)));
    samples.push_back(sample_surface(m, test::radial_map(m), domain.sphere_points));
    names.push_back(m.name);
  }
  return make_morphable(domain.grid, samples, names);
}

TEST(Morphable, WeightsBlendPerVertexAndFramesAreClosedGenus0) {
  const MorphableGeometryImage morph = two_model_morph(16, true);
  ASSERT_EQ(morph.n_models(), 2);
  ASSERT_TRUE(morph.has_colors());
  // Model 0 at weights (1, 0): its own samples; (0.25, 0.75): the blend of both.
  const Mesh a = morph_mesh(morph, std::vector<double>{1.0, 0.0});
  const Mesh mix = morph_mesh(morph, std::vector<double>{0.25, 0.75});
  ASSERT_EQ(a.n_vertices(), morph.n_vertices());
  double worst = 0.0;
  for (Index v = 0; v < a.n_vertices(); ++v) {
    worst = std::max(worst, (a.positions[v] - morph.positions[0][v]).norm());
    const Vec3 expected = 0.25 * morph.positions[0][v] + 0.75 * morph.positions[1][v];
    worst = std::max(worst, (mix.positions[v] - expected).norm());
    EXPECT_NEAR(mix.normals[v].norm(), 1.0, 1e-12);
    EXPECT_NEAR(mix.colors[v].x(), 0.75f, 1e-6f);
  }
  EXPECT_LT(worst, 1e-14);
  for (const auto& w : morph_path_weights(2, 5)) {
    const MeshInfo info = analyze_mesh(morph_mesh(morph, w));
    EXPECT_EQ(info.components, 1);
    EXPECT_EQ(info.boundary_edges, 0);
    EXPECT_EQ(info.non_manifold_edges, 0);
    EXPECT_EQ(info.non_manifold_vertices, 0);
    ASSERT_TRUE(info.genus.has_value());
    EXPECT_EQ(*info.genus, 0);
  }
}

TEST(Morphable, PathWeightsVisitEveryModelInOrder) {
  const auto w = morph_path_weights(3, 5);
  ASSERT_EQ(w.size(), 5u);
  EXPECT_EQ(w[0], (std::vector<double>{1, 0, 0}));
  EXPECT_EQ(w[2], (std::vector<double>{0, 1, 0}));
  EXPECT_EQ(w[4], (std::vector<double>{0, 0, 1}));
  EXPECT_DOUBLE_EQ(w[1][0], 0.5);
  EXPECT_DOUBLE_EQ(w[3][2], 0.5);
  for (const auto& x : w) EXPECT_DOUBLE_EQ(x[0] + x[1] + x[2], 1.0);
  EXPECT_THROW(morph_path_weights(1, 5), Error);
  EXPECT_THROW(morph_path_weights(2, 1), Error);
}

TEST(Morphable, RejectsMismatchedInput) {
  const MorphableGeometryImage morph = two_model_morph(8, false);
  try {
    morph_mesh(morph, std::vector<double>{1.0});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("1 weights for 2 models"), std::string::npos);
  }
  RemeshOptions ro;
  ro.n = 8;
  ro.split = CellSplit::Domain;
  const RemeshDomain d8 = prepare_remesh_domain(ro);
  ro.n = 16;
  const RemeshDomain d16 = prepare_remesh_domain(ro);
  Mesh m = test::bumpy_shape(2);
  std::vector<SurfaceSamples> s = {sample_surface(m, test::radial_map(m), d8.sphere_points),
                                   sample_surface(m, test::radial_map(m), d16.sphere_points)};
  std::vector<std::string> names = {"a.obj", "b.obj"};
  try {
    make_morphable(d8.grid, s, names);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("b.obj:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("same domain and n"), std::string::npos) << e.what();
  }
}

TEST(Morphable, GlbHasTheBaseAndOneTargetPerOtherModel) {
  const MorphableGeometryImage morph = two_model_morph(16, true);
  const auto path = test::temp_dir() / "morph.glb";
  write_morph_glb(path, morph);
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, path.string())) << err;
  ASSERT_EQ(model.meshes.size(), 1u);
  const auto& prim = model.meshes[0].primitives.at(0);
  ASSERT_EQ(prim.targets.size(), 1u);
  const auto& pos = model.accessors[prim.attributes.at("POSITION")];
  EXPECT_EQ(static_cast<Index>(pos.count), morph.n_vertices());
  EXPECT_EQ(static_cast<Index>(model.accessors[prim.indices].count), 3 * morph.n_faces());
  // Base + target displacement = model 1, to float precision (relative to the node's offset).
  const auto& node = model.nodes.at(0);
  const Vec3 offset = node.translation.empty()
                          ? Vec3::Zero()
                          : Vec3(node.translation[0], node.translation[1], node.translation[2]);
  auto floats = [&](int accessor) {
    const auto& a = model.accessors[accessor];
    const auto& view = model.bufferViews[a.bufferView];
    return reinterpret_cast<const float*>(model.buffers[view.buffer].data.data() + view.byteOffset +
                                          a.byteOffset);
  };
  const float* base = floats(prim.attributes.at("POSITION"));
  const float* delta = floats(prim.targets[0].at("POSITION"));
  double worst = 0.0;
  for (Index v = 0; v < morph.n_vertices(); ++v)
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, std::abs(double(base[3 * v + c]) + delta[3 * v + c] + offset[c] -
                                       morph.positions[1][v][c]));
  EXPECT_LT(worst, 1e-5);
  EXPECT_EQ(model.animations.size(), 1u);
}

// The Khronos validator (npm gltf-validator from web/package.json, or GLOBE_GLTF_VALIDATOR =
// its node_modules/gltf-validator folder) must report 0 errors.
TEST(Morphable, GlbPassesTheKhronosValidator) {
  std::filesystem::path module;
  if (const char* env = std::getenv("GLOBE_GLTF_VALIDATOR"))
    module = env;
  else
    module = test::data_dir() / ".." / "web" / "node_modules" / "gltf-validator";
  if (!std::filesystem::exists(module / "package.json"))
    GTEST_SKIP() << "gltf-validator not installed (" << module
                 << "; run npm ci in web/ or set GLOBE_GLTF_VALIDATOR)";
  if (std::system("node --version > /dev/null 2>&1") != 0) GTEST_SKIP() << "node not found";
  const MorphableGeometryImage morph = two_model_morph(16, true);
  const auto dir = test::temp_dir();
  const auto path = dir / "morph.glb";
  write_morph_glb(path, morph);
  const auto script = test::data_dir() / ".." / "tests" / "morph" / "validate_gltf.mjs";
  const auto out = dir / "validator.json";
  const std::string cmd = "node '" + script.string() + "' '" + module.string() + "' '" +
                          path.string() + "' > '" + out.string() + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ifstream in(out);
  const std::string report((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(rc, 0) << report;
  EXPECT_NE(report.find("\"errors\":0"), std::string::npos) << report;
}

}  // namespace
}  // namespace globe
