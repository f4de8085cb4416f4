// Both coders on five real closed genus-0 models (parametrized here, remeshed at n = 32): the
// decoded remesh is a closed genus-0 manifold at every rate and every level, the top rate is as
// accurate as the uncompressed remesh, and more bytes give a better surface. Label: long.
#include <gtest/gtest.h>

#include "../compress/compress_test_util.h"
#include "globe/compress/compress.h"
#include "globe/mesh/io.h"
#include "globe/metrics/compare.h"
#include "globe/remesh/remesh.h"
#include "globe/sphere/parametrize.h"
#include "support/fixtures.h"

namespace globe {
namespace {

class CompressModels : public ::testing::TestWithParam<const char*> {};

TEST_P(CompressModels, ClosedAtEveryRateAndLevelBothCoders) {
  GLOBE_REQUIRE_SHARED_MODELS();
  const Mesh mesh = read_mesh(test::shared_models_dir() / GetParam());
  SphereParamOptions po;
  po.effort = 0;
  const SphereParamResult param = parametrize_sphere(mesh, po);
  for (GimzCoder coder : {GimzCoder::Image, GimzCoder::Spherical}) {
    RemeshOptions ro;
    ro.domain = gimz_coder_domain(coder);
    ro.n = 32;
    ro.metrics = false;
    ro.stretch_sm = false;
    const RemeshResult r = remesh_geometry_image(mesh, param.sphere_points, ro);
    const GeometryImageView view{r.grid.type, r.grid.n, r.samples.positions, r.samples.valid};
    const CompressResult c = compress_geometry_image(view, {.coder = coder});
    const CompareOptions co{.samples = 50'000};
    const double psnr_remesh =
        compare_meshes(mesh, gimz_remesh(r.grid, r.samples.positions, {}), co).psnr_db;
    double previous = 0;
    for (std::int64_t bytes : {100ll, 400ll, 1600ll, 6400ll, 0ll}) {
      for (int level = 0; level <= c.header.levels; ++level) {
        const DecompressResult d =
            decompress_geometry_image(c.bytes, {.max_bytes = bytes, .level = level});
        ASSERT_EQ(test::closed_genus0_problem(d.remesh, /*require_outward=*/false), "")
            << GetParam() << " " << gimz_coder_name(coder) << " " << bytes << " bytes, level "
            << level;
        if (level > 0) continue;
        const double psnr = compare_meshes(mesh, d.remesh, co).psnr_db;
        EXPECT_GT(psnr, previous - 0.3) << bytes;
        previous = psnr;
      }
    }
    // The top rate (step = diagonal / 2^16) is as accurate as the image it encodes.
    EXPECT_NEAR(previous, psnr_remesh, 0.2) << GetParam() << " " << gimz_coder_name(coder);
  }
}

INSTANTIATE_TEST_SUITE_P(Models, CompressModels,
                         ::testing::Values("knight.obj", "dinosaur-4k.obj", "cow.obj", "spot.obj",
                                           "bunny-7k.obj"),
                         [](const auto& info) {
                           std::string s = info.param;
                           s = s.substr(0, s.find('.'));
                           for (char& ch : s)
                             if (ch == '-') ch = '_';
                           return s;
                         });

}  // namespace
}  // namespace globe
