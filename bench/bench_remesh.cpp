// Remeshing benchmarks (issue 5): sampling a 257×257 octahedron geometry image from an already
// parametrized bunny (target ≤ 0.2 s), `compare` with 10^6 samples per side (target ≤ 3 s), and
// the whole remesh stage after parametrization. The bunny is parametrized once per run (effort 2)
// unless GLOBE_BUNNY_PARAM names an existing parametrization PLY.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "globe/gim/domain_grid.h"
#include "globe/mesh/io.h"
#include "globe/metrics/compare.h"
#include "globe/remesh/remesh.h"
#include "globe/remesh/sample.h"
#include "globe/sphere/locate.h"
#include "globe/sphere/parametrize.h"

namespace {

struct Bunny {
  globe::Mesh mesh;
  std::vector<globe::Vec3> sphere;
  globe::DomainGrid grid;
  std::vector<globe::Vec3> queries;
  globe::Mesh remesh;
};

const Bunny* bunny() {
  static const Bunny* b = [] {
    auto* out = new Bunny;
    const std::filesystem::path path = std::filesystem::path(GLOBE_SHARED_MODELS) / "bunny.obj";
    if (!std::filesystem::exists(path)) return static_cast<Bunny*>(nullptr);
    // GLOBE_BUNNY_PARAM=PREFIX.ply (from `globe param`) skips the minutes-long parametrization.
    if (const char* ply = std::getenv("GLOBE_BUNNY_PARAM")) {
      globe::ReadReport rep;
      out->mesh = globe::read_mesh(ply, {}, &rep);
      const auto& p = rep.vertex_properties;
      for (std::size_t v = 0; v < out->mesh.positions.size(); ++v)
        out->sphere.push_back(
            globe::Vec3(p.at("sx")[v], p.at("sy")[v], p.at("sz")[v]).normalized());
    } else {
      out->mesh = globe::read_mesh(path);
      out->sphere = globe::parametrize_sphere(out->mesh).sphere_points;
    }
    out->grid = globe::make_domain_grid(globe::DomainType::Octahedron, 128);
    out->queries = globe::grid_sphere_points(out->grid, globe::DomainMap(out->grid.type));
    const globe::SurfaceSamples s = globe::sample_surface(out->mesh, out->sphere, out->queries);
    out->remesh = globe::build_remesh(out->grid, s).mesh;
    return out;
  }();
  return b;
}

void BM_SampleOcta257Bunny(benchmark::State& state) {
  const Bunny* b = bunny();
  if (!b) {
    state.SkipWithError("shared models not found");
    return;
  }
  for (auto _ : state) {
    const globe::SurfaceSamples s = globe::sample_surface(b->mesh, b->sphere, b->queries);
    benchmark::DoNotOptimize(s.positions.data());
  }
  state.counters["samples"] = static_cast<double>(b->queries.size());
}
BENCHMARK(BM_SampleOcta257Bunny)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_LocatorBuildBunny(benchmark::State& state) {
  const Bunny* b = bunny();
  if (!b) {
    state.SkipWithError("shared models not found");
    return;
  }
  for (auto _ : state) {
    globe::SphereLocator loc(b->sphere, b->mesh.faces);
    benchmark::DoNotOptimize(loc.resolution());
  }
}
BENCHMARK(BM_LocatorBuildBunny)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Compare1MBunnyVsRemesh(benchmark::State& state) {
  const Bunny* b = bunny();
  if (!b) {
    state.SkipWithError("shared models not found");
    return;
  }
  for (auto _ : state) {
    const globe::CompareResult r =
        globe::compare_meshes(b->mesh, b->remesh, {.samples = 1'000'000});
    benchmark::DoNotOptimize(r.psnr_db);
    state.counters["psnr_db"] = r.psnr_db;
  }
}
BENCHMARK(BM_Compare1MBunnyVsRemesh)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RemeshStageOctaBunny(benchmark::State& state) {
  const Bunny* b = bunny();
  if (!b) {
    state.SkipWithError("shared models not found");
    return;
  }
  for (auto _ : state) {
    const globe::RemeshResult r = globe::remesh_geometry_image(b->mesh, b->sphere, {});
    benchmark::DoNotOptimize(r.accuracy.psnr_db);
    state.counters["psnr_db"] = r.accuracy.psnr_db;
    state.counters["eff_dm"] = r.stretch_dm.efficiency;
  }
}
BENCHMARK(BM_RemeshStageOctaBunny)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

// The remesh stage without the accuracy measurement, per cell split (arg 0 = domain, 1 = shorter,
// 2 = center): the cost of the centre split's extra sample per cell.
void BM_RemeshNoMetricsOctaBunny(benchmark::State& state) {
  const Bunny* b = bunny();
  if (!b) {
    state.SkipWithError("shared models not found");
    return;
  }
  globe::RemeshOptions o;
  o.metrics = false;
  o.stretch_sm = false;
  o.split = static_cast<globe::CellSplit>(state.range(0));
  for (auto _ : state) {
    const globe::RemeshResult r = globe::remesh_geometry_image(b->mesh, b->sphere, o);
    benchmark::DoNotOptimize(r.remesh.mesh.faces.data());
    state.counters["seconds_remesh"] = r.seconds_remesh;
  }
}
BENCHMARK(BM_RemeshNoMetricsOctaBunny)
    ->Arg(0)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
