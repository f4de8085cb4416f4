// Progressive mesh on every closed genus-0 model of ../shared/models (top folder *.obj): the base
// is a proper tetrahedron, every intermediate mesh is a closed genus-0 manifold (checked after
// every vsplit on small models, at ~50 evenly spaced steps on large ones, plus a local check of
// the split vertices after every step), and the full expansion reproduces the input exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "globe/mesh/io.h"
#include "globe/pm/pm_file.h"
#include "globe/pm/progressive_mesh.h"
#include "pm_test_util.h"
#include "support/fixtures.h"

namespace globe {
namespace {

std::vector<std::string> closed_models() {
  std::vector<std::string> names;
  const auto dir = test::shared_models_dir();
  if (!std::filesystem::exists(dir)) return {"(none)"};
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().extension() == ".obj") names.push_back(entry.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

class PmOnModel : public ::testing::TestWithParam<std::string> {};

TEST_P(PmOnModel, ReachesTetrahedronAndReproducesInput) {
  GLOBE_REQUIRE_SHARED_MODELS();
  const Mesh mesh = read_mesh(test::shared_models_dir() / (GetParam() + ".obj"));
  auto result = build_progressive_mesh(mesh);
  EXPECT_EQ(result.n_collapses, mesh.n_vertices() - 4);
  // The strict geometric pass should do almost all the work; the fallbacks are for the end.
  EXPECT_LT(result.n_relaxed_collapses + result.n_topology_collapses, 200)
      << "relaxed " << result.n_relaxed_collapses << " topology " << result.n_topology_collapses;
  test::expect_valid_pm(mesh, result.pm, 4, mesh.n_vertices() <= 3000 ? 0 : 50);
}

INSTANTIATE_TEST_SUITE_P(SharedModels, PmOnModel, ::testing::ValuesIn(closed_models()),
                         [](const auto& info) {
                           std::string name = info.param;
                           for (char& c : name)
                             if (!isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

TEST(PmFileOnModel, RoundTripsBunny7k) {
  GLOBE_REQUIRE_SHARED_MODELS();
  const Mesh mesh = read_mesh(test::shared_models_dir() / "bunny-7k.obj");
  auto pm = build_progressive_mesh(mesh).pm;
  const auto path = test::temp_dir() / "bunny.pm";
  write_progressive_mesh(pm, path);
  ProgressiveMesh back = read_progressive_mesh(path);
  Mesh full = expand_progressive_mesh(back);
  EXPECT_EQ(full.faces, mesh.faces);
  EXPECT_EQ(full.positions, mesh.positions);
}

}  // namespace
}  // namespace globe
