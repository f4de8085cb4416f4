// Rendering speed (issue: `globe render` of a 131k-face remesh at 1024² within 1 s): the remesh
// of data/spot.obj at the default octa n = 128 (65,538 vertices, 131,072 faces), made once at
// start-up (effort 0, no metrics), rendered by render_mesh at 1024² with 1 and 2² samples per
// pixel, with the wireframe, in perspective; PNG encoding alone; and render_file, which is all
// of `globe render DIR` (reading remesh.ply, rendering, writing the PNG). Results:
// bench/RESULTS.md.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "globe/mesh/io.h"
#include "globe/remesh/remesh.h"
#include "globe/render/figures.h"
#include "globe/render/render.h"
#include "globe/sphere/parametrize.h"

namespace {

namespace fs = std::filesystem;

const globe::Mesh& spot_remesh() {
  static const globe::Mesh remesh = [] {
    const globe::Mesh spot = globe::read_mesh(fs::path(GLOBE_SOURCE_DATA) / "spot.obj");
    globe::RemeshOptions o;
    o.metrics = false;
    globe::SphereParamOptions po;
    po.effort = 0;
    const auto param = globe::parametrize_sphere(spot, globe::remesh_param_options(o, po));
    return globe::remesh_geometry_image(spot, param.sphere_points, o).remesh.mesh;
  }();
  return remesh;
}

void render(benchmark::State& state, int supersample, bool wireframe, double fov) {
  const globe::Mesh& mesh = spot_remesh();
  globe::RenderOptions o;
  o.supersample = supersample;
  o.wireframe = wireframe;
  o.view.fov_degrees = fov;
  for (auto _ : state) {
    globe::RenderResult r = globe::render_mesh(mesh, o);
    benchmark::DoNotOptimize(r.picture.rgb.data());
  }
  state.counters["faces"] = mesh.n_faces();
}
BENCHMARK_CAPTURE(render, ss1, 1, false, 0.0)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(render, ss2, 2, false, 0.0)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(render, ss2_wireframe, 2, true, 0.0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(render, ss2_perspective, 2, false, 40.0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void encode_png(benchmark::State& state) {
  const globe::Picture p = globe::render_mesh(spot_remesh()).picture;
  for (auto _ : state) benchmark::DoNotOptimize(globe::encode_png(p).size());
}
BENCHMARK(encode_png)->Unit(benchmark::kMillisecond)->UseRealTime();

void render_file(benchmark::State& state) {
  const fs::path dir = fs::temp_directory_path() / "globe_bench_render";
  fs::create_directories(dir);
  globe::write_mesh(spot_remesh(), dir / "remesh.ply", {.binary = true});
  for (auto _ : state) {
    globe::RenderResult r = globe::render_file(dir, dir / "picture.png");
    benchmark::DoNotOptimize(r.drawn_faces);
  }
  fs::remove_all(dir);
}
BENCHMARK(render_file)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
