// Morphing speed (issue: interpolating and writing 30 frames of two 257² geometry images in
// ≤ 2 s, parametrization excluded). Two star-shaped surfaces over an icosphere (their sphere map
// is exact, so no parametrization is needed) sampled on the octahedron's 257 × 257 image; each
// iteration blends 30 frames (positions, normals recomputed) and writes them as binary PLY.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "globe/mesh/io.h"
#include "globe/mesh/shapes.h"
#include "globe/morph/morphable.h"
#include "globe/remesh/remesh.h"

namespace {

globe::Mesh shape(int variant) {
  globe::Mesh m = globe::shapes::icosphere(5);
  for (globe::Vec3& p : m.positions) {
    const globe::Vec3 s = p.normalized();
    p = (1.0 + 0.2 * s.x() + 0.1 * std::sin(3.0 * s.y() + variant)) * s;
  }
  return m;
}

const globe::MorphableGeometryImage& morph_257() {
  static const globe::MorphableGeometryImage morph = [] {
    globe::RemeshOptions ro;
    ro.n = 128;  // the octahedron image is (2n + 1)² = 257²
    ro.split = globe::CellSplit::Domain;
    const globe::RemeshDomain domain = globe::prepare_remesh_domain(ro);
    std::vector<globe::SurfaceSamples> samples;
    for (int v = 0; v < 2; ++v) {
      const globe::Mesh m = shape(v);
      std::vector<globe::Vec3> s;
      for (const auto& p : m.positions) s.push_back(p.normalized());
      samples.push_back(globe::sample_surface(m, s, domain.sphere_points));
    }
    const std::vector<std::string> names = {"a", "b"};
    return globe::make_morphable(domain.grid, samples, names);
  }();
  return morph;
}

void BM_Morph30FramesOf257(benchmark::State& state) {
  const auto& morph = morph_257();
  const auto dir = std::filesystem::temp_directory_path() / "globe-bench-morph";
  std::filesystem::create_directories(dir);
  const auto weights = globe::morph_path_weights(2, 30);
  for (auto _ : state) {
    for (size_t f = 0; f < weights.size(); ++f) {
      const globe::Mesh frame = globe::morph_mesh(morph, weights[f]);
      char name[32];
      std::snprintf(name, sizeof name, "frame_%03zu.ply", f);
      globe::write_mesh(frame, dir / name, {.binary = true});
    }
  }
  state.counters["vertices"] = morph.n_vertices();
  state.counters["faces"] = morph.n_faces();
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_Morph30FramesOf257)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_MorphGlbOf257(benchmark::State& state) {
  const auto& morph = morph_257();
  const auto path = std::filesystem::temp_directory_path() / "globe-bench-morph.glb";
  for (auto _ : state) globe::write_morph_glb(path, morph);
  std::filesystem::remove(path);
}
BENCHMARK(BM_MorphGlbOf257)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
