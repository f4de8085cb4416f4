#include "globe/sphere/parametrize.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <system_error>
#include <thread>
#include <utility>

#include "globe/core/error.h"
#include "globe/core/timer.h"
#include "sphere/detail/global_newton.h"
#include "sphere/detail/parallel.h"
#include "sphere/detail/relax.h"

namespace globe {
namespace {

// Faces whose energy density exceeds this multiple of the mean are healed by one-vertex moves
// before each level's Newton steps: a few spots that insertion left nearly degenerate would
// otherwise force every global step to backtrack (bunny: t = 1/8 instead of 1).
constexpr double kHealDensityFactor = 3.0;
// With continuous_line_search, that mean is taken with every face's density capped at this
// multiple of the median density.
constexpr double kHealCapFactor = 10.0;

// Insertion batches: #V / kBatchDivisor vsplits (at least 1, at most kMaxBatch) are applied
// before their queued vertex visits run (see the insertion loop).
constexpr std::size_t kBatchDivisor = 64;
constexpr std::size_t kMaxBatch = 1024;
// SphereParamOptions::reproducible: Newton steps (at most) of the final level, converged to its
// minimum (dinosaur-4k takes 140-190 in all; with projected steps alone 450-540, and a cap of 300
// left its copies 3e-5 apart).
constexpr int kReproducibleFinalSteps = 1000;
// ... whose steps try the exact Hessian once a step gains less than this fraction.
constexpr double kReproducibleExactBelow = 1e-6;

// The effort's row (or the caller's), with `reproducible`'s final level.
ParamSchedule effective_schedule(const SphereParamOptions& options) {
  ParamSchedule sch = options.schedule ? *options.schedule : param_schedule(options.effort);
  if (options.reproducible) {
    // Only the final level is converged: its minimum is a continuous function of the input
    // wherever the copies reach the same basin, which the unconverged coarse levels (as the
    // effort has them) did on every model measured, while converging those too sent one cow
    // copy into another basin (docs/robustness.md, "Alternatives measured").
    sch.final_newton_steps = kReproducibleFinalSteps;
    sch.final_tolerance = 1e-9;
  }
  return sch;
}

// The final level has the input's topology, so its Newton system (nested-dissection order,
// pattern, symbolic factorization: igea 1.3 s, all serial) can be set up from the input mesh
// before the map exists — while the progressive mesh, which is serial, is built on the other
// core. Only when the final level takes Newton steps on a system large enough for the
// nested-dissection order (smaller ones are cheap to set up, and keep their AMD order).
bool final_system_ahead(const Mesh& mesh, const SphereParamOptions& options) {
  if (options.effort < 0 || options.effort > 5) return false;
  const Index nv = mesh.n_vertices();
  if (effective_schedule(options).final_newton_steps <= 0 || nv > options.newton_max_vertices ||
      nv < detail::GlobalNewtonOptions{}.nested_dissection_vertices)
    return false;
  for (const Face& f : mesh.faces) {
    for (Index c : f)
      if (c < 0 || c >= nv) return false;
    if (f[0] == f[1] || f[1] == f[2] || f[2] == f[0]) return false;
  }
  return true;
}

// The final level's system set up now, on the calling thread (null if final_system_ahead says
// the final level sets up its own).
detail::PreparedNewtonSystemPtr final_system_now(const Mesh& mesh,
                                                 const SphereParamOptions& options) {
  return final_system_ahead(mesh, options)
             ? detail::prepare_newton_system(mesh.faces, mesh.n_vertices(), {})
             : detail::PreparedNewtonSystemPtr{};
}

SphereParamResult parametrize_with(
    const Mesh& mesh, const ProgressiveMesh& pm, const SphereParamOptions& options,
    const Progress& progress, const std::function<detail::PreparedNewtonSystemPtr()>& final_system);

Vec3 tangent_toward(const Vec3& s, const Vec3& q) {
  const Vec3 t = q - q.dot(s) * s;
  const double n = t.norm();
  return n > 0.0 ? Vec3(t / n) : Vec3::Zero();
}

}  // namespace

ParamSchedule param_schedule(int effort) {
  if (effort < 0 || effort >= static_cast<int>(kParamSchedules.size()))
    throw_invalid_input("effort " + std::to_string(effort) + " is out of range; use 0..5");
  return kParamSchedules[static_cast<std::size_t>(effort)];
}

Mat3 canonical_rotation(const Mesh& mesh, const std::vector<Vec3>& sphere_points) {
  const std::size_t nv = mesh.positions.size();
  std::vector<double> va(nv, 0.0);
  Vec3 centroid = Vec3::Zero();
  double total = 0.0;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const double a = face_area(mesh, static_cast<Index>(f)) / 3.0;
    for (Index c : mesh.faces[f]) {
      va[c] += a;
      centroid += a * mesh.positions[c];
      total += a;
    }
  }
  if (!(total > 0.0)) return Mat3::Identity();
  centroid /= total;
  Mat3 m = Mat3::Zero();
  for (std::size_t v = 0; v < nv; ++v)
    m += va[v] * (mesh.positions[v] - centroid) * sphere_points[v].transpose();
  Eigen::JacobiSVD<Mat3> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 d = Mat3::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) d(2, 2) = -1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

