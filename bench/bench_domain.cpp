// Domain stage benchmarks: triangle map evaluation (forward / inverse), grid construction and
// sampling of the stored optimized maps at Figure 14's sizes, Table 2 integration, optimization.
#include <benchmark/benchmark.h>

#include "globe/domain/domain_map.h"
#include "globe/gim/domain_grid.h"

using namespace globe;

namespace {
const Vec3 kA = Vec3(1, 0.1, 0).normalized(), kB = Vec3(0, 1, 0.2).normalized(),
           kC = Vec3(0.1, 0.2, 1).normalized();
}

static void BM_TriangleMapForward(benchmark::State& state) {
  TriangleMap m = static_cast<TriangleMap>(state.range(0));
  Vec3 w(0.2, 0.3, 0.5);
  for (auto _ : state) {
    benchmark::DoNotOptimize(triangle_map_forward(m, kA, kB, kC, w));
    w[0] += 1e-9, w[2] -= 1e-9;
  }
  state.SetLabel(triangle_map_name(m));
}
BENCHMARK(BM_TriangleMapForward)->DenseRange(0, 5);

static void BM_TriangleMapInverse(benchmark::State& state) {
  TriangleMap m = static_cast<TriangleMap>(state.range(0));
  Vec3 P = triangle_map_forward(m, kA, kB, kC, Vec3(0.2, 0.3, 0.5));
  for (auto _ : state) benchmark::DoNotOptimize(triangle_map_inverse(m, kA, kB, kC, P));
  state.SetLabel(triangle_map_name(m));
}
BENCHMARK(BM_TriangleMapInverse)->DenseRange(0, 5);

// Figure 14's grids: tetra 181, octa 128, cube 104, flat-octa 128.
static void BM_GridSpherePointsOptimized(benchmark::State& state) {
  DomainType t = static_cast<DomainType>(state.range(0));
  int n = t == DomainType::Tetrahedron ? 181 : t == DomainType::Cube ? 104 : 128;
  DomainMap map(t);
  DomainGrid g = make_domain_grid(t, n);
  for (auto _ : state) benchmark::DoNotOptimize(grid_sphere_points(g, map));
  state.SetLabel(domain_name(t) + " n=" + std::to_string(n));
  state.counters["samples"] = g.n_samples();
}
BENCHMARK(BM_GridSpherePointsOptimized)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

static void BM_MakeDomainGrid(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(make_domain_grid(DomainType::Octahedron, 128));
}
BENCHMARK(BM_MakeDomainGrid)->Unit(benchmark::kMillisecond);

static void BM_OptimizedInverse(benchmark::State& state) {
  DomainMap map(DomainType::Octahedron);
  Vec3 q = Vec3(0.3, -0.5, 0.8).normalized();
  for (auto _ : state) benchmark::DoNotOptimize(map.to_domain(q));
}
BENCHMARK(BM_OptimizedInverse);

static void BM_Table2Entry(benchmark::State& state) {
  DomainMap map(DomainType::Octahedron, {.kind = static_cast<DomainMapKind>(state.range(0))});
  for (auto _ : state) benchmark::DoNotOptimize(domain_map_efficiency(map, 128));
  state.SetLabel("octa " + domain_map_kind_name(map.kind()) + " m=128");
}
BENCHMARK(BM_Table2Entry)->DenseRange(0, 6)->Unit(benchmark::kMillisecond);

static void BM_OptimizeOcta(benchmark::State& state) {
  int n = static_cast<int>(state.range(0));
  for (auto _ : state)
    benchmark::DoNotOptimize(optimize_domain_map(DomainType::Octahedron, {.n = n}));
}
BENCHMARK(BM_OptimizeOcta)->Arg(32)->Arg(64)->Unit(benchmark::kSecond)->Iterations(1);

BENCHMARK_MAIN();
