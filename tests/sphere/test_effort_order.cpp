// Issue 21's "effort means more quality": on small shared models, each effort's S → M efficiency
// is at least the one below it's − 1e-4 (parametrize_schedule.h says why the rows from the
// default up hold it by construction; rows 0..2 differ in their paths, so theirs is measured).
#include <gtest/gtest.h>

#include <array>
#include <string>

#include "globe/mesh/io.h"
#include "globe/pm/progressive_mesh.h"
#include "globe/sphere/parametrize.h"
#include "support/fixtures.h"

namespace globe {
namespace {

// Per model: the efficiency of effort e is >= that of effort e - 1 minus this.
constexpr double kOrderSlack = 1e-4;

void expect_efforts_ordered(const std::string& file) {
  const Mesh m = read_mesh(test::shared_models_dir() / file);
  const ProgressiveMeshResult pm = build_progressive_mesh(m);
  std::array<double, kParamSchedules.size()> eff{};
  for (std::size_t e = 0; e < eff.size(); ++e) {
    const SphereParamResult r = parametrize_sphere(m, pm.pm, {.effort = static_cast<int>(e)});
    EXPECT_EQ(r.flipped_triangles, 0) << file << " effort " << e;
    eff[e] = r.stretch_efficiency;
    if (e > 0) {
      EXPECT_GE(eff[e], eff[e - 1] - kOrderSlack)
          << file << ": effort " << e << " ends at " << eff[e] << ", effort " << e - 1 << " at "
          << eff[e - 1];
    }
  }
  // The higher efforts must buy something: effort 5 above the default.
  EXPECT_GT(eff[5], eff[2]) << file;
}

// knight: on c72e026 effort 3 ended at 0.31756, below the default's 0.31921.
TEST(EffortOrder, Knight) {
  GLOBE_REQUIRE_SHARED_MODELS();
  expect_efforts_ordered("knight.obj");
}

TEST(EffortOrder, Dinosaur4k) {
  GLOBE_REQUIRE_SHARED_MODELS();
  expect_efforts_ordered("dinosaur-4k.obj");
}

TEST(EffortOrder, Spot) {
  GLOBE_REQUIRE_SHARED_MODELS();
  expect_efforts_ordered("spot.obj");
}

}  // namespace
}  // namespace globe