SphereParamResult parametrize_sphere(const Mesh& mesh, const SphereParamOptions& options,
                                     const Progress& progress) {
  Stopwatch watch;
  // With two threads, the final level's system is set up on the second core while the
  // progressive mesh is built (serial); the same system as parametrize_sphere(mesh, pm) sets up
  // itself, so both give the same map.
  const int threads = options.threads > 0
                          ? options.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  detail::PreparedNewtonSystemPtr ahead;
  std::thread worker;
  if (threads > 1 && final_system_ahead(mesh, options)) {
    try {
      worker = std::thread([&] {
        try {
          ahead = detail::prepare_newton_system(mesh.faces, mesh.n_vertices(), {});
        } catch (...) {
          ahead.reset();  // set up later by global_newton itself
        }
      });
    } catch (const std::system_error&) {
      // No thread: the system is set up inline before the final level (the same map).
    }
  }
  struct Joiner {
    std::thread& t;
    ~Joiner() {
      if (t.joinable()) t.join();
    }
  } joiner{worker};
  const ProgressiveMeshResult pmr =
      build_progressive_mesh(mesh, options.pm, [&](std::string_view, double fraction) {
        if (!progress) return true;
        return progress("pm", fraction);
      });
  SphereParamResult r = parametrize_with(mesh, pmr.pm, options, progress, [&] {
    if (worker.joinable()) worker.join();
    if (ahead) return std::move(ahead);
    return final_system_now(mesh, options);
  });
  r.seconds_pm = pmr.seconds > 0.0 ? pmr.seconds : watch.seconds() - r.seconds_param;
  r.seconds_total = watch.seconds();
  return r;
}

SphereParamResult parametrize_sphere(const Mesh& mesh, const ProgressiveMesh& pm,
                                     const SphereParamOptions& options, const Progress& progress) {
  return parametrize_with(mesh, pm, options, progress,
                          [&] { return final_system_now(mesh, options); });
}

