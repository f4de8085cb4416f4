// Spherical parametrization benchmarks (issue 3): PM + parametrize_sphere on shipped models at
// several efforts and thread counts, plus stretch evaluation throughput. Counters report the
// stretch efficiency and the split PM / param seconds. Results: bench/RESULTS.md.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "globe/mesh/io.h"
#include "globe/mesh/shapes.h"
#include "globe/sphere/parametrize.h"

namespace {

globe::Mesh load(const std::string& name) {
  return globe::read_mesh(std::filesystem::path(GLOBE_SHARED_MODELS) / name);
}

void param_model(benchmark::State& state, const std::string& file) {
  const globe::Mesh mesh = load(file);
  globe::SphereParamOptions o;
  o.effort = static_cast<int>(state.range(0));
  o.threads = static_cast<int>(state.range(1));
  globe::SphereParamResult r;
  for (auto _ : state) {
    r = globe::parametrize_sphere(mesh, o);
    benchmark::DoNotOptimize(r.sphere_points.data());
  }
  state.counters["faces"] = mesh.n_faces();
  state.counters["efficiency"] = r.stretch_efficiency;
  state.counters["seconds_pm"] = r.seconds_pm;
  state.counters["seconds_param"] = r.seconds_param;
  state.counters["flipped"] = r.flipped_triangles;
}

void BM_ParamCow(benchmark::State& s) {
  param_model(s, "cow.obj");
}
void BM_ParamBunny7k(benchmark::State& s) {
  param_model(s, "bunny-7k.obj");
}
void BM_ParamBunny(benchmark::State& s) {
  param_model(s, "bunny.obj");
}

BENCHMARK(BM_ParamCow)
    ->Args({0, 1})
    ->Args({0, 2})
    ->Args({2, 2})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);
BENCHMARK(BM_ParamBunny7k)
    ->Args({0, 1})
    ->Args({0, 2})
    ->Args({2, 2})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);
BENCHMARK(BM_ParamBunny)->Args({0, 2})->Args({2, 2})->Unit(benchmark::kSecond)->Iterations(1);

// Throughput of the stretch metric: one full measure of an icosphere mapped radially.
void BM_MeasureStretch(benchmark::State& state) {
  const globe::Mesh m = globe::shapes::icosphere(static_cast<int>(state.range(0)));
  std::vector<globe::Vec3> s;
  for (const auto& p : m.positions) s.push_back(p.normalized());
  for (auto _ : state) benchmark::DoNotOptimize(globe::measure_stretch(m, s).stretch_efficiency);
  state.SetItemsProcessed(state.iterations() * m.n_faces());
}
BENCHMARK(BM_MeasureStretch)->Arg(4)->Arg(6);

}  // namespace

BENCHMARK_MAIN();
