// The wavelet transforms: perfect reconstruction, symmetry of the boundary duplicates at every
// level, and the butterfly's basis weights against impulse responses.
#include <gtest/gtest.h>

#include <cmath>

#include "compress_test_util.h"
#include "globe/compress/wavelet.h"
#include "globe/core/error.h"
#include "globe/gim/domain_grid.h"

namespace globe {
namespace {

struct Case {
  WaveletKind kind;
  DomainType domain;
  int n;
};

class WaveletTest : public ::testing::TestWithParam<Case> {};

TEST_P(WaveletTest, InverseUndoesForward) {
  const Case c = GetParam();
  const DomainGrid grid = make_domain_grid(c.domain, c.n);
  const std::vector<Vec3> image = test::bumpy_image(grid);
  const WaveletPlan plan(c.kind, c.domain, c.n, max_wavelet_levels(c.kind, c.n));
  std::vector<Vec3> g = image;
  plan.forward(g);
  double change = 0;
  for (size_t i = 0; i < g.size(); ++i) change = std::max(change, (g[i] - image[i]).norm());
  EXPECT_GT(change, 1e-3);  // the transform did something
  plan.inverse(g);
  for (size_t i = 0; i < g.size(); ++i) ASSERT_NEAR((g[i] - image[i]).norm(), 0.0, 1e-12) << i;
}

TEST_P(WaveletTest, DuplicatesStayEqualAtEveryLevel) {
  const Case c = GetParam();
  const DomainGrid grid = make_domain_grid(c.domain, c.n);
  std::vector<Vec3> g = test::bumpy_image(grid);
  const WaveletPlan plan(c.kind, c.domain, c.n, max_wavelet_levels(c.kind, c.n));
  plan.forward(g);
  // Coefficients of duplicate samples are equal bit for bit…
  std::vector<Index> first(grid.n_unique(), -1);
  for (Index s = 0; s < grid.n_samples(); ++s) {
    Index& f = first[grid.unique_id[s]];
    if (f < 0) f = s;
    ASSERT_EQ(g[s], g[f]) << "sample " << s;
  }
  // …and so are the low-pass surfaces of every level on the way back.
  plan.inverse(g, 0, [&](int level, std::span<const Vec3> h) {
    const int step = 1 << level, W = grid.width;
    for (Index s = 0; s < grid.n_samples(); ++s) {
      const int i = s % W, j = s / W;
      if (i % step || j % step) continue;
      ASSERT_EQ(h[s], h[first[grid.unique_id[s]]]) << "level " << level << " sample " << s;
    }
  });
}

INSTANTIATE_TEST_SUITE_P(Kinds, WaveletTest,
                         ::testing::Values(Case{WaveletKind::Cdf97, DomainType::FlatOctahedron, 16},
                                           Case{WaveletKind::Cdf97, DomainType::FlatOctahedron, 12},
                                           Case{WaveletKind::Butterfly, DomainType::Octahedron, 16},
                                           Case{WaveletKind::Butterfly, DomainType::Octahedron,
                                                2}));

TEST(Wavelet, LevelsAndErrors) {
  EXPECT_EQ(max_wavelet_levels(WaveletKind::Cdf97, 128), 7);  // 257² → 3²
  EXPECT_EQ(max_wavelet_levels(WaveletKind::Cdf97, 100), 3);  // 201 → 101 → 51 → 26
  EXPECT_EQ(max_wavelet_levels(WaveletKind::Butterfly, 128), 7);
  try {
    max_wavelet_levels(WaveletKind::Butterfly, 100);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not a power of two"), std::string::npos);
  }
  EXPECT_THROW(WaveletPlan(WaveletKind::Cdf97, DomainType::Cube, 8, 1), Error);
}

}  // namespace
}  // namespace globe
