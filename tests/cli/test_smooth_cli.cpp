// `globe smooth`: from a flat-octa remesh folder and from a mesh, the files it writes (the
// tessellation is a closed genus-0 manifold, the control grid reads back), and its one-line errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "globe/mesh/analysis.h"
#include "globe/mesh/io.h"
#include "globe/smooth/smooth.h"
#include "support/fixtures.h"

namespace globe {
namespace {

TEST(SmoothCli, FolderAndMeshInputsAndOneLineErrors) {
  const auto dir = test::temp_dir();
  const std::string spot = (test::data_dir() / "spot.obj").string();
  auto r = test::run_cli("remesh " + spot + " -o " + (dir / "fo").string() +
                         " --domain flat-octa -n 16 --effort 0 --no-metrics --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = test::run_cli("smooth " + (dir / "fo").string() + " -o " + (dir / "s.ply").string() +
                    " --resolution 33 --json --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["control_grid"], 33);
  EXPECT_EQ(j["vertices"], 32 * 32 + 2);
  EXPECT_TRUE(j["solver"]["converged"].get<bool>());
  EXPECT_LT(j["solver"]["max_sample_error"].get<double>(), 1e-9);
  EXPECT_TRUE(analyze_mesh(read_mesh(dir / "s.ply")).is_closed_genus0());
  // The control grid files read back into the same surface (float32).
  const SmoothSurface a = read_smooth_control_grid(dir / "s.control.npy");
  const SmoothSurface b = read_smooth_control_grid(dir / "s.control.exr");
  ASSERT_EQ(a.n(), 16);
  for (std::size_t k = 0; k < a.control_points().size(); ++k)
    EXPECT_EQ(a.control_points()[k], b.control_points()[k]);
  EXPECT_LT((a.evaluate(0, 0).position - read_mesh(dir / "s.ply").positions[0]).norm(), 1e-5);
  // Directly from a mesh, least squares: control n = 8 from the n = 16 remesh.
  r = test::run_cli("smooth " + spot + " -o " + (dir / "m.obj").string() +
                    " -n 8 --fit least-squares --effort 0 --resolution 17 --samples 20000 "
                    "--json --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto m = nlohmann::json::parse(r.out);
  EXPECT_EQ(m["image_n"], 16);
  EXPECT_EQ(m["control_n"], 8);
  EXPECT_GT(m["accuracy"]["psnr_db"].get<double>(), 40.0);
  // Errors: one line, exit 1.
  r = test::run_cli("remesh " + spot + " -o " + (dir / "oc").string() +
                    " --domain octa -n 8 --effort 0 --no-metrics --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const auto& [args, what] : std::vector<std::pair<std::string, std::string>>{
           {(dir / "oc").string() + " -o " + (dir / "x.ply").string(), "needs a flat-octa one"},
           {(dir / "fo").string() + " -o " + (dir / "x.ply").string() + " --resolution 1",
            "at least 3 x 3"},
           {(dir / "fo").string() + " -o " + (dir / "x.ply").string() + " --resolution 99999",
            "the limit is 4097"},
           {(dir / "nothing").string() + " -o " + (dir / "x.ply").string(), "nothing"},
       }) {
    r = test::run_cli("smooth " + args + " --quiet");
    EXPECT_EQ(r.exit_code, 1) << args;
    EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "x.ply"));
  }
}

}  // namespace
}  // namespace globe
