// The .gimz coders on analytic geometry images: accuracy at the top rate, embedding (every prefix
// decodes, more bytes never hurt much), watertight remeshes at every rate and level, and the
// header's bad-input behaviour.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "compress_test_util.h"
#include "globe/compress/compress.h"
#include "globe/core/error.h"

namespace globe {
namespace {

struct Image {
  DomainGrid grid;
  std::vector<Vec3> positions;
  GeometryImageView view() const { return {grid.type, grid.n, positions, {}}; }
};

Image make_image(GimzCoder coder, int n, double bumps = 0.15) {
  Image im;
  im.grid = make_domain_grid(gimz_coder_domain(coder), n);
  im.positions = test::bumpy_image(im.grid, bumps);
  return im;
}

double rms_error(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double s = 0;
  for (size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]).squaredNorm();
  return std::sqrt(s / a.size());
}

double bbox_diagonal(const std::vector<Vec3>& p) {
  Vec3 lo = p[0], hi = p[0];
  for (const Vec3& q : p) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  return (hi - lo).norm();
}

class GimzTest : public ::testing::TestWithParam<GimzCoder> {};

TEST_P(GimzTest, TopRateIsWithinTheQuantizationStep) {
  const Image im = make_image(GetParam(), 32);
  for (int bits : {10, 16}) {
    const CompressResult c =
        compress_geometry_image(im.view(), {.coder = GetParam(), .quantization_bits = bits});
    EXPECT_FALSE(c.truncated);
    const DecompressResult d = decompress_geometry_image(c.bytes);
    EXPECT_FALSE(d.truncated);
    ASSERT_EQ(d.positions.size(), im.positions.size());
    const double step = bbox_diagonal(im.positions) * std::ldexp(1.0, -bits);
    double worst = 0;
    for (size_t s = 0; s < d.positions.size(); ++s)
      worst = std::max(worst, (d.positions[s] - im.positions[s]).cwiseAbs().maxCoeff());
    // Every coefficient is within one step; the synthesis spreads that over a few samples.
    EXPECT_LT(rms_error(d.positions, im.positions), step) << bits << " bits";
    EXPECT_LT(worst, 4 * step) << bits << " bits";
  }
}

TEST_P(GimzTest, EveryPrefixDecodesAndMoreBytesHelp) {
  const Image im = make_image(GetParam(), 32);
  const CompressResult full = compress_geometry_image(im.view(), {.coder = GetParam()});
  double previous = INFINITY;
  for (std::int64_t bytes : {60ll, 120ll, 250ll, 500ll, 1000ll, 2000ll, 4000ll, 8000ll}) {
    if (bytes > static_cast<std::int64_t>(full.bytes.size())) break;
    // A raw cut of the full stream, and a stream encoded for that budget.
    const DecompressResult cut = decompress_geometry_image(full.bytes, {.max_bytes = bytes});
    const CompressResult fit =
        compress_geometry_image(im.view(), {.coder = GetParam(), .max_bytes = bytes});
    EXPECT_LE(static_cast<std::int64_t>(fit.bytes.size()), bytes);
    const DecompressResult dfit = decompress_geometry_image(fit.bytes);
    const double e_cut = rms_error(cut.positions, im.positions);
    const double e_fit = rms_error(dfit.positions, im.positions);
    EXPECT_LT(e_cut, previous * 1.02) << bytes;
    EXPECT_NEAR(e_fit, e_cut, 0.15 * e_cut + 1e-9) << bytes;
    previous = e_cut;
    EXPECT_EQ(test::closed_genus0_problem(cut.remesh, /*require_outward=*/false), "")
        << bytes << " bytes";
  }
  EXPECT_LT(previous, 1e-3 * bbox_diagonal(im.positions));
}

TEST_P(GimzTest, ClosedGenus0AtEveryRateAndLevel) {
  const Image im = make_image(GetParam(), 16, 0.3);
  const CompressResult full = compress_geometry_image(im.view(), {.coder = GetParam()});
  for (std::int64_t bytes : {48ll, 52ll, 80ll, 200ll, 800ll, 0ll})
    for (int level = 0; level <= full.header.levels; ++level) {
      const DecompressResult d =
          decompress_geometry_image(full.bytes, {.max_bytes = bytes, .level = level});
      EXPECT_EQ(d.grid.n, 16 >> level);
      EXPECT_EQ(d.remesh.n_vertices(), d.grid.n_unique());
      EXPECT_EQ(test::closed_genus0_problem(d.remesh, /*require_outward=*/false), "")
          << bytes << " bytes, level " << level;
    }
}

TEST_P(GimzTest, MaskRoundTrips) {
  Image im = make_image(GetParam(), 16);
  std::vector<std::uint8_t> valid(im.positions.size(), 1);
  for (size_t s = 0; s < valid.size(); ++s)
    if (im.grid.points[s].z() > 0.6) valid[s] = 0;
  const GeometryImageView v{im.grid.type, im.grid.n, im.positions, valid};
  const CompressResult c = compress_geometry_image(v, {.coder = GetParam()});
  EXPECT_GT(c.header.mask_bytes, 0u);
  const DecompressResult d = decompress_geometry_image(c.bytes);
  EXPECT_EQ(d.valid, valid);
  EXPECT_LT(d.remesh.n_faces(), 2 * (d.grid.n_unique() - 2));  // faces at the hole dropped
}

INSTANTIATE_TEST_SUITE_P(Coders, GimzTest,
                         ::testing::Values(GimzCoder::Image, GimzCoder::Spherical),
                         [](const auto& info) { return gimz_coder_name(info.param); });

std::string error_of(std::span<const std::uint8_t> f, DecompressOptions o = {}) {
  try {
    decompress_geometry_image(f, o);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Gimz, BadInput) {
  const Image im = make_image(GimzCoder::Image, 8);
  const CompressResult c = compress_geometry_image(im.view());
  std::vector<std::uint8_t> f = c.bytes;
  const std::string text = "ply\nformat ascii 1.0\n";
  EXPECT_NE(error_of(std::vector<std::uint8_t>(text.begin(), text.end())).find("not a .gimz"),
            std::string::npos);
  for (size_t at : {5u, 9u, 20u, 41u, 45u}) {
    std::vector<std::uint8_t> bad = f;
    bad[at] ^= 0x10;
    EXPECT_NE(error_of(bad), "") << "byte " << at;
  }
  std::vector<std::uint8_t> bad = f;
  bad[30] ^= 1;
  EXPECT_NE(error_of(bad).find("header is damaged"), std::string::npos);
  EXPECT_NE(error_of(std::span(f).first(20)).find("cut off"), std::string::npos);
  EXPECT_NE(error_of(f, {.max_bytes = 30}).find("smaller than the .gimz header"),
            std::string::npos);
  try {
    compress_geometry_image(im.view(), {.max_bytes = 20});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot hold the .gimz header"), std::string::npos);
  }
  const Image octa = make_image(GimzCoder::Spherical, 8);
  EXPECT_THROW(compress_geometry_image(octa.view(), {.coder = GimzCoder::Image}), Error);
  const Image odd = make_image(GimzCoder::Spherical, 12);
  EXPECT_THROW(compress_geometry_image(odd.view(), {.coder = GimzCoder::Spherical}), Error);
}

TEST(Gimz, CutFileEqualsPrefixDecode) {
  const Image im = make_image(GimzCoder::Spherical, 16);
  const CompressResult c = compress_geometry_image(im.view(), {.coder = GimzCoder::Spherical});
  const size_t cut = c.bytes.size() / 3;
  const DecompressResult a = decompress_geometry_image(std::span(c.bytes).first(cut));
  const DecompressResult b = decompress_geometry_image(c.bytes, {.max_bytes = std::int64_t(cut)});
  EXPECT_TRUE(a.truncated);
  EXPECT_EQ(a.positions, b.positions);
}

TEST(Gimz, DISABLED_RateCurve) {
  for (GimzCoder coder : {GimzCoder::Image, GimzCoder::Spherical})
    for (int fp : {0, 4, 6, 8}) {
      const Image im = make_image(coder, 64);
      const CompressResult full =
          compress_geometry_image(im.view(), {.coder = coder, .frame_planes = fp});
      std::printf("%s fp %d full %zu bytes %.3f s\n", gimz_coder_name(coder).c_str(), fp,
                  full.bytes.size(), full.seconds);
      for (std::int64_t bytes : {250ll, 500ll, 1000ll, 2000ll, 4000ll, 8000ll, 16000ll}) {
        const DecompressResult d = decompress_geometry_image(full.bytes, {.max_bytes = bytes});
        std::printf(
            "  %6lld  %.2f dB\n", (long long)bytes,
            20 * std::log10(bbox_diagonal(im.positions) / rms_error(d.positions, im.positions)));
      }
    }
}

}  // namespace
}  // namespace globe
namespace globe {
TEST(Gimz, InputRemeshIsClosed) {
  for (GimzCoder coder : {GimzCoder::Image, GimzCoder::Spherical}) {
    const DomainGrid g = make_domain_grid(gimz_coder_domain(coder), 16);
    const std::vector<Vec3> p = test::bumpy_image(g, 0.3);
    EXPECT_EQ(test::closed_genus0_problem(gimz_remesh(g, p, {}), /*require_outward=*/false), "");
    std::vector<Vec3> q = g.points;
    EXPECT_EQ(test::closed_genus0_problem(gimz_remesh(g, q, {}), /*require_outward=*/false), "");
  }
}
}  // namespace globe
