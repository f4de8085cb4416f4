// End-to-end CLI checks of the pipeline entry shared by `globe param` and `globe remesh`:
// holes are closed and reported (paper §5), several components need --largest-component, and
// genus > 0 is rejected with the genus in one line.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "globe/mesh/io.h"
#include "globe/mesh/shapes.h"
#include "support/fixtures.h"

namespace globe {
namespace {

// An icosphere with two faces far apart removed: genus 0 with two boundary loops.
Mesh sphere_with_two_holes() {
  Mesh m = shapes::icosphere(2);
  m.faces.erase(m.faces.begin() + 150);
  m.faces.erase(m.faces.begin() + 3);
  return m;
}

TEST(PipelineCli, RemeshClosesHolesAndReportsThem) {
  auto dir = test::temp_dir();
  write_mesh(sphere_with_two_holes(), dir / "holes.obj");
  auto r = test::run_cli("remesh '" + (dir / "holes.obj").string() + "' --domain octa -n 8 -o '" +
                         (dir / "out").string() + "' --effort 0 --quiet --json --samples 20000");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["boundary_loops"], 2);
  EXPECT_EQ(j["boundary_loop_lengths"], nlohmann::json::array({3, 3}));
  EXPECT_GE(j["hole_faces"].get<int>(), 2);
  // The remesh drops samples inside holes; what is kept is no bigger than the closed grid.
  EXPECT_LE(j["non_hole_vertices"].get<int>(), 4 * 8 * 8 + 2);
  EXPECT_GT(j["psnr_db"].get<double>(), 20.0);
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "report.json"));
}

TEST(PipelineCli, ParamWritesInputVerticesOfAHoledMesh) {
  auto dir = test::temp_dir();
  Mesh m = sphere_with_two_holes();
  write_mesh(m, dir / "holes.obj");
  auto r = test::run_cli("param '" + (dir / "holes.obj").string() + "' -o '" +
                         (dir / "p").string() + "' --effort 0 --quiet --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["boundary_loops"], 2);
  EXPECT_EQ(j["flipped_triangles"], 0);
  Mesh sphere = read_mesh(dir / "p.sphere.obj");
  EXPECT_EQ(sphere.n_vertices(), m.n_vertices());
  EXPECT_EQ(sphere.faces, m.faces);
  for (const Vec3& p : sphere.positions) EXPECT_NEAR(p.norm(), 1.0, 1e-6);
}

// --integration paper optimizes and measures with §3.4's planar pieces, which overestimate every
// face's stretch: on the same mesh its efficiency is below the exact integral's; a bad value is
// one error line.
TEST(PipelineCli, ParamIntegrationChoosesTheStretchIntegral) {
  auto dir = test::temp_dir();
  write_mesh(shapes::icosphere(3), dir / "s.obj");
  auto run = [&](const std::string& integration) {
    return test::run_cli("param '" + (dir / "s.obj").string() + "' -o '" + (dir / "p").string() +
                         "' --effort 0 --quiet --json --integration " + integration);
  };
  auto exact = run("exact"), paper = run("paper");
  ASSERT_EQ(exact.exit_code, 0) << exact.err;
  ASSERT_EQ(paper.exit_code, 0) << paper.err;
  const auto je = nlohmann::json::parse(exact.out), jp = nlohmann::json::parse(paper.out);
  EXPECT_EQ(je["integration"], "exact");
  EXPECT_EQ(jp["integration"], "paper");
  EXPECT_GT(je["stretch_efficiency"].get<double>(), jp["stretch_efficiency"].get<double>());
  EXPECT_LE(je["stretch_efficiency"].get<double>(), 1.0);
  auto bad = run("gauss");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_EQ(bad.err,
            "globe: error: globe param: --integration must be 'exact' or 'paper', not 'gauss'\n");
}

// A prefix in a folder that does not exist is refused before the parametrization runs, and
// leaves nothing behind.
TEST(PipelineCli, ParamIntoAMissingFolderFailsFirst) {
  auto dir = test::temp_dir();
  write_mesh(shapes::icosphere(3), dir / "s.obj");
  const std::string prefix = (dir / "missing" / "p").string();
  auto r = test::run_cli("param '" + (dir / "s.obj").string() + "' -o '" + prefix + "' --quiet");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "globe: error: " + prefix + ": the folder " + (dir / "missing").string() +
                       " does not exist; create it or write the parametrization elsewhere\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "missing"));
}

TEST(PipelineCli, RejectsGenusOneAndSeveralComponentsWithOneLine) {
  auto dir = test::temp_dir();
  write_mesh(shapes::torus(16, 8), dir / "torus.obj");
  auto r = test::run_cli("remesh '" + (dir / "torus.obj").string() + "' -o '" +
                         (dir / "out").string() + "' --quiet");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("genus 1"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "report.json"));

  Mesh two = shapes::octahedron();
  Mesh other = shapes::tetrahedron();
  const Index offset = two.n_vertices();
  for (const Vec3& p : other.positions) two.positions.push_back(p + Vec3(5, 0, 0));
  for (Face f : other.faces) two.faces.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
  write_mesh(two, dir / "two.obj");
  auto rejected = test::run_cli("param '" + (dir / "two.obj").string() + "' -o '" +
                                (dir / "q").string() + "' --quiet");
  EXPECT_EQ(rejected.exit_code, 1);
  EXPECT_NE(rejected.err.find("--largest-component"), std::string::npos) << rejected.err;
  auto kept = test::run_cli("param '" + (dir / "two.obj").string() + "' -o '" +
                            (dir / "q").string() + "' --largest-component --quiet --json");
  ASSERT_EQ(kept.exit_code, 0) << kept.err;
  EXPECT_EQ(nlohmann::json::parse(kept.out)["vertices"], 6);
}

}  // namespace
}  // namespace globe
