// `globe info --json` over every file in ../shared/models (all three folders), compared with
// manifest.json: vertices, faces, genus, components and boundary loops must be equal; the other
// counts wherever the manifest has them.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "support/fixtures.h"

namespace globe {
namespace {

TEST(InfoCli, EverySharedModelMatchesManifest) {
  GLOBE_REQUIRE_SHARED_MODELS();
  std::ifstream in(test::shared_models_dir() / "manifest.json");
  const nlohmann::json manifest = nlohmann::json::parse(in);
  int checked = 0;
  for (const auto& model : manifest["models"]) {
    const std::string file = model["file"];
    SCOPED_TRACE(file);
    auto r = test::run_cli("info --json '" + (test::shared_models_dir() / file).string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    for (const char* key :
         {"vertices", "faces", "edges", "components", "boundary_loops", "boundary_loop_lengths",
          "non_manifold_edges", "non_manifold_vertices", "duplicate_faces", "degenerate_faces",
          "unreferenced_vertices", "consistently_oriented", "euler_characteristic", "genus",
          "bbox_diagonal", "area", "min_angle_deg"}) {
      EXPECT_TRUE(j.contains(key)) << key;
    }
    EXPECT_EQ(j["vertices"], model["V"]);
    EXPECT_EQ(j["faces"], model["F"]);
    EXPECT_EQ(j["edges"], model["E"]);
    EXPECT_EQ(j["genus"], model["genus"]);  // null for cow-pinched
    EXPECT_EQ(j["components"], model["components"]);
    EXPECT_EQ(j["boundary_loops"], model["boundary_loops"]);
    EXPECT_EQ(j["boundary_loop_lengths"].size(), model["boundary_loops"].get<std::size_t>());
    EXPECT_EQ(j["euler_characteristic"], model["euler_characteristic"]);
    EXPECT_EQ(j["non_manifold_edges"], model["nonmanifold_edges"]);
    EXPECT_EQ(j["non_manifold_vertices"], model["nonmanifold_vertices"]);
    EXPECT_EQ(j["duplicate_faces"], model["duplicate_faces"]);
    EXPECT_EQ(j["degenerate_faces"].get<int>(),
              model["degenerate_faces"].get<int>() + model["zero_area_faces"].get<int>());
    EXPECT_EQ(j["consistently_oriented"], model["orientation_consistent"]);
    EXPECT_EQ(j["unreferenced_vertices"], 0);
    EXPECT_NEAR(j["bbox_diagonal"].get<double>(), model["bbox_diagonal"].get<double>(),
                1e-9 * model["bbox_diagonal"].get<double>());
    EXPECT_NEAR(j["area"].get<double>(), model["surface_area"].get<double>(),
                1e-9 * model["surface_area"].get<double>());
    EXPECT_NEAR(j["min_angle_deg"].get<double>(), model["min_angle_deg"].get<double>(), 1e-6);
    ++checked;
  }
  EXPECT_EQ(checked, 27);
}

TEST(InfoCli, HumanSummaryAndErrors) {
  GLOBE_REQUIRE_SHARED_MODELS();
  auto r = test::run_cli("info '" +
                         (test::shared_models_dir() / "not-genus0/cow-pinched.obj").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("non-manifold vertices 1 (ids: 253)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("genus undefined"), std::string::npos) << r.out;
  auto missing = test::run_cli("info /nonexistent/x.obj");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("/nonexistent/x.obj: cannot open"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace globe
