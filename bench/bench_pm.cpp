// Progressive-mesh construction speed (issue 2, Speed): bunny (69,630 faces), igea (268,686
// faces), a scaling table at ~10K / 70K / 270K faces on real models (max-planck, bunny, igea) and
// on icospheres (20K / 82K / 328K faces), plus a full PmRefiner pass and the .pm encode/decode.
// Results: bench/RESULTS.md.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <string>

#include "globe/mesh/io.h"
#include "globe/mesh/shapes.h"
#include "globe/pm/pm_file.h"
#include "globe/pm/progressive_mesh.h"

namespace {

const globe::Mesh* model(const std::string& name) {
  static std::map<std::string, globe::Mesh> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return &it->second;
  const auto path = std::filesystem::path(GLOBE_SHARED_MODELS) / (name + ".obj");
  if (!std::filesystem::exists(path)) return nullptr;
  return &(cache[name] = globe::read_mesh(path));
}

void build_on(benchmark::State& state, const globe::Mesh* mesh) {
  if (!mesh) {
    state.SkipWithError("model not found in ../shared/models");
    return;
  }
  globe::Index collapses = 0;
  for (auto _ : state) {
    auto result = globe::build_progressive_mesh(*mesh);
    collapses = result.n_collapses;
    benchmark::DoNotOptimize(result.pm.vsplits.data());
  }
  state.counters["faces"] = mesh->n_faces();
  state.counters["collapses"] = collapses;
  state.counters["us_per_collapse"] =
      benchmark::Counter(static_cast<double>(collapses) * state.iterations(),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_BuildModel(benchmark::State& state, const char* name) {
  build_on(state, model(name));
}
BENCHMARK_CAPTURE(BM_BuildModel, max_planck_10k, "max-planck")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BuildModel, bunny_70k, "bunny")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BuildModel, igea_270k, "igea")->Unit(benchmark::kMillisecond)->Iterations(2);

void BM_BuildIcosphere(benchmark::State& state) {
  static std::map<int, globe::Mesh> cache;
  const int level = static_cast<int>(state.range(0));
  if (!cache.count(level)) cache[level] = globe::shapes::icosphere(level);
  build_on(state, &cache[level]);
}
BENCHMARK(BM_BuildIcosphere)->Arg(5)->Arg(6)->Arg(7)->Unit(benchmark::kMillisecond);

void BM_RefineAll(benchmark::State& state, const char* name) {
  const globe::Mesh* mesh = model(name);
  if (!mesh) {
    state.SkipWithError("model not found");
    return;
  }
  const auto pm = globe::build_progressive_mesh(*mesh).pm;
  for (auto _ : state) {
    globe::PmRefiner refiner(pm);
    while (refiner.refine()) {
    }
    benchmark::DoNotOptimize(refiner.faces().data());
  }
  state.counters["vsplits"] = pm.n_vsplits();
}
BENCHMARK_CAPTURE(BM_RefineAll, bunny, "bunny")->Unit(benchmark::kMillisecond);

void BM_EncodeDecode(benchmark::State& state, const char* name) {
  const globe::Mesh* mesh = model(name);
  if (!mesh) {
    state.SkipWithError("model not found");
    return;
  }
  const auto pm = globe::build_progressive_mesh(*mesh).pm;
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string encoded = globe::encode_progressive_mesh(pm);
    bytes = encoded.size();
    auto back = globe::decode_progressive_mesh(encoded);
    benchmark::DoNotOptimize(back.vsplits.data());
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}
BENCHMARK_CAPTURE(BM_EncodeDecode, bunny, "bunny")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
