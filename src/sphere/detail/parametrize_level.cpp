#include "sphere/detail/parametrize_level.h"

#include <algorithm>
#include <cstdint>
#include <vector>

#include "globe/core/timer.h"
#include "sphere/detail/parallel.h"

namespace globe::detail {
namespace {

// Faces whose energy density exceeds this multiple of the mean are healed by one-vertex moves
// before each level's Newton steps: a few spots that insertion left nearly degenerate would
// otherwise force every global step to backtrack (docs/sphere.md, "Healing").
constexpr double kHealDensityFactor = 3.0;
// The healing pass stops below this relative star-energy change, or after this many visits per
// seed: it only has to remove the spikes, the Newton steps do the rest.
constexpr double kHealThreshold = 1e-3;
constexpr std::int64_t kHealVisitsPerSeed = 20;
// Below this many faces the per-face energies of the healing test are summed on one thread (the
// parallel loop's overhead is larger than the work).
constexpr Index kParallelFaces = 4096;
// Levels above newton_max_vertices: one-vertex relaxation down to this priority, with at most
// this many visits per vertex, in place of the Newton steps.
constexpr double kLargeLevelThreshold = 1e-4;
constexpr std::int64_t kLargeLevelVisitsPerVertex = 4;
// The final one-vertex pass: a visit cap (per vertex, plus a constant for tiny meshes) that a
// converging pass never reaches; reaching it is reported as SphereParamResult::converged = false.
constexpr std::int64_t kFinalPassVisitsPerVertex = 40;
constexpr std::int64_t kFinalPassExtraVisits = 100;
// SphereParamOptions::reproducible: the final level's steps try the exact Hessian once a step
// gains less than this fraction (1e-5 sent a dinosaur-4k copy into another minimum; 1e-7 and 1e-9
// end where 1e-6 does: docs/robustness.md).
constexpr double kReproducibleExactBelow = 1e-6;

// The Newton steps of one level on all vertices at once.
void newton_steps(ParamState& st, const LevelRelaxation& level, PreparedNewtonSystem* prepared,
                  SphereParamLevel& record) {
  const bool final_level = st.refiner.n_vertices() == st.pm.n_vertices();
  GlobalNewtonProblem gp;
  gp.faces = &st.refiner.faces();
  gp.n_faces = st.refiner.n_faces();
  gp.n_vertices = st.refiner.n_vertices();
  gp.positions = st.positions.data();
  gp.sphere = st.sphere.data();
  gp.face_weight = st.weight.data();
  gp.face_metric = st.metric;
  if (prepared && final_level) {
    gp.prepared = prepared;
    gp.prepared_vertex = st.pm.vertex_to_input.data();
  }
  GlobalNewtonOptions go;
  go.max_iterations = level.newton_steps;
  go.relative_tolerance = level.tolerance;
  go.threads = st.threads;
  go.smooth_line_search = st.options.reproducible;
  if (st.options.reproducible && final_level) {
    // The final level's projected steps end linearly, leaving scaled copies' maps ~1e-5 apart;
    // exact-Hessian steps from a small gain on, polished to a decrement at rounding level,
    // converge quadratically to the minimum the copies share (docs/robustness.md).
    go.exact_hessian_below = kReproducibleExactBelow;
    go.polish = true;
  }
  const GlobalNewtonStats gs = global_newton(gp, st.stretch, go);
  SphereParamResult& r = st.result;
  r.global_newton_iterations += gs.iterations;
  r.seconds_newton_hessians += gs.seconds_hessian;
  r.seconds_newton_solves += gs.seconds_solve;
  r.global_newton_factorizations += gs.factorizations;
  record.newton_iterations = gs.iterations;
  record.factorizations = gs.factorizations;
  record.energy_before = gs.energy_before;
  record.energy_after = gs.energy_after;
}

}  // namespace

Index heal_worst_spots(ParamState& st) {
  const Index nf = st.refiner.n_faces();
  const std::vector<Face>& faces = st.refiner.faces();
  std::vector<double> density(nf), fenergy(nf), farea(nf);
  // Per-face slots filled in parallel, summed in face order: independent of the thread count.
  auto body = [&](Index f) {
    const Face& t = faces[f];
    const FaceStretch fs = face_stretch(st.positions[t[0]], st.positions[t[1]], st.positions[t[2]],
                                        st.sphere[t[0]], st.sphere[t[1]], st.sphere[t[2]],
                                        st.stretch, st.metric ? &st.metric[f] : nullptr);
    fenergy[f] = st.weight[f] * fs.energy;
    farea[f] = st.weight[f] * fs.mesh_area;
    density[f] = fenergy[f] / std::max(fs.mesh_area, 1e-300);
  };
  parallel_range(0, nf, nf >= kParallelFaces ? st.threads : 1, body);
  double etot = 0.0, atot = 0.0;
  for (Index f = 0; f < nf; ++f) {
    etot += fenergy[f];
    atot += farea[f];
  }
  std::vector<Index> seeds;
  for (Index f = 0; f < nf; ++f)
    if (density[f] > kHealDensityFactor * etot / atot)
      for (Index c : faces[f]) seeds.push_back(c);
  std::sort(seeds.begin(), seeds.end());
  seeds.erase(std::unique(seeds.begin(), seeds.end()), seeds.end());
  if (seeds.empty()) return 0;
  const RelaxStats rs =
      relax_vertices(st.relax_problem, st.relaxer, seeds, kHealThreshold,
                     kHealVisitsPerSeed * static_cast<std::int64_t>(seeds.size()));
  st.result.vertex_visits += rs.visits;
  return static_cast<Index>(seeds.size());
}

void relax_level(ParamState& st, const LevelRelaxation& level, PreparedNewtonSystem* prepared) {
  Stopwatch watch;
  SphereParamLevel record;
  record.vertices = st.refiner.n_vertices();
  st.relax_problem.n_vertices = st.refiner.n_vertices();
  st.update_metric(0);
  record.healed_vertices = heal_worst_spots(st);
  SphereParamResult& r = st.result;
  if (level.newton_steps > 0 && st.refiner.n_vertices() > st.options.newton_max_vertices) {
    const RelaxStats rs = relax_sweeps(
        st.relax_problem, st.relaxer, kLargeLevelThreshold,
        kLargeLevelVisitsPerVertex * static_cast<std::int64_t>(st.relax_problem.n_vertices),
        st.threads);
    r.vertex_visits += rs.visits;
  } else if (level.newton_steps > 0) {
    newton_steps(st, level, prepared, record);
  }
  if (level.pass_threshold < 1.0) {
    const RelaxStats rs = relax_vertices(
        st.relax_problem, st.relaxer, {}, level.pass_threshold,
        kFinalPassVisitsPerVertex * static_cast<std::int64_t>(st.relax_problem.n_vertices) +
            kFinalPassExtraVisits);
    r.vertex_visits += rs.visits;
    r.converged = r.converged && rs.converged;
  }
  ++r.global_relaxations;
  record.seconds = watch.seconds();
  r.levels.push_back(record);
}

}  // namespace globe::detail
