// Smooth-surface benchmarks (issue 18): evaluating 1M points with normals on the CPU (target
// ≤ 0.2 s on 2 cores), the same 1024 × 1024 grid through the GLSL evaluator under whatever
// OpenGL the machine has (llvmpipe on CI; the time of one draw until glFinish), the two fits and
// the R = 1025 tessellation. The surface is spot's (../shared/models/spot.obj, effort-0
// parametrization), flat-octa n = 128: a 257 × 257 control grid.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <random>

#include "globe/mesh/io.h"
#include "globe/remesh/remesh.h"
#include "globe/smooth/glsl.h"
#include "globe/smooth/smooth.h"
#include "globe/sphere/parametrize.h"

namespace {

// spot's flat-octa images at n = 128 and 256 (one parametrization).
struct Spot {
  std::vector<globe::Vec3> image128, image256;
  globe::SmoothSurface surface;
};

const Spot& spot() {
  static const Spot s = [] {
    Spot out;
    // GLOBE_SHARED_MODELS (environment) overrides the checkout-relative models folder.
    const char* env = std::getenv("GLOBE_SHARED_MODELS");
    const globe::Mesh mesh =
        globe::read_mesh(std::filesystem::path(env ? env : GLOBE_SHARED_MODELS) / "spot.obj");
    const auto param = globe::parametrize_sphere(mesh, {.effort = 0});
    for (int n : {128, 256}) {
      globe::RemeshOptions ro;
      ro.domain = globe::DomainType::FlatOctahedron;
      ro.n = n;
      ro.metrics = false;
      ro.stretch_sm = false;
      (n == 128 ? out.image128 : out.image256) =
          globe::remesh_geometry_image(mesh, param.sphere_points, ro).samples.positions;
    }
    out.surface = globe::fit_smooth_surface(128, out.image128).surface;
    return out;
  }();
  return s;
}

void BM_SmoothEvaluate1M(benchmark::State& state) {
  const globe::SmoothSurface& s = spot().surface;
  std::vector<globe::Vec2> uv(1 << 20);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (auto& p : uv) p = globe::Vec2(U(rng), U(rng));
  std::vector<globe::SurfacePoint> out(uv.size());
  for (auto _ : state) {
    s.evaluate(uv, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["points"] = static_cast<double>(uv.size());
}
BENCHMARK(BM_SmoothEvaluate1M)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

// The GLSL evaluator on 1024 × 1024 = 1M grid points: the fastest of 5 draws, until glFinish.
void BM_SmoothShader1M(benchmark::State& state) {
  const globe::SmoothSurface& s = spot().surface;
  for (auto _ : state) {
    const globe::GlEvaluation g = globe::evaluate_smooth_surface_gl(s, 1024, 5);
    if (!g.available) {
      state.SkipWithError(("no OpenGL: " + g.unavailable_reason).c_str());
      return;
    }
    state.SetIterationTime(g.seconds_evaluate);
    state.counters["setup_s"] = g.seconds_setup;
    state.counters["readback_s"] = g.seconds_readback;
    state.SetLabel(g.renderer);
  }
}
BENCHMARK(BM_SmoothShader1M)->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(1);

void BM_SmoothFitInterpolate128(benchmark::State& state) {
  const auto& img = spot().image128;
  for (auto _ : state) {
    const auto r = globe::fit_smooth_surface(128, img);
    state.counters["cg_iterations"] = r.iterations;
  }
}
BENCHMARK(BM_SmoothFitInterpolate128)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_SmoothFitLeastSquares256To128(benchmark::State& state) {
  const auto& img = spot().image256;
  for (auto _ : state) {
    const auto r = globe::fit_smooth_surface(256, img, {.fit = globe::SmoothFit::LeastSquares});
    state.counters["cg_iterations"] = r.iterations;
  }
}
BENCHMARK(BM_SmoothFitLeastSquares256To128)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_SmoothTessellate1025(benchmark::State& state) {
  const globe::SmoothSurface& s = spot().surface;
  for (auto _ : state) {
    const auto t = globe::tessellate_smooth_surface(s, 1025);
    benchmark::DoNotOptimize(t.mesh.positions.data());
  }
}
BENCHMARK(BM_SmoothTessellate1025)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
