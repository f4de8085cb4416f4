// Metrics benchmarks (issue 5, Table 3): `compare` with 10^6 samples per side (target ≤ 3 s wall on
// 2 cores) on the bunny against a remesh, with 1 and 2 TBB threads, its two halves (hierarchy
// build, one-sided distance), and stretch_efficiency_dm on an octahedron n = 128 tessellation
// (131,072 triangles, the size of the paper's octa remesh).
// The remesh is GLOBE_BUNNY_REMESH (e.g. remesh.ply of `globe remesh bunny.obj --domain octa
// -n 128`) when set, else the shipped bunny-7k.obj stands in for it (a coarser B: faster).
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <cstdlib>
#include <filesystem>

#include "globe/mesh/io.h"
#include "globe/mesh/shapes.h"
#include "globe/metrics/compare.h"
#include "globe/metrics/stretch_dm.h"
#include "globe/metrics/triangle_bvh.h"

namespace {

struct Pair {
  globe::Mesh a, b;
};

const Pair* bunny_pair() {
  static const Pair* p = []() -> Pair* {
    const std::filesystem::path dir(GLOBE_SHARED_MODELS);
    if (!std::filesystem::exists(dir / "bunny.obj")) return nullptr;
    auto* out = new Pair;
    out->a = globe::read_mesh(dir / "bunny.obj");
    const char* remesh = std::getenv("GLOBE_BUNNY_REMESH");
    out->b = globe::read_mesh(remesh ? std::filesystem::path(remesh) : dir / "bunny-7k.obj");
    return out;
  }();
  return p;
}

// Arg: TBB threads (1 or 2).
void BM_Compare1MBunny(benchmark::State& state) {
  const Pair* p = bunny_pair();
  if (!p) {
    state.SkipWithError("shared models not found");
    return;
  }
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                              static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    const globe::CompareResult r = globe::compare_meshes(p->a, p->b, {.samples = 1'000'000});
    benchmark::DoNotOptimize(r.psnr_db);
    state.counters["psnr_db"] = r.psnr_db;
  }
  state.counters["b_faces"] = static_cast<double>(p->b.n_faces());
}
BENCHMARK(BM_Compare1MBunny)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

// One side only (1 thread), 5·10^5 samples (`globe remesh`'s default) and 10^6.
void BM_SurfaceDistanceBunnyToRemesh(benchmark::State& state) {
  const Pair* p = bunny_pair();
  if (!p) {
    state.SkipWithError("shared models not found");
    return;
  }
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
  const globe::CompareOptions o{.samples = state.range(0)};
  for (auto _ : state) {
    const globe::SurfaceDistance d = globe::surface_distance(p->a, p->b, o);
    benchmark::DoNotOptimize(d.rms);
  }
}
BENCHMARK(BM_SurfaceDistanceBunnyToRemesh)
    ->ArgName("samples")
    ->Arg(500'000)
    ->Arg(1'000'000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

// Closest points of 10^6 samples of the bunny on the remesh, with the grid (arg 1) or the
// hierarchy alone (arg 0); the tree is built once outside the loop.
void BM_ClosestPointsBunnyToRemesh(benchmark::State& state) {
  const Pair* p = bunny_pair();
  if (!p) {
    state.SkipWithError("shared models not found");
    return;
  }
  const globe::TriangleBvh tree(p->b.positions, p->b.faces,
                                {.grid_cell_edges = state.range(0) ? 1.5 : 0.0});
  std::vector<globe::Vec3> queries;
  for (const globe::Face& f : p->a.faces)
    for (double r : {0.1, 0.3, 0.5, 0.7, 0.2, 0.6, 0.4, 0.15, 0.35, 0.55, 0.25, 0.45, 0.05, 0.65})
      queries.push_back(p->a.positions[f[0]] + r * (p->a.positions[f[1]] - p->a.positions[f[0]]) +
                        (0.8 - r) * (p->a.positions[f[2]] - p->a.positions[f[0]]));
  for (auto _ : state) {
    double sum = 0.0;
    globe::Index hint = -1;
    for (const globe::Vec3& q : queries) {
      const globe::ClosestPoint c = tree.closest_point(q, hint);
      hint = c.slot;
      sum += c.squared_distance;
    }
    benchmark::DoNotOptimize(sum);
  }
  state.counters["queries"] = static_cast<double>(queries.size());
}
BENCHMARK(BM_ClosestPointsBunnyToRemesh)
    ->ArgName("grid")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);

void BM_TriangleBvhBuild(benchmark::State& state) {
  const Pair* p = bunny_pair();
  if (!p) {
    state.SkipWithError("shared models not found");
    return;
  }
  const globe::Mesh& m = state.range(0) == 0 ? p->a : p->b;
  for (auto _ : state) {
    const globe::TriangleBvh tree(m.positions, m.faces);
    benchmark::DoNotOptimize(tree.n_triangles());
  }
  state.counters["faces"] = static_cast<double>(m.n_faces());
}
BENCHMARK(BM_TriangleBvhBuild)->ArgName("remesh")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// Octahedron n = 128: every face of the octahedron split into n² triangles, domain points on the
// octahedron, surface points on the unit sphere (central projection).
struct Tessellation {
  std::vector<globe::Vec3> domain, surface;
  std::vector<globe::Face> triangles;
};

const Tessellation& octa128() {
  static const Tessellation t = [] {
    Tessellation out;
    const globe::Mesh octa = globe::shapes::octahedron();
    const int n = 128;
    for (const globe::Face& f : octa.faces) {
      const auto base = static_cast<globe::Index>(out.domain.size());
      auto id = [&](int i, int j) { return base + j * (n + 1) + i; };
      for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
          const int ii = std::min(i, n - j);  // points past the diagonal are unused duplicates
          const globe::Vec3 p = octa.positions[f[0]] +
                                (double(ii) / n) * (octa.positions[f[1]] - octa.positions[f[0]]) +
                                (double(j) / n) * (octa.positions[f[2]] - octa.positions[f[0]]);
          out.domain.push_back(p);
          out.surface.push_back(p.normalized());
        }
      for (int j = 0; j < n; ++j)
        for (int i = 0; i + j < n; ++i) {
          out.triangles.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
          if (i + j + 1 < n)
            out.triangles.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    }
    return out;
  }();
  return t;
}

void BM_StretchDmOcta128(benchmark::State& state) {
  const Tessellation& t = octa128();
  for (auto _ : state) {
    const globe::StretchDmResult r = globe::stretch_efficiency_dm(t.domain, t.surface, t.triangles);
    benchmark::DoNotOptimize(r.efficiency);
    state.counters["efficiency"] = r.efficiency;
  }
  state.counters["triangles"] = static_cast<double>(t.triangles.size());
}
BENCHMARK(BM_StretchDmOcta128)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
