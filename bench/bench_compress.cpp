// Geometry-image compression (issue 16): encode and decode of a 257 × 257 image, single thread,
// for both coders, at the whole stream (the top rate) and at 16 KB. The image is the bunny's
// (GLOBE_BUNNY_FLAT / GLOBE_BUNNY_OCTA = folders written by `globe remesh --domain flat-octa` /
// `octa -n 128`) or, without them, an analytic bumpy ellipsoid of the same size. Goal: ≤ 50 ms
// each. Draco's decode of the bunny is timed with hyperfine beside it (bench/RESULTS.md).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>

#include "globe/compress/compress.h"
#include "globe/gim/domain_grid.h"
#include "globe/gim/folder.h"

namespace {

struct Image {
  globe::DomainGrid grid;
  std::vector<globe::Vec3> positions;
};

const Image& image(globe::GimzCoder coder) {
  static std::map<int, Image> cache;
  auto it = cache.find(static_cast<int>(coder));
  if (it != cache.end()) return it->second;
  Image im;
  const char* env =
      std::getenv(coder == globe::GimzCoder::Image ? "GLOBE_BUNNY_FLAT" : "GLOBE_BUNNY_OCTA");
  if (env && std::filesystem::exists(env)) {
    globe::GeometryImageFolder f = globe::read_geometry_image_folder(env);
    im.grid = std::move(f.grid);
    im.positions = std::move(f.positions);
  } else {
    im.grid = globe::make_domain_grid(globe::gimz_coder_domain(coder), 128);
    for (const globe::Vec3& d : im.grid.points) {
      const globe::Vec3 u = d.normalized();
      const double r = 1.0 + 0.15 * std::sin(9.0 * u.x()) * std::cos(6.0 * u.y() + u.z());
      im.positions.push_back(globe::Vec3(1.6 * u.x(), u.y(), 0.7 * u.z()) * r);
    }
  }
  return cache.emplace(static_cast<int>(coder), std::move(im)).first->second;
}

void BM_Encode(benchmark::State& state) {
  const auto coder = static_cast<globe::GimzCoder>(state.range(0));
  const Image& im = image(coder);
  const globe::GeometryImageView view{im.grid.type, im.grid.n, im.positions, {}};
  std::size_t bytes = 0;
  for (auto _ : state) {
    const globe::CompressResult r =
        globe::compress_geometry_image(view, {.coder = coder, .max_bytes = state.range(1)});
    bytes = r.bytes.size();
    benchmark::DoNotOptimize(r.bytes.data());
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}

void BM_Decode(benchmark::State& state) {
  const auto coder = static_cast<globe::GimzCoder>(state.range(0));
  const Image& im = image(coder);
  const globe::GeometryImageView view{im.grid.type, im.grid.n, im.positions, {}};
  const globe::CompressResult c =
      globe::compress_geometry_image(view, {.coder = coder, .max_bytes = state.range(1)});
  const bool remesh = state.range(2) != 0;
  for (auto _ : state) {
    const globe::DecompressResult d = globe::decompress_geometry_image(c.bytes, {.remesh = remesh});
    benchmark::DoNotOptimize(d.positions.data());
  }
  state.counters["bytes"] = static_cast<double>(c.bytes.size());
}

}  // namespace

// Args: coder (0 image, 1 spherical), max bytes (0 = whole stream) [, build the remesh].
BENCHMARK(BM_Encode)
    ->Args({0, 0})
    ->Args({0, 16384})
    ->Args({1, 0})
    ->Args({1, 16384})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Decode)
    ->Args({0, 0, 0})
    ->Args({0, 16384, 0})
    ->Args({0, 16384, 1})
    ->Args({1, 0, 0})
    ->Args({1, 16384, 0})
    ->Args({1, 16384, 1})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
