// `globe remesh OPEN_MESH --param PREFIX.ply` (issue 6): the hole filling is deterministic, so
// remesh re-runs it and checks it against PREFIX.ply, which for an open input stores the closed
// mesh that `globe param` parametrized (input vertices and faces, then the added ones) with every
// sphere point. The result must equal remeshing without --param.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

#include "globe/mesh/holes.h"
#include "globe/mesh/io.h"
#include "support/fixtures.h"
#include "support/procedural_bad_meshes.h"

namespace globe {
namespace {

// An icosphere(3) without the faces near +z and near -x: two holes whose long loops make the
// filler add interior vertices (so PREFIX.ply needs sphere points the input does not have).
Mesh sphere_with_two_big_holes() {
  // No unreferenced vertex: globe param keeps the input's numbering.
  return test::icosphere_with_holes(3, [](const Vec3& c) { return c.z() > 0.85 || c.x() < -0.9; });
}

// Shell-quoted path (built with append: GCC 12 warns falsely on "'" + std::string + "'").
std::string q(const std::filesystem::path& p) {
  std::string out = "'";
  out.append(p.string());
  out.append("'");
  return out;
}

nlohmann::json run_json(const std::string& args) {
  auto r = test::run_cli(args);
  EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.err;
  return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json{};
}

TEST(RemeshParamHoles, OpenMeshWithParamMatchesRemeshWithoutParam) {
  auto dir = test::temp_dir();
  const Mesh open = sphere_with_two_big_holes();
  write_mesh(open, dir / "open.obj");
  const std::string in = q(dir / "open.obj");
  const auto p = run_json("param " + in + " -o " + q(dir / "p") + " --effort 0 --quiet --json");
  ASSERT_FALSE(p.is_null());
  EXPECT_EQ(p["boundary_loops"], 2);
  ASSERT_GT(p["added_vertices"].get<int>(), 0);
  // PREFIX.ply holds the closed mesh: the input's vertices first, in the input's order.
  const Mesh ply = read_mesh(dir / "p.ply");
  EXPECT_EQ(ply.n_vertices(), open.n_vertices() + p["added_vertices"].get<int>());
  EXPECT_EQ(ply.n_faces(), open.n_faces() + p["hole_faces"].get<int>());
  for (Index v = 0; v < open.n_vertices(); ++v)
    ASSERT_LT((ply.positions[v] - open.positions[v]).norm(), 1e-6) << v;
  EXPECT_TRUE(find_boundary_loops(ply).empty());

  const std::string common = " --domain octa -n 16 --effort 0 --quiet --json --samples 20000";
  const auto with =
      run_json("remesh " + in + " --param " + q(dir / "p.ply") + " -o " + q(dir / "with") + common);
  const auto without = run_json("remesh " + in + " -o " + q(dir / "without") + common);
  ASSERT_FALSE(with.is_null());
  ASSERT_FALSE(without.is_null());
  for (const char* key : {"boundary_loops", "hole_faces", "added_vertices", "unique_vertices",
                          "invalid_samples", "dropped_faces", "remesh_boundary_loops"})
    EXPECT_EQ(with[key], without[key]) << key;
  EXPECT_GT(with["invalid_samples"].get<int>(), 0);
  EXPECT_EQ(with["unlocated_samples"], 0);
  EXPECT_GE(with["remesh_boundary_loops"].get<int>(), 2);  // a cap may pinch into several
  // PREFIX.ply stores float32 sphere points: the same remesh up to that rounding.
  EXPECT_NEAR(with["stretch_efficiency_dm"].get<double>(),
              without["stretch_efficiency_dm"].get<double>(), 1e-4);
  EXPECT_NEAR(with["psnr_db"].get<double>(), without["psnr_db"].get<double>(), 0.05);
}

TEST(RemeshParamHoles, RejectsTheParametrizationOfAnotherMesh) {
  auto dir = test::temp_dir();
  write_mesh(sphere_with_two_big_holes(), dir / "open.obj");
  Mesh other = sphere_with_two_big_holes();
  other.faces.erase(other.faces.begin() + 10);  // a third hole
  write_mesh(other, dir / "other.obj");
  auto p = test::run_cli("param " + q(dir / "other.obj") + " -o " + q(dir / "q") +
                         " --effort 0 --quiet");
  ASSERT_EQ(p.exit_code, 0) << p.err;
  auto r = test::run_cli("remesh " + q(dir / "open.obj") + " --param " + q(dir / "q.ply") +
                         " -n 8 -o " + q(dir / "out") + " --quiet");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("is not the parametrization of"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "report.json"));
}

// A real open scan: the golf club (one 56-edge boundary), parametrized once, remeshed from the
// file.
TEST(RemeshParamHoles, ClubFromItsParametrization) {
  GLOBE_REQUIRE_SHARED_MODELS();
  auto dir = test::temp_dir();
  const std::string in = q(test::shared_models_dir() / "with-holes" / "club.obj");
  const auto p = run_json("param " + in + " -o " + q(dir / "club") + " --effort 0 --quiet --json");
  ASSERT_FALSE(p.is_null());
  EXPECT_EQ(p["boundary_loops"], 1);
  EXPECT_EQ(p["flipped_triangles"], 0);
  const auto r =
      run_json("remesh " + in + " --param " + q(dir / "club.ply") + " --domain octa -n 128 -o " +
               q(dir / "out") + " --quiet --json --samples 100000");
  ASSERT_FALSE(r.is_null());
  EXPECT_EQ(r["boundary_loops"], 1);
  EXPECT_EQ(r["hole_faces"], p["hole_faces"]);
  EXPECT_EQ(r["unlocated_samples"], 0);
  EXPECT_GT(r["invalid_samples"].get<int>(), 0);
  EXPECT_GE(r["remesh_boundary_loops"].get<int>(), 1);
  EXPECT_GT(r["psnr_db"].get<double>(), 65.0);  // measured 69.8-74.5 dB while the optimizer changed
}

}  // namespace
}  // namespace globe