namespace {

SphereParamResult parametrize_with(
    const Mesh& mesh, const ProgressiveMesh& pm, const SphereParamOptions& options,
    const Progress& progress,
    const std::function<detail::PreparedNewtonSystemPtr()>& final_system) {
  Stopwatch watch;
  const std::string name = mesh.name.empty() ? std::string("mesh") : mesh.name;
  if (options.effort < 0 || options.effort > 5)
    throw_invalid_input(name + ": effort " + std::to_string(options.effort) +
                        " is out of range; use 0..5");
  if (options.threads < 0) throw_invalid_input(name + ": threads must be >= 0 (0 = all cores)");
  if (options.stretch.direction != StretchDirection::SphereToSurface)
    throw_invalid_input(name +
                        ": parametrize_sphere optimizes S -> M stretch; set "
                        "stretch.direction = SphereToSurface");
  const Index n_total = pm.n_vertices();
  if (n_total != mesh.n_vertices() || pm.n_faces() != mesh.n_faces() || pm.n_base_vertices() != 4)
    throw_invalid_input(name + ": the progressive mesh (" + std::to_string(n_total) +
                        " vertices) does not belong to this mesh (" +
                        std::to_string(mesh.n_vertices()) + " vertices)");
  const ParamSchedule sch = effective_schedule(options);
  if (!(sch.level_growth > 1.0) || sch.ring_passes < 0 || sch.level_newton_steps < 0 ||
      sch.final_newton_steps < 0 || !(sch.level_tolerance >= 0.0) ||
      !(sch.final_tolerance >= 0.0) || !(sch.final_pass_threshold > 0.0) ||
      !(sch.max_piece_chord > 0.0))
    throw_invalid_input(name +
                        ": bad schedule; need level_growth > 1, passes and steps >= 0, "
                        "tolerances >= 0, final_pass_threshold > 0 and max_piece_chord > 0");
  StretchOptions stretch = options.stretch;
  // The optimization integrates more coarsely than the final measurement (which uses
  // options.stretch as given): the difference is a few per mille on large pieces only.
  stretch.max_piece_chord = std::max(stretch.max_piece_chord, sch.max_piece_chord);
  stretch.max_subdivision_levels = std::min(stretch.max_subdivision_levels, 3);

  const double area = surface_area(mesh);
  if (!(area > 0.0) || !std::isfinite(area))
    throw_invalid_input(name + ": the surface has no area");
  const double scale = std::sqrt(kFourPi / area);

  // Flat arrays in PM numbering.
  std::vector<Vec3> pos(n_total);
  for (Index v = 0; v < 4; ++v) pos[v] = scale * pm.base.positions[v];
  for (std::size_t i = 0; i < pm.vsplits.size(); ++i) pos[4 + i] = scale * pm.vsplits[i].position;
  const std::vector<double> input_weight = stretch_face_weights(mesh, stretch);
  std::vector<double> weight(pm.n_faces(), 1.0);
  for (Index f = 0; f < pm.n_faces(); ++f) weight[f] = input_weight[pm.face_to_input[f]];
  std::vector<Vec3> sph(n_total, Vec3::Zero());

  PmRefiner ref(pm);
  // Base tetrahedron → regular tetrahedron, reflected if needed so its faces are positive.
  const Vec3 tet[4] = {Vec3(1, 1, 1).normalized(), Vec3(1, -1, -1).normalized(),
                       Vec3(-1, 1, -1).normalized(), Vec3(-1, -1, 1).normalized()};
  for (Index v = 0; v < 4; ++v) sph[v] = tet[v];
  {
    const Face& f0 = ref.faces()[0];
    if (sph[f0[0]].dot(sph[f0[1]].cross(sph[f0[2]])) < 0.0) std::swap(sph[0], sph[1]);
    for (Index f = 0; f < 4; ++f) {
      const Face& t = ref.faces()[f];
      if (!is_positive_spherical_triangle(sph[t[0]], sph[t[1]], sph[t[2]]))
        throw_numerical_error(name + ": base tetrahedron of the progressive mesh is inconsistent");
    }
  }

  detail::VertexRelaxer relaxer(stretch, options.method, 4, options.seed);
  detail::RelaxProblem prob;
  prob.faces = &ref.faces();
  prob.vertex_faces = [&ref](Index v) { return ref.vertex_faces(v); };
  prob.positions = pos.data();
  prob.sphere = sph.data();
  prob.face_weight = weight.data();

  SphereParamResult r;
  const FaceMetric* metric_data = nullptr;
  const int threads = options.threads > 0
                          ? options.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<Index> heal_seeds;
  // The metric of each face is evaluated at its spherical centroid: refreshed for all faces at
  // every global relaxation, appended for the two new faces of each vsplit.
  std::vector<FaceMetric> face_metric;
  auto update_metric = [&](Index first_face) {
    if (!options.sphere_metric) return;
    face_metric.resize(ref.n_faces());
    for (Index f = first_face; f < ref.n_faces(); ++f) {
      const Face& t = ref.faces()[f];
      const Vec3 at = (sph[t[0]] + sph[t[1]] + sph[t[2]]).normalized();
      face_metric[f] = {options.sphere_metric(at), at};
    }
    metric_data = face_metric.data();
    prob.face_metric = metric_data;
  };
  auto heal = [&]() -> Index {
    const Index nf = ref.n_faces();
    double etot = 0.0, atot = 0.0;
    std::vector<double> density(nf), fenergy(nf), farea(nf);
    // Per-face slots filled in parallel, summed in face order: independent of the thread count.
    auto body = [&](Index f) {
      const Face& t = ref.faces()[f];
      const FaceStretch fs =
          face_stretch(pos[t[0]], pos[t[1]], pos[t[2]], sph[t[0]], sph[t[1]], sph[t[2]], stretch,
                       metric_data ? &metric_data[f] : nullptr);
      fenergy[f] = weight[f] * fs.energy;
      farea[f] = weight[f] * fs.mesh_area;
      density[f] = fenergy[f] / std::max(fs.mesh_area, 1e-300);
    };
    detail::parallel_range(0, nf, nf >= 4096 ? threads : 1, body);
    for (Index f = 0; f < nf; ++f) {
      etot += fenergy[f];
      atot += farea[f];
    }
    if (options.continuous_line_search && nf > 0) {
      // The mean density without the spots it is meant to find: each face's energy capped at
      // kHealCapFactor × the median density (horse: one spot of energy 6e7 entering the final
      // level raised the plain mean so far that it selected 3 seeds and stayed).
      std::vector<double> sorted(density);
      auto mid = sorted.begin() + static_cast<std::ptrdiff_t>(nf / 2);
      std::nth_element(sorted.begin(), mid, sorted.end());
      const double cap = kHealCapFactor * *mid;
      etot = 0.0;
      for (Index f = 0; f < nf; ++f)
        etot += density[f] > cap ? fenergy[f] * (cap / density[f]) : fenergy[f];
    }
    heal_seeds.clear();
    for (Index f = 0; f < nf; ++f)
      if (density[f] > kHealDensityFactor * etot / atot)
        for (Index c : ref.faces()[f]) heal_seeds.push_back(c);
    std::sort(heal_seeds.begin(), heal_seeds.end());
    heal_seeds.erase(std::unique(heal_seeds.begin(), heal_seeds.end()), heal_seeds.end());
    if (heal_seeds.empty()) return 0;
    const auto st = detail::relax_vertices(prob, relaxer, heal_seeds, 1e-3,
                                           static_cast<std::int64_t>(20) * heal_seeds.size());
    r.vertex_visits += st.visits;
    return static_cast<Index>(heal_seeds.size());
  };
  detail::PreparedNewtonSystemPtr final_prepared;
  auto global = [&](double threshold, int newton_steps, double tolerance) {
    Stopwatch level_watch;
    SphereParamLevel level;
    level.vertices = ref.n_vertices();
    prob.n_vertices = ref.n_vertices();
    update_metric(0);
    level.healed_vertices = heal();
    if (newton_steps > 0 && ref.n_vertices() > options.newton_max_vertices) {
      const auto st = detail::relax_vertices(prob, relaxer, {}, 1e-4,
                                             static_cast<std::int64_t>(4) * prob.n_vertices);
      r.vertex_visits += st.visits;
    } else if (newton_steps > 0) {
      detail::GlobalNewtonProblem gp;
      gp.faces = &ref.faces();
      gp.n_faces = ref.n_faces();
      gp.n_vertices = ref.n_vertices();
      gp.positions = pos.data();
      gp.sphere = sph.data();
      gp.face_weight = weight.data();
      gp.face_metric = metric_data;
      if (final_prepared && ref.n_vertices() == n_total) {
        gp.prepared = final_prepared.get();
        gp.prepared_vertex = pm.vertex_to_input.data();
      }
      detail::GlobalNewtonOptions go;
      go.max_iterations = newton_steps;
      go.relative_tolerance = tolerance;
      go.threads = threads;
      go.smooth_line_search = options.reproducible;
      go.chord_space_projection = sch.chord_space_projection;
      if (options.reproducible && ref.n_vertices() == n_total) {
        // The final level's projected steps end linearly, leaving the copies' maps ~1e-5
        // apart at efficiencies equal to 1e-7. Exact-Hessian steps from a gain of 1e-6 on,
        // polished to a decrement of 1e-14, converge quadratically to the minimum the copies
        // share: maps within 1e-7, efficiencies within 5e-11, at 2-4× less CPU than the
        // projected steps to 1e-9. Starting from 1e-5 sends one dinosaur-4k copy into another
        // minimum; 1e-7 and 1e-9 give the same as 1e-6 (docs/robustness.md).
        go.exact_hessian_below = kReproducibleExactBelow;
        go.polish = true;
      }
      if (options.continuous_line_search) {
        go.exact_max_step = true;
        go.decrement_stop = 2.0;
      }
      const auto gs = detail::global_newton(gp, stretch, go);
      r.global_newton_iterations += gs.iterations;
      r.seconds_newton_hessians += gs.seconds_hessian;
      r.seconds_newton_solves += gs.seconds_solve;
      r.global_newton_factorizations += gs.factorizations;
      level.newton_iterations = gs.iterations;
      level.factorizations = gs.factorizations;
      level.energy_before = gs.energy_before;
      level.energy_after = gs.energy_after;
    }
    if (threshold < 1.0) {
      const auto st = detail::relax_vertices(prob, relaxer, {}, threshold,
                                             static_cast<std::int64_t>(40) * prob.n_vertices + 100);
      r.vertex_visits += st.visits;
      r.converged = r.converged && st.converged;
    }
    ++r.global_relaxations;
    level.seconds = level_watch.seconds();
    r.levels.push_back(level);
  };

  global(1.0, sch.level_newton_steps, sch.level_tolerance);
  double next_global = 4.0 * sch.level_growth;
  std::vector<Index> nbrs;
  // Insertion in batches: each vsplit is applied and its new vertex placed in the kernel of its
  // ring at once (serially, cheap); the vertex visits that follow (new vertex, its ring, new
  // vertex again: one "task" per vsplit) are queued and run at the end of the batch, in the
  // batch's final topology. The tasks are scheduled into rounds: a task goes one round after
  // the latest earlier task that wrote a vertex of the closed 1-ring of any vertex it writes,
  // so the tasks of one round neither read nor write each other's vertices, and running a
  // round's tasks in parallel (each task's visits in order) gives exactly what running the
  // queue in order gives — the same map for any thread count.
  std::vector<Index> queue;             // the visits, task after task
  std::vector<std::size_t> task_start;  // task t = queue[task_start[t], task_start[t + 1])
  std::vector<int> last_round(n_total, -1);
  std::vector<int> round_of;
  std::vector<int> by_round;
  std::vector<int> round_start;
  std::vector<std::unique_ptr<detail::VertexRelaxer>> worker_relaxers;
  const bool parallel_visits = threads > 1 && options.method == VertexOptimizer::Newton;
  std::optional<tbb::task_arena> arena;
  if (parallel_visits) {
    arena.emplace(threads);
    for (int w = 0; w < threads + 1; ++w)
      worker_relaxers.push_back(
          std::make_unique<detail::VertexRelaxer>(stretch, options.method, 4, options.seed));
  }
  auto visit_with = [&](detail::VertexRelaxer& rx, Index v) {
    rx.gather(v, ref.vertex_faces(v), ref.faces(), pos.data(), sph.data(), weight.data(),
              metric_data);
    const auto o = rx.optimize(sph[v]);
    if (o.moved) sph[v] = o.point;
  };
  auto run_task = [&](detail::VertexRelaxer& rx, int t) {
    for (std::size_t q = task_start[t]; q < task_start[t + 1]; ++q) visit_with(rx, queue[q]);
  };
  auto run_queue = [&]() {
    if (queue.empty()) return;
    const Stopwatch queue_watch;
    r.vertex_visits += static_cast<std::int64_t>(queue.size());
    task_start.push_back(queue.size());
    const int n_tasks = static_cast<int>(task_start.size()) - 1;
    if (!parallel_visits) {
      for (Index v : queue) visit_with(relaxer, v);
    } else {
      round_of.resize(n_tasks);
      int n_rounds = 0;
      for (int t = 0; t < n_tasks; ++t) {
        int rd = -1;
        for (std::size_t q = task_start[t]; q < task_start[t + 1]; ++q)
          for (Index f : ref.vertex_faces(queue[q]))
            for (Index u : ref.faces()[f]) rd = std::max(rd, last_round[u]);
        ++rd;
        for (std::size_t q = task_start[t]; q < task_start[t + 1]; ++q) last_round[queue[q]] = rd;
        round_of[t] = rd;
        n_rounds = std::max(n_rounds, rd + 1);
      }
      round_start.assign(static_cast<std::size_t>(n_rounds) + 1, 0);
      for (int rd : round_of) ++round_start[rd + 1];
      for (int k = 0; k < n_rounds; ++k) round_start[k + 1] += round_start[k];
      by_round.resize(n_tasks);
      {
        std::vector<int> fill(round_start.begin(), round_start.end() - 1);
        for (int t = 0; t < n_tasks; ++t) by_round[fill[round_of[t]]++] = t;
      }
      for (Index v : queue) last_round[v] = -1;
      for (int k = 0; k < n_rounds; ++k) {
        const int lo = round_start[k], hi = round_start[k + 1];
        if (hi - lo < 4) {
          for (int j = lo; j < hi; ++j) run_task(relaxer, by_round[j]);
          continue;
        }
        arena->execute([&] {
          tbb::parallel_for(
              tbb::blocked_range<int>(lo, hi, 1), [&](const tbb::blocked_range<int>& br) {
                const int slot =
                    std::clamp(tbb::this_task_arena::current_thread_index(), 0, threads);
                detail::VertexRelaxer& rx = *worker_relaxers[static_cast<std::size_t>(slot)];
                for (int j = br.begin(); j < br.end(); ++j) run_task(rx, by_round[j]);
              });
        });
      }
    }
    queue.clear();
    task_start.clear();
    r.seconds_insertion += queue_watch.seconds();
  };
  // Vsplits per batch: a small fraction of the current vertex count, so few vertices of a batch
  // are placed next to a not yet optimized neighbour.
  std::size_t batch_left = 0;
  const std::size_t n_splits = pm.vsplits.size();
  report_progress(progress, "param", 0.0);
  for (std::size_t i = 0; i < n_splits; ++i) {
    if (batch_left == 0) {
      run_queue();
      // Before a level without Newton steps (more than newton_max_vertices) the visits run
      // right after each vsplit: there the one-vertex relaxation must make up for the batch's
      // poorer starting points (a 548k-face bunny: 1.1M instead of 0.55M relaxation visits,
      // +11 s of CPU).
      const double next_level = std::min(next_global, static_cast<double>(n_total));
      batch_left =
          next_level > static_cast<double>(options.newton_max_vertices)
              ? 1
              : std::clamp<std::size_t>(static_cast<std::size_t>(ref.n_vertices()) / kBatchDivisor,
                                        1, kMaxBatch);
    }
    --batch_left;
    const Stopwatch split_watch;
    ref.refine();
    const Index vt = ref.n_vertices() - 1;
    const Vsplit& vs = pm.vsplits[i];
    auto place = [&] {
      const Vec3& s = sph[vs.vs];
      Vec3 dir = s.cross(tangent_toward(s, sph[vs.vr]) - tangent_toward(s, sph[vs.vl]));
      if (dir.norm() < 1e-12)
        dir = -(tangent_toward(s, sph[vs.vr]) + tangent_toward(s, sph[vs.vl]));
      if (dir.norm() > 0.0) dir.normalize();
      relaxer.gather(vt, ref.vertex_faces(vt), ref.faces(), pos.data(), sph.data(), weight.data());
      return detail::kernel_point(relaxer, s, dir);
    };
    Vec3 p = place();
    if (p.squaredNorm() == 0.0 && !queue.empty()) {
      // The ring's kernel is empty (numerically) because vertices near the split are still
      // waiting for their visits (slivers placed next to each other in one batch): undo the
      // split, run the batch's visits, and place again, as the serial order would have.
      ref.coarsen();
      run_queue();
      batch_left = 0;
      ref.refine();
      p = place();
    }
    if (p.squaredNorm() == 0.0)
      throw_numerical_error(name + ": no point found in the kernel of vertex split " +
                            std::to_string(i) + " (please report this mesh)");
    sph[vt] = p;
    update_metric(static_cast<Index>(face_metric.size()));
    // Queue the new vertex and its ring (one task).
    task_start.push_back(queue.size());
    nbrs.clear();
    for (Index f : ref.vertex_faces(vt))
      for (Index u : ref.faces()[f])
        if (u != vt) nbrs.push_back(u);
    std::sort(nbrs.begin(), nbrs.end());
    nbrs.erase(std::unique(nbrs.begin(), nbrs.end()), nbrs.end());
    queue.push_back(vt);
    for (int round = 0; round < sch.ring_passes; ++round) {
      for (Index u : nbrs) queue.push_back(u);
      queue.push_back(vt);
    }
    r.seconds_insertion += split_watch.seconds();
    if (ref.n_vertices() >= next_global && ref.n_vertices() < n_total) {
      run_queue();
      batch_left = 0;
      global(1.0, sch.level_newton_steps, sch.level_tolerance);
      next_global *= sch.level_growth;
    }
    if ((i & 255) == 0) report_progress(progress, "param", double(i) / double(n_splits));
  }
  run_queue();
  final_prepared = final_system();
  global(sch.final_pass_threshold, sch.final_newton_steps, sch.final_tolerance);
  final_prepared.reset();
  report_progress(progress, "param", 1.0);

  r.sphere_points.assign(n_total, Vec3::Zero());
  for (Index v = 0; v < n_total; ++v) r.sphere_points[pm.vertex_to_input[v]] = sph[v];
  if (options.canonical_orientation) {
    const Mat3 rot = canonical_rotation(mesh, r.sphere_points);
    for (Vec3& q : r.sphere_points) q = (rot * q).normalized();
  }
  StretchOptions measure = options.stretch;
  const StretchResult m = measure_stretch(mesh, r.sphere_points, measure);
  r.stretch_efficiency = m.stretch_efficiency;
  r.rms_stretch = m.rms_stretch;
  r.linf_stretch = m.linf_stretch;
  r.flipped_triangles = m.flipped_triangles;
  r.min_spherical_area = m.min_spherical_area;
  r.spherical_area = m.spherical_area;
  r.threads = threads;
  r.seconds_param = watch.seconds();
  r.seconds_total = r.seconds_param;
  return r;
}

}  // namespace

}  // namespace globe
