// The strip and the placement of models: a moved, scaled and turned copy of a model morphs into
// itself (every frame the same surface), and the strip's panels share one camera and frame.
#include <gtest/gtest.h>

#include "globe/core/error.h"
#include "globe/morph/morph.h"
#include "morph_fixtures.h"

namespace globe {
namespace {

MorphOptions small() {
  MorphOptions o;
  o.n = 16;
  o.frames = 0;
  o.alignment.search_rotations = 512;
  o.alignment.samples = 1024;
  return o;
}

TEST(MorphPlacement, AMovedScaledTurnedCopyMorphsIntoItself) {
  const Mesh a = test::bumpy_shape(3, 0);
  Mesh b = a;
  b.name = "copy";
  const Eigen::Quaterniond P = Eigen::Quaterniond(0.3, -0.5, 0.7, 0.2).normalized();
  for (Vec3& p : b.positions) p = Vec3(4, -2, 1) + 3.0 * (P * p);
  // The copy keeps the vertex order, so its map is the same.
  const std::vector<std::vector<Vec3>> maps = {test::radial_map(a), test::radial_map(a)};
  const std::vector<Mesh> meshes = {a, b};
  const MorphResult r = morph_parametrized(meshes, maps, small());
  const auto& rep = r.models[1];
  EXPECT_NEAR(rep.scale, 1.0 / 3.0, 1e-9);
  EXPECT_LT(rep.surface_rotation.angularDistance(P.conjugate()), 1e-6);
  EXPECT_LT(rep.rotation.angularDistance(Eigen::Quaterniond::Identity()), 1e-6);
  double worst = 0.0;
  for (Index v = 0; v < r.morph.n_vertices(); ++v)
    worst = std::max(worst, (r.morph.positions[1][v] - r.morph.positions[0][v]).norm());
  EXPECT_LT(worst, 1e-6);
  // normalize = false keeps the file's coordinates.
  MorphOptions keep = small();
  keep.normalize = false;
  const MorphResult k = morph_parametrized(meshes, maps, keep);
  EXPECT_EQ(k.models[1].scale, 1.0);
  double far = 0.0;
  for (Index v = 0; v < k.morph.n_vertices(); ++v)
    far = std::max(far, (k.morph.positions[1][v] - k.morph.positions[0][v]).norm());
  EXPECT_GT(far, 1.0);
}

TEST(MorphPlacement, GivenMapsAreCheckedAndNotParametrizedAgain) {
  const Mesh a = test::bumpy_shape(2, 0), b = test::bumpy_shape(2, 1);
  const std::vector<Mesh> meshes = {a, b};
  std::vector<std::vector<Vec3>> maps = {test::radial_map(a), test::radial_map(b)};
  const MorphResult r = morph_parametrized(meshes, maps, small());
  EXPECT_EQ(r.sphere_points[0], maps[0]);  // model 0 is neither moved nor re-parametrized
  EXPECT_EQ(r.models[0].flipped_triangles, 0);
  maps[1].pop_back();
  try {
    morph_parametrized(meshes, maps, small());
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "bumpy1: " + std::to_string(b.n_vertices() - 1) +
                                         " sphere points for " + std::to_string(b.n_vertices()) +
                                         " vertices; pass the parametrization of this "
                                         "mesh");
  }
  maps[1] = test::radial_map(b);
  std::swap(maps[1][b.faces[0][0]], maps[1][b.faces[0][1]]);  // folds the faces around them
  EXPECT_THROW(morph_parametrized(meshes, maps, small()), Error);
}

TEST(MorphStrip, PanelsShareOneCameraAndFrame) {
  const Mesh a = test::bumpy_shape(3, 0), b = test::bumpy_shape(3, 1);
  const std::vector<Mesh> meshes = {a, a};
  const std::vector<std::vector<Vec3>> maps = {test::radial_map(a), test::radial_map(a)};
  MorphOptions o = small();
  const MorphResult same = morph_parametrized(meshes, maps, o);
  MorphStripOptions so;
  so.panels = 3;
  so.panel_size = 64;
  so.gap = 2;
  const Picture p = morph_strip(same.morph, so);
  ASSERT_EQ(p.width, 3 * 64 + 2 * 2);
  // Cropped to the rows the panels draw on (the bumpy shape is wider than high in this view).
  ASSERT_GT(p.height, 16);
  ASSERT_LE(p.height, 64);
  ASSERT_EQ(p.rgb.size(), std::size_t(p.width) * p.height * 3);
  // One shape: every panel is the same picture, and shows the surface.
  int covered = 0;
  for (int y = 0; y < p.height; ++y)
    for (int x = 0; x < 64; ++x)
      for (int c = 0; c < 3; ++c) {
        const auto at = [&](int panel) { return p.rgb[(y * p.width + panel * 66 + x) * 3 + c]; };
        EXPECT_EQ(at(0), at(1));
        EXPECT_EQ(at(0), at(2));
        covered += c == 0 && at(0) != 255;
      }
  EXPECT_GT(covered, 64 * 64 / 10);
  // A model twice the size (kept as is): the first panel, framed for both, covers less.
  Mesh big = b;
  for (Vec3& q : big.positions) q *= 2.0;
  o.normalize = false;
  const std::vector<Mesh> pair = {a, big};
  const std::vector<std::vector<Vec3>> pair_maps = {test::radial_map(a), test::radial_map(big)};
  const Picture q = morph_strip(morph_parametrized(pair, pair_maps, o).morph, so);
  auto coverage = [&](int panel) {
    int n = 0;
    for (int y = 0; y < q.height; ++y)
      for (int x = 0; x < 64; ++x) n += q.rgb[(y * q.width + panel * 66 + x) * 3] != 255;
    return n;
  };
  EXPECT_LT(2 * coverage(0), coverage(2));
  so.panels = 1;
  EXPECT_THROW(morph_strip(same.morph, so), Error);
  so.panels = 0;
  EXPECT_EQ(morph_strip(same.morph, so).width, 0);
}

}  // namespace
}  // namespace globe
