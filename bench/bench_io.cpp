// Mesh I/O and analysis speed: reading the shared bunny (2.4 MB OBJ) and igea (9.5 MB OBJ),
// reading/writing binary PLY, analyze_mesh and prepare_pipeline_input. Targets (issue 2 / mesh
// brief): bunny OBJ well under 0.5 s, igea OBJ under 1.5 s. Results: bench/RESULTS.md.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "globe/mesh/analysis.h"
#include "globe/mesh/io.h"
#include "globe/mesh/validate.h"

namespace {

namespace fs = std::filesystem;

fs::path model(const char* name) {
  return fs::path(GLOBE_SHARED_MODELS) / name;
}

void read_obj(benchmark::State& state, const char* name) {
  if (!fs::exists(model(name))) {
    state.SkipWithError("shared models not found");
    return;
  }
  for (auto _ : state) {
    globe::Mesh m = globe::read_mesh(model(name));
    benchmark::DoNotOptimize(m.faces.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(fs::file_size(model(name))));
}
BENCHMARK_CAPTURE(read_obj, bunny, "bunny.obj")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(read_obj, igea, "igea.obj")->Unit(benchmark::kMillisecond);

void ply_round_trip(benchmark::State& state, const char* name, bool binary) {
  if (!fs::exists(model(name))) {
    state.SkipWithError("shared models not found");
    return;
  }
  const globe::Mesh m = globe::read_mesh(model(name));
  const fs::path out = fs::temp_directory_path() / (std::string("globe-bench-") + name + ".ply");
  for (auto _ : state) {
    globe::write_mesh(m, out, {.binary = binary});
    globe::Mesh r = globe::read_mesh(out);
    benchmark::DoNotOptimize(r.faces.data());
  }
  fs::remove(out);
}
BENCHMARK_CAPTURE(ply_round_trip, bunny_binary, "bunny.obj", true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(ply_round_trip, bunny_ascii, "bunny.obj", false)->Unit(benchmark::kMillisecond);

void write_obj(benchmark::State& state, const char* name) {
  if (!fs::exists(model(name))) {
    state.SkipWithError("shared models not found");
    return;
  }
  const globe::Mesh m = globe::read_mesh(model(name));
  const fs::path out = fs::temp_directory_path() / (std::string("globe-bench-w-") + name);
  for (auto _ : state) globe::write_mesh(m, out);
  fs::remove(out);
}
BENCHMARK_CAPTURE(write_obj, igea, "igea.obj")->Unit(benchmark::kMillisecond);

void analyze(benchmark::State& state, const char* name) {
  if (!fs::exists(model(name))) {
    state.SkipWithError("shared models not found");
    return;
  }
  const globe::Mesh m = globe::read_mesh(model(name));
  for (auto _ : state) {
    globe::MeshInfo info = globe::analyze_mesh(m);
    benchmark::DoNotOptimize(info.edges);
  }
}
BENCHMARK_CAPTURE(analyze, bunny, "bunny.obj")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(analyze, igea, "igea.obj")->Unit(benchmark::kMillisecond);

void prepare(benchmark::State& state, const char* name) {
  if (!fs::exists(model(name))) {
    state.SkipWithError("shared models not found");
    return;
  }
  const globe::Mesh m = globe::read_mesh(model(name));
  for (auto _ : state) {
    globe::PreparedMesh p = globe::prepare_pipeline_input(m);
    benchmark::DoNotOptimize(p.mesh.faces.data());
  }
}
BENCHMARK_CAPTURE(prepare, bunny, "bunny.obj")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
