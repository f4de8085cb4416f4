// `globe pm` end to end: build a .pm with --json (keys of issue 2), expand it back to the input
// exactly, expand partially with --vertices, and reject bad inputs with one stderr line, a
// non-zero exit and no output file.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "globe/mesh/io.h"
#include "globe/mesh/shapes.h"
#include "globe/pm/pm_file.h"
#include "support/fixtures.h"

namespace globe {
namespace {

// A scratch directory of our own: test::temp_dir() is wiped by every test::run_cli call.
std::filesystem::path work_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("globe-pm-cli-" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// Quotes a path for the shell.
std::string q(const std::filesystem::path& p) {
  std::string out;
  out += '\'';
  out += p.string();
  out += '\'';
  return out;
}

// Joins command-line pieces with spaces (+= rather than operator+: GCC 12's -Wrestrict false
// positive on chained string concatenation).
template <typename... Parts>
std::string args(const Parts&... parts) {
  std::string out;
  ((out += parts, out += ' '), ...);
  return out;
}

TEST(PmCli, BuildJsonAndExpandRoundTrip) {
  const auto dir = work_dir("roundtrip");
  const Mesh sphere = shapes::icosphere(3);
  write_mesh(sphere, dir / "sphere.obj");
  auto built =
      test::run_cli(args("pm", q(dir / "sphere.obj"), "-o", q(dir / "s.pm"), "--json --quiet"));
  ASSERT_EQ(built.exit_code, 0) << built.err;
  const auto j = nlohmann::json::parse(built.out);
  EXPECT_EQ(j["base_vertices"], 4);
  EXPECT_EQ(j["base_faces"], 4);
  EXPECT_EQ(j["vsplits"], sphere.n_vertices() - 4);
  EXPECT_EQ(j["vertices"], sphere.n_vertices());
  EXPECT_EQ(j["faces"], sphere.n_faces());
  EXPECT_GE(j["seconds"].template get<double>(), 0.0);
  EXPECT_GE(j["seconds_read"].template get<double>(), 0.0);
  EXPECT_EQ(read_progressive_mesh(dir / "s.pm").n_vertices(), sphere.n_vertices());

  auto full =
      test::run_cli(args("pm --expand", q(dir / "s.pm"), "-o", q(dir / "full.obj"), "--quiet"));
  ASSERT_EQ(full.exit_code, 0) << full.err;
  const Mesh back = read_mesh(dir / "full.obj");
  EXPECT_EQ(back.faces, sphere.faces);
  ASSERT_EQ(back.n_vertices(), sphere.n_vertices());
  for (Index v = 0; v < sphere.n_vertices(); ++v)
    EXPECT_LT((back.positions[v] - sphere.positions[v]).norm(), 1e-12);

  auto part = test::run_cli(
      args("pm --expand", q(dir / "s.pm"), "--vertices 100 -o", q(dir / "part.off"), "--json"));
  ASSERT_EQ(part.exit_code, 0) << part.err;
  EXPECT_EQ(nlohmann::json::parse(part.out)["vertices"], 100);
  const Mesh coarse = read_mesh(dir / "part.off");
  EXPECT_EQ(coarse.n_vertices(), 100);
  EXPECT_EQ(coarse.n_faces(), 196);
}

TEST(PmCli, RejectsBadInputWithOneLineAndNoOutput) {
  const auto dir = work_dir("reject");
  write_mesh(shapes::torus(16, 8), dir / "torus.obj");
  auto torus = test::run_cli(args("pm", q(dir / "torus.obj"), "-o", q(dir / "t.pm")));
  EXPECT_NE(torus.exit_code, 0);
  EXPECT_NE(torus.err.find("genus 1"), std::string::npos) << torus.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "t.pm"));

  write_mesh(shapes::open_cone(10), dir / "cone.obj");
  auto cone = test::run_cli(args("pm", q(dir / "cone.obj"), "-o", q(dir / "c.pm"), "--quiet"));
  EXPECT_NE(cone.exit_code, 0);
  EXPECT_NE(cone.err.find("boundary"), std::string::npos) << cone.err;
  EXPECT_EQ(std::count(cone.err.begin(), cone.err.end(), '\n'), 1) << cone.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "c.pm"));

  {
    std::ofstream junk(dir / "junk.pm", std::ios::binary);
    junk << "GLOBEPM garbage";
  }
  auto bad = test::run_cli(args("pm --expand", q(dir / "junk.pm"), "-o", q(dir / "j.obj")));
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("junk.pm"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "j.obj"));

  auto neither = test::run_cli(args("pm -o", q(dir / "n.pm")));
  EXPECT_NE(neither.exit_code, 0);
}

TEST(PmCli, NotGenus0ModelsAreRejected) {
  GLOBE_REQUIRE_SHARED_MODELS();
  const auto dir = work_dir("models");
  for (const char* name : {"cow-pinched", "eight", "rocker-arm"}) {
    const auto model = test::shared_models_dir() / "not-genus0" / (std::string(name) + ".obj");
    auto r = test::run_cli(args("pm", q(model), "-o", q(dir / "x.pm"), "--quiet"));
    EXPECT_NE(r.exit_code, 0) << name;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "x.pm"));
  }
}

}  // namespace
}  // namespace globe
