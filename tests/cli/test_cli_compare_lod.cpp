// End-to-end checks of `globe compare` (Table 3's accuracy numbers, paper §5) and `globe lod`
// (level of detail from a geometry image, paper §6): JSON keys, distances with known values,
// error lines, and every LOD level a closed genus-0 mesh of the expected size.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <string>

#include <unistd.h>

#include "globe/mesh/analysis.h"
#include "globe/mesh/io.h"
#include "globe/mesh/shapes.h"
#include "support/fixtures.h"

namespace globe {
namespace {

namespace fs = std::filesystem;

// Single-quoted for the shell (GCC 12 warns falsely on "'" + std::string + "'").
std::string q(const fs::path& p) {
  std::string s = p.string();
  s.insert(s.begin(), '\'');
  s.push_back('\'');
  return s;
}

// The keys issue 5 fixes for `globe compare --json`.
const char* const kCompareKeys[] = {"rms_a_to_b", "rms_b_to_a",    "rms_symmetric", "hausdorff",
                                    "psnr_db",    "bbox_diagonal", "samples"};

TEST(CompareCli, MeshAgainstItselfIsAtDistanceZero) {
  const fs::path spot = test::data_dir() / "spot.obj";
  auto r = test::run_cli("compare " + q(spot) + " " + q(spot) + " --samples 200000 --json --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : kCompareKeys) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["samples"].get<long long>(), 200000);
  // Samples lie on the surface itself: only rounding is left.
  for (const char* key : {"rms_a_to_b", "rms_b_to_a", "rms_symmetric", "hausdorff"})
    EXPECT_LT(j[key].get<double>(), 1e-12) << key;
  // PSNR is +infinity when d == 0 (JSON null), else huge.
  if (!j["psnr_db"].is_null()) {
    EXPECT_GT(j["psnr_db"].get<double>(), 200.0);
  }
  const Mesh m = read_mesh(spot);
  EXPECT_NEAR(j["bbox_diagonal"].get<double>(), bbox_diagonal(m), 1e-12);

  // The text report says the same in one block on stdout.
  auto t = test::run_cli("compare " + q(spot) + " " + q(spot) + " --samples 20000 --quiet");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("20000 samples per side"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("PSNR"), std::string::npos) << t.out;
}

TEST(CompareCli, ConcentricIcospheresAreATenthApart) {
  // A = icosphere(3) (vertices on the unit sphere), B = A scaled by 1.1. Face F of A (plane at
  // distance h_F from the centre) and its image in B are parallel planes 0.1·h_F apart, and A lies
  // inside B, both convex: every distance is in [0.1·min h_F, 0.1], so rms and Hausdorff too.
  const Mesh a = shapes::icosphere(3);
  Mesh b = a;
  for (Vec3& p : b.positions) p *= 1.1;
  double h_min = 1.0;
  for (const Face& f : a.faces) {
    const Vec3 n = (a.positions[f[1]] - a.positions[f[0]])
                       .cross(a.positions[f[2]] - a.positions[f[0]])
                       .normalized();
    h_min = std::min(h_min, std::abs(n.dot(a.positions[f[0]])));
  }
  ASSERT_GT(h_min, 0.98);  // so the bounds below pin rms to 0.1 within 2 %
  const fs::path dir = test::temp_dir();
  write_mesh(a, dir / "a.obj");
  write_mesh(b, dir / "b.ply");
  auto r = test::run_cli("compare " + q(dir / "a.obj") + " " + q(dir / "b.ply") +
                         " --samples 200000 --seed 3 --json --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : kCompareKeys) ASSERT_TRUE(j.contains(key)) << key;
  const double lo = 0.1 * h_min - 1e-9, hi = 0.1 + 1e-9;
  for (const char* key : {"rms_a_to_b", "rms_b_to_a", "rms_symmetric", "hausdorff"}) {
    EXPECT_GE(j[key].get<double>(), lo) << key;
    EXPECT_LE(j[key].get<double>(), hi) << key;
  }
  const double rms_ab = j["rms_a_to_b"], rms_ba = j["rms_b_to_a"];
  EXPECT_NEAR(j["rms_symmetric"].get<double>(),
              std::sqrt(0.5 * (rms_ab * rms_ab + rms_ba * rms_ba)), 1e-15);
  const double diag = bbox_diagonal(a);  // the peak is A's diagonal, not B's
  EXPECT_NEAR(j["bbox_diagonal"].get<double>(), diag, 1e-12);
  EXPECT_NEAR(j["psnr_db"].get<double>(),
              20.0 * std::log10(diag / j["rms_symmetric"].get<double>()), 1e-9);
  // Swapping the arguments swaps the one-sided values and changes the peak to B's diagonal.
  auto s = test::run_cli("compare " + q(dir / "b.ply") + " " + q(dir / "a.obj") +
                         " --samples 200000 --seed 3 --json --quiet");
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const auto k = nlohmann::json::parse(s.out);
  EXPECT_NEAR(k["bbox_diagonal"].get<double>(), 1.1 * diag, 1e-12);
  EXPECT_EQ(k["rms_a_to_b"].get<double>(), rms_ba);
  EXPECT_EQ(k["rms_b_to_a"].get<double>(), rms_ab);
}

TEST(CompareCli, BadInputIsOneErrorLine) {
  const fs::path dir = test::temp_dir();
  const fs::path spot = test::data_dir() / "spot.obj";
  const fs::path missing = dir / "missing.obj";
  auto r = test::run_cli("compare " + q(spot) + " " + q(missing) + " --quiet");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err,
            "globe: error: " + missing.string() + ": cannot open (No such file or directory)\n");

  const fs::path text = dir / "notes.obj";
  {
    std::FILE* f = std::fopen(text.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("these are notes, not a mesh\n", f);
    std::fclose(f);
  }
  r = test::run_cli("compare " + q(text) + " " + q(spot) + " --quiet --json");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "globe: error: " + text.string() + ": no vertices (not a mesh file?)\n");

  const fs::path txt = dir / "notes.txt";
  fs::copy_file(text, txt);
  r = test::run_cli("compare " + q(spot) + " " + q(txt) + " --quiet");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(r.err, "globe: error: " + txt.string() +
                       ": unknown mesh format '.txt' (use .obj, .off, .ply or .stl)\n");
}

// One small octahedron remesh (n = 16, effort 0) shared by the LOD tests of this process (ctest
// runs each test in its own process, possibly in parallel: the directory carries the pid).
class LodCli : public ::testing::Test {
 protected:
  static fs::path root() {
    fs::path p = fs::temp_directory_path() / "globe-test-LodCli-";
    p += std::to_string(::getpid());
    return p;
  }
  static void TearDownTestSuite() { fs::remove_all(root()); }
  static void SetUpTestSuite() {
    fs::remove_all(root());
    fs::create_directories(root());
    remesh_ = test::run_cli("remesh " + q(test::data_dir() / "spot.obj") +
                            " --domain octa -n 16 --effort 0 --samples 20000 --quiet -o " +
                            q(root() / "r16"));
  }
  static test::CommandResult remesh_;
};
test::CommandResult LodCli::remesh_;

TEST_F(LodCli, WritesEveryLevelAsAClosedGenus0Mesh) {
  ASSERT_EQ(remesh_.exit_code, 0) << remesh_.err;
  const fs::path out = root() / "lod16";
  auto r = test::run_cli("lod " + q(root() / "r16") + " -o " + q(out) + " --json --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["domain"], "octa");
  ASSERT_EQ(j["levels"].size(), 5u);  // n = 16, 8, 4, 2, 1
  int n = 16;
  for (const auto& level : j["levels"]) {
    SCOPED_TRACE("n = " + std::to_string(n));
    EXPECT_EQ(level["n"].get<int>(), n);
    fs::path dir = out / "n";  // (path += avoids a GCC 12 false -Wrestrict on "n" + string)
    dir += std::to_string(n);
    for (const char* file :
         {"geometry.exr", "geometry.npy", "normals.exr", "remesh.ply", "remesh.obj", "preview.png"})
      EXPECT_TRUE(fs::exists(dir / file)) << file;
    // The octahedron's n-tessellation: 4n² + 2 vertices, 8n² faces.
    for (const char* file : {"remesh.ply", "remesh.obj"}) {
      const Mesh m = read_mesh(dir / file);
      EXPECT_EQ(m.n_vertices(), 4 * n * n + 2) << file;
      EXPECT_EQ(m.n_faces(), 8 * n * n) << file;
      const MeshInfo info = analyze_mesh(m);
      EXPECT_TRUE(info.is_closed_genus0()) << file;
      EXPECT_TRUE(info.consistently_oriented) << file;
    }
    EXPECT_EQ(level["vertices"].get<int>(), 4 * n * n + 2);
    EXPECT_EQ(level["faces"].get<int>(), 8 * n * n);
    n /= 2;
  }
  // Levels subsample the geometry image: the octahedron of n = 1 has the full remesh's samples
  // at the domain's six corners as vertices (up to the EXR's float rounding).
  const Mesh top = read_mesh(out / "n1" / "remesh.ply");
  const Mesh full = read_mesh(root() / "r16" / "remesh.ply");
  ASSERT_EQ(top.n_vertices(), 6);
  EXPECT_EQ(top.n_faces(), 8);
  for (const Vec3& p : top.positions) {
    double best = 1e300;
    for (const Vec3& v : full.positions) best = std::min(best, (v - p).norm());
    EXPECT_LT(best, 1e-6 * bbox_diagonal(full));
  }
  EXPECT_TRUE(fs::exists(out / "lod.json"));
}

TEST_F(LodCli, NonPowerOfTwoIsAClearError) {
  const fs::path r12 = root() / "r12";
  auto r = test::run_cli("remesh " + q(test::data_dir() / "spot.obj") +
                         " --domain octa -n 12 --effort 0 --no-metrics --quiet -o " + q(r12));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Without --quiet too: the error is the only line on stderr (no progress line before it).
  r = test::run_cli("lod " + q(r12) + " -o " + q(root() / "lod12"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(r.err,
            "globe: error: lod: n = 12 is not a power of two; remesh with n = 2^k (e.g. 128) to "
            "get levels\n");
  EXPECT_FALSE(fs::exists(root() / "lod12" / "n12"));
}

TEST_F(LodCli, DirectoryWithoutReportIsAnError) {
  const fs::path empty = root() / "empty";
  fs::create_directories(empty);
  auto r = test::run_cli("lod " + q(empty) + " -o " + q(root() / "lod-empty") + " --quiet");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(r.err, "globe: error: " + (empty / "report.json").string() +
                       ": not found; DIR must be the output directory of `globe remesh`\n");
}

}  // namespace
}  // namespace globe
