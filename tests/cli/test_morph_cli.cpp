// `globe morph`'s bad input, each one line on stderr and exit 1, checked word for word: models
// of different domain or n (geometry-image folders), a mix of meshes and folders, feature lists
// of different lengths, an index out of range, two features on one vertex. The constraint that
// cannot be met without folding is tested in tests/morph (Constrain.*).
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "globe/mesh/io.h"
#include "globe/mesh/shapes.h"
#include "support/fixtures.h"

namespace globe {
namespace {

struct MorphCli : ::testing::Test {
  std::filesystem::path dir;
  std::string a, b;
  void SetUp() override {
    dir = test::temp_dir();
    Mesh m = shapes::icosphere(2);
    write_mesh(m, dir / "a.obj");
    for (Vec3& p : m.positions) p.x() *= 1.0 + 0.3 * p.y() * p.y();
    write_mesh(m, dir / "b.obj");
    a = (dir / "a.obj").string();
    b = (dir / "b.obj").string();
  }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  }
  // The message after "globe: error: ", asserting one line and exit 1.
  std::string error(const std::string& args) const {
    const auto r = test::run_cli("morph " + args + " -o '" + (dir / "out").string() + "' -q");
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    const std::string prefix = "globe: error: ";
    EXPECT_EQ(r.err.rfind(prefix, 0), 0u) << r.err;
    std::string line = r.err.substr(std::min(prefix.size(), r.err.size()));
    if (!line.empty() && line.back() == '\n') line.pop_back();
    return line;
  }
};

TEST_F(MorphCli, FolderOfAnotherDomainOrNIsRefusedNamingBoth) {
  ASSERT_EQ(
      test::run_cli("remesh '" + a + "' -n 8 --effort 0 -o '" + (dir / "ga").string() + "' -q")
          .exit_code,
      0);
  ASSERT_EQ(test::run_cli("remesh '" + b + "' --domain cube -n 8 --effort 0 -o '" +
                          (dir / "gb").string() + "' -q")
                .exit_code,
            0);
  const std::string ga = (dir / "ga").string(), gb = (dir / "gb").string();
  EXPECT_EQ(error("'" + ga + "' '" + gb + "'"),
            "morph: " + gb + " is a geometry image over cube n=8 but " + ga +
                " is over octa n=8; remesh both over one domain and n (globe remesh MODEL "
                "--domain octa -n 8 -o DIR)");
  EXPECT_EQ(error("'" + ga + "' '" + ga + "' -n 16"),
            "morph: the geometry images are over octa n=8 (" + ga +
                ") but --domain octa -n 16 was asked; leave out --domain and -n, or remesh the "
                "models over those");
  EXPECT_EQ(error("'" + ga + "' '" + b + "'"),
            "morph: " + b + " is a mesh but " + ga +
                " is a geometry-image folder; pass only meshes (parametrized and aligned here) "
                "or only folders of `globe remesh` over one domain and n");
}

// Folders with input.ply are morphed from their parametrizations, aligned; --no-align, or a
// folder without input.ply, morphs the images as sampled (the latter with a note).
TEST_F(MorphCli, FoldersAreMorphedFromTheirMapsOrAsSampled) {
  const std::string ga = (dir / "ga").string(), gb = (dir / "gb").string();
  for (const auto& [in, out] : {std::pair{a, ga}, std::pair{b, gb}})
    ASSERT_EQ(test::run_cli("remesh '" + in + "' -n 8 --effort 0 -o '" + out + "' -q").exit_code,
              0);
  auto report = [&](const std::string& args, const std::string& name) {
    const auto r = test::run_cli("morph '" + ga + "' '" + gb + "' --frames 2 --strip 0 " + args +
                                 " -o '" + (dir / name).string() + "' --json -q");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(r.out.empty() ? "{}" : r.out);
  };
  const auto aligned = report("", "aligned");
  EXPECT_EQ(aligned["n"], 8);
  EXPECT_EQ(aligned["models"][1]["input"], "geometry-image folder (input.ply)");
  EXPECT_LE(aligned["models"][1]["alignment_residual"].get<double>(),
            aligned["models"][1]["alignment_residual_identity"].get<double>());
  EXPECT_TRUE(aligned["notes"].empty());
  const auto sampled = report("--no-align", "sampled");
  EXPECT_EQ(sampled["models"][1]["input"], "geometry image");
  std::filesystem::remove(dir / "gb" / "input.ply");
  const auto noted = report("", "noted");
  EXPECT_EQ(noted["models"][1]["input"], "geometry image");
  ASSERT_EQ(noted["notes"].size(), 1u);
  EXPECT_EQ(noted["notes"][0], gb + " has no input.ply (its parametrization): the geometry images "
                                    "are morphed as sampled, not aligned");
  EXPECT_TRUE(std::filesystem::exists(dir / "noted" / "frame_001.ply"));
}

TEST_F(MorphCli, FeatureListsThatDoNotMatchAreRefusedNamingTheFile) {
  const Index nv = shapes::icosphere(2).n_vertices();
  const std::string fa = write("a.txt", "v 0\nv 5\n# comment\nv 9\n");
  const std::string fb = write("b.txt", "v 0\nv 5\n");
  EXPECT_EQ(error("'" + a + "' '" + b + "' --features '" + fa + "' '" + fb + "'"),
            "morph: " + fb + " lists 2 features but " + fa +
                " lists 3; the lists must name corresponding points in the same order");
  const std::string far = write("far.txt", "v 0\nv 5\nv 100000\n");
  EXPECT_EQ(error("'" + a + "' '" + b + "' --features '" + fa + "' '" + far + "'"),
            far + ": feature 2 is vertex 100000 but " + b + " has " + std::to_string(nv) +
                " vertices; indices count from 0 in the file's vertex order");
  const std::string twice = write("twice.txt", "v 7\nv 5\nv 7\n");
  EXPECT_EQ(error("'" + a + "' '" + b + "' --features '" + twice + "' '" + fa + "'"),
            twice + ": features 0 and 2 are both vertex 7 of " + a +
                "; give each feature its own vertex");
  EXPECT_EQ(error("'" + a + "' '" + b + "' --features '" + fa + "'"),
            "globe morph: 1 feature files for 2 models; give one per model, in the same order");
  EXPECT_EQ(error("'" + a + "' '" + b + "' --strip 1"),
            "morph: --strip 1 panels; give 0 (no strip) or at least 2");
}

TEST_F(MorphCli, StripFlagsAreCheckedBeforeAnyWork) {
  EXPECT_EQ(error("'" + a + "' '" + b + "' --up w"),
            "globe morph: --up 'w': use x, y, z, -x, -y or -z");
  EXPECT_EQ(error("'" + a + "' '" + b + "' --strip-view sideways"),
            "globe morph: --strip-view 'sideways': use front, back, left, right, top, bottom, "
            "default or AZIMUTH,ELEVATION in degrees (elevation -90 ... 90), e.g. 30,20");
}

}  // namespace
}  // namespace globe
