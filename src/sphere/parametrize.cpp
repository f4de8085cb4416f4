#include "globe/sphere/parametrize.h"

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
#include "sphere/detail/parametrize_insert.h"
#include "sphere/detail/parametrize_level.h"
#include "sphere/detail/parametrize_state.h"

namespace globe {
namespace {

// Insertion batches: #V / kBatchDivisor vsplits (at least 1, at most kMaxBatch) are applied
// before their queued vertex visits run: enough tasks per batch for parallel rounds, few enough
// that a new vertex is rarely placed beside a not yet optimized one (docs/sphere.md, "Batches").
constexpr std::size_t kBatchDivisor = 64;
constexpr std::size_t kMaxBatch = 1024;
// Progress is reported every this many vsplits (often enough for a smooth bar, rarely enough to
// cost nothing).
constexpr std::size_t kProgressEvery = 256;
// SphereParamOptions::reproducible: Newton steps (at most) of the final level, converged to its
// minimum: a cap the convergence reaches first on every model measured (docs/robustness.md).
constexpr int kReproducibleFinalSteps = 1000;
// ... and stopped below this relative decrease (in practice by the decrement: the polish).
constexpr double kReproducibleFinalTolerance = 1e-9;
// PaperPieces: subdivision levels of the integration while optimizing (the measurement uses the
// caller's): deeper levels change the energy by less than the optimization's tolerances.
constexpr int kMaxOptimizationLevels = 3;

// The effort's row (or the caller's), with `reproducible`'s final level.
ParamSchedule effective_schedule(const SphereParamOptions& options) {
  ParamSchedule sch = options.schedule ? *options.schedule : param_schedule(options.effort);
  if (options.reproducible) {
    // Only the final level is converged: its minimum is a continuous function of the input
    // wherever the copies reach the same basin, which the unconverged coarse levels (as the
    // effort has them) did on every model measured, while converging those too sent one cow
    // copy into another basin (docs/robustness.md, "Alternatives measured").
    sch.final_newton_steps = kReproducibleFinalSteps;
    sch.final_tolerance = kReproducibleFinalTolerance;
    // The final level is at its minimum already: a polish would only heal, moving the map off it.
    sch.polish_newton_steps = 0;
  }
  return sch;
}

// The final level has the input's topology, so its Newton system (nested-dissection order,
// pattern, symbolic factorization: all serial, seconds on large meshes) can be set up from the
// input mesh before the map exists — while the progressive mesh, which is serial, is built on the
// other core. Only when the final level takes Newton steps on a system large enough for the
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

// Vsplits per insertion batch: a small fraction of the current vertex count, so that few
// vertices of a batch are placed next to a not yet optimized neighbour. Before a level without
// Newton steps (above newton_max_vertices) the batches are exact instead: a batch ends before
// the first vsplit that touches its queued visits (VisitScheduler::touches_queue), which gives
// the map of one vsplit at a time — the one-vertex relaxation there would have to make up for
// the poorer starting points of ordinary batches (docs/sphere.md, "Batches").
bool exact_batches(const detail::ParamState& st, double next_level) {
  return next_level > static_cast<double>(st.options.newton_max_vertices);
}
std::size_t batch_size(const detail::ParamState& st, double next_level) {
  if (exact_batches(st, next_level)) return kMaxBatch;
  return std::clamp<std::size_t>(static_cast<std::size_t>(st.refiner.n_vertices()) / kBatchDivisor,
                                 1, kMaxBatch);
}

// Applies vsplit i, places its new vertex inside the kernel of its ring and queues its visits.
// Returns true if it had to run the queued visits first (the batch ended early).
bool insert_vertex(detail::ParamState& st, std::size_t i, detail::VisitScheduler& visits) {
  st.refiner.refine();
  const Index vt = st.refiner.n_vertices() - 1;
  const Vsplit& vs = st.pm.vsplits[i];
  Vec3 p = detail::place_split_vertex(st, vs, vt);
  bool flushed = false;
  if (p.squaredNorm() == 0.0 && !visits.empty()) {
    // The ring's kernel is empty (numerically) because vertices near the split are still
    // waiting for their visits (slivers placed next to each other in one batch): undo the
    // split, run the batch's visits, and place again, as the serial order would have.
    st.refiner.coarsen();
    visits.run(st);
    flushed = true;
    st.refiner.refine();
    p = detail::place_split_vertex(st, vs, vt);
  }
  if (p.squaredNorm() == 0.0)
    throw_numerical_error(st.name + ": no point found in the kernel of vertex split " +
                          std::to_string(i) + " (please report this mesh)");
  st.sphere[vt] = p;
  st.update_metric(static_cast<Index>(st.face_metric.size()));
  visits.queue_split(st, vt);
  return flushed;
}

// The second path's schedule: the row with its second_path_ fields as the path's.
ParamSchedule second_path_schedule(const ParamSchedule& sch) {
  ParamSchedule s = sch;
  s.ring_passes = sch.second_path_ring_passes;
  s.level_growth = sch.second_path_growth;
  s.level_newton_steps = sch.second_path_level_steps;
  s.level_tolerance = sch.second_path_level_tolerance;
  return s;
}

bool has_polish(const ParamSchedule& sch) {
  return sch.second_path_growth > 0.0 || sch.polish_newton_steps > 0;
}

// One coarse-to-fine path (paper §3.5): vsplits in batches (parametrize_insert.h), a level each
// time #V has grown by level_growth (parametrize_level.h), the final level at the input's #V.
// Progress goes from `from` to `to`.
void run_path(detail::ParamState& st, const Progress& progress, double from, double to,
              const std::function<detail::PreparedNewtonSystem*()>& final_system) {
  const ParamSchedule& sch = st.schedule;
  const Index n_total = st.pm.n_vertices();
  const detail::LevelRelaxation level{sch.level_newton_steps, sch.level_tolerance, 1.0};
  detail::relax_level(st, level, nullptr);
  double next_level = static_cast<double>(detail::kBaseVertices) * sch.level_growth;
  detail::VisitScheduler visits(st);
  std::size_t batch_left = 0;
  const std::size_t n_splits = st.pm.vsplits.size();
  report_progress(progress, "param", from);
  for (std::size_t i = 0; i < n_splits; ++i) {
    const double level_size = std::min(next_level, static_cast<double>(n_total));
    if (batch_left == 0 ||
        (exact_batches(st, level_size) && visits.touches_queue(st, st.pm.vsplits[i]))) {
      visits.run(st);
      batch_left = batch_size(st, level_size);
    }
    --batch_left;
    const Stopwatch split_watch;
    if (insert_vertex(st, i, visits)) batch_left = 0;
    st.result.seconds_insertion += split_watch.seconds();
    if (st.refiner.n_vertices() >= next_level && st.refiner.n_vertices() < n_total) {
      visits.run(st);
      batch_left = 0;
      detail::relax_level(st, level, nullptr);
      next_level *= sch.level_growth;
    }
    if (i % kProgressEvery == 0)
      report_progress(progress, "param", from + (to - from) * double(i) / double(n_splits));
  }
  visits.run(st);
  // With a polish, the one-vertex pass comes after it (the end of the run).
  const double pass = has_polish(sch) ? 1.0 : sch.final_pass_threshold;
  detail::relax_level(st, {sch.final_newton_steps, sch.final_tolerance, pass}, final_system());
}

// A path's sphere points (progressive-mesh order) in the input's vertex order.
std::vector<Vec3> input_order_points(const detail::ParamState& st) {
  std::vector<Vec3> points(st.pm.n_vertices());
  for (Index v = 0; v < st.pm.n_vertices(); ++v) points[st.pm.vertex_to_input[v]] = st.sphere[v];
  return points;
}

// S → M efficiency of a path's map, as measure_stretch reports it for the result.
double path_efficiency(const Mesh& mesh, const detail::ParamState& st,
                       const StretchOptions& stretch) {
  return measure_stretch(mesh, input_order_points(st), stretch).stretch_efficiency;
}

// A path's statistics added to the run's (its levels after the earlier ones).
void add_statistics(SphereParamResult& into, SphereParamResult&& from) {
  into.vertex_visits += from.vertex_visits;
  into.global_relaxations += from.global_relaxations;
  into.global_newton_iterations += from.global_newton_iterations;
  into.global_newton_factorizations += from.global_newton_factorizations;
  into.seconds_newton_hessians += from.seconds_newton_hessians;
  into.seconds_newton_solves += from.seconds_newton_solves;
  into.seconds_insertion += from.seconds_insertion;
  into.converged = into.converged && from.converged;
  for (SphereParamLevel& l : from.levels) into.levels.push_back(std::move(l));
  from = SphereParamResult{};
}

// The schedule's paths, the better map kept and polished (parametrize_schedule.h). Returns the
// kept path's state with the whole run's statistics (levels: first path, second, polish).
std::unique_ptr<detail::ParamState> run_schedule(
    const Mesh& mesh, const ProgressiveMesh& pm, const SphereParamOptions& options,
    const ParamSchedule& sch, const ParamSchedule& second, const StretchOptions& stretch,
    int threads, const Progress& progress,
    const std::function<detail::PreparedNewtonSystemPtr()>& final_system) {
  // The final level's system is first needed at the end of the first path (the progressive
  // mesh's build may still be setting it up on the other core until then), then kept for the
  // second path's final level and the polish, which have the same topology.
  detail::PreparedNewtonSystemPtr prepared;
  bool asked = false;
  const std::function<detail::PreparedNewtonSystem*()> system = [&] {
    if (!asked) prepared = final_system(), asked = true;
    return prepared.get();
  };
  const bool two_paths = sch.second_path_growth > 0.0;
  auto kept = std::make_unique<detail::ParamState>(mesh, pm, options, sch, stretch, threads);
  run_path(*kept, progress, 0.0, two_paths ? 0.5 : 1.0, system);
  SphereParamResult total;
  add_statistics(total, std::move(kept->result));
  if (two_paths) {
    auto other = std::make_unique<detail::ParamState>(mesh, pm, options, second, stretch, threads);
    run_path(*other, progress, 0.5, 1.0, system);
    add_statistics(total, std::move(other->result));
    // Ties keep the first path (the default effort's).
    if (path_efficiency(mesh, *other, options.stretch) >
        path_efficiency(mesh, *kept, options.stretch))
      std::swap(kept, other);
  }
  // The polish (a level without Newton steps is only a heal and the pass: skipped without one).
  if (has_polish(sch) && (sch.polish_newton_steps > 0 || sch.final_pass_threshold < 1.0)) {
    detail::relax_level(
        *kept, {sch.polish_newton_steps, sch.polish_tolerance, sch.final_pass_threshold}, system());
    add_statistics(total, std::move(kept->result));
  }
  kept->result = std::move(total);
  report_progress(progress, "param", 1.0);
  return kept;
}

void check_param_input(const Mesh& mesh, const ProgressiveMesh& pm,
                       const SphereParamOptions& options, const ParamSchedule& sch,
                       const std::string& name) {
  if (options.threads < 0) throw_invalid_input(name + ": threads must be >= 0 (0 = all cores)");
  if (options.stretch.direction != StretchDirection::SphereToSurface)
    throw_invalid_input(name +
                        ": parametrize_sphere optimizes S -> M stretch; set "
                        "stretch.direction = SphereToSurface");
  const Index n_total = pm.n_vertices();
  if (n_total != mesh.n_vertices() || pm.n_faces() != mesh.n_faces() ||
      pm.n_base_vertices() != detail::kBaseVertices)
    throw_invalid_input(name + ": the progressive mesh (" + std::to_string(n_total) +
                        " vertices) does not belong to this mesh (" +
                        std::to_string(mesh.n_vertices()) + " vertices)");
  if (!(sch.level_growth > 1.0) || sch.ring_passes < 0 || sch.level_newton_steps < 0 ||
      sch.final_newton_steps < 0 || !(sch.level_tolerance >= 0.0) ||
      !(sch.final_tolerance >= 0.0) || !(sch.final_pass_threshold > 0.0) ||
      !(sch.max_piece_chord > 0.0) ||
      !(sch.second_path_growth == 0.0 || sch.second_path_growth > 1.0) ||
      sch.second_path_ring_passes < 0 || sch.second_path_level_steps < 0 ||
      !(sch.second_path_level_tolerance >= 0.0) || sch.polish_newton_steps < 0 ||
      !(sch.polish_tolerance >= 0.0))
    throw_invalid_input(name +
                        ": bad schedule; need level_growth > 1, second_path_growth 0 or > 1, "
                        "passes and steps >= 0, tolerances >= 0, final_pass_threshold > 0 and "
                        "max_piece_chord > 0");
}

SphereParamResult parametrize_with(
    const Mesh& mesh, const ProgressiveMesh& pm, const SphereParamOptions& options,
    const Progress& progress,
    const std::function<detail::PreparedNewtonSystemPtr()>& final_system) {
  Stopwatch watch;
  const std::string name = mesh.name.empty() ? std::string("mesh") : mesh.name;
  if (options.effort < 0 || options.effort > 5)
    throw_invalid_input(name + ": effort " + std::to_string(options.effort) +
                        " is out of range; use 0..5");
  const ParamSchedule sch = effective_schedule(options);
  check_param_input(mesh, pm, options, sch, name);
  StretchOptions stretch = options.stretch;
  // The optimization integrates more coarsely than the final measurement (which uses
  // options.stretch as given): the difference is a few per mille on large pieces only.
  stretch.max_piece_chord = std::max(stretch.max_piece_chord, sch.max_piece_chord);
  stretch.max_subdivision_levels = std::min(stretch.max_subdivision_levels, kMaxOptimizationLevels);
  const int threads = options.threads > 0
                          ? options.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const std::unique_ptr<detail::ParamState> kept = run_schedule(
      mesh, pm, options, sch, second_path_schedule(sch), stretch, threads, progress, final_system);

  SphereParamResult r = std::move(kept->result);
  r.sphere_points = input_order_points(*kept);
  if (options.canonical_orientation) {
    const Mat3 rot = canonical_rotation(mesh, r.sphere_points);
    for (Vec3& q : r.sphere_points) q = (rot * q).normalized();
  }
  r.set_stretch_statistics(measure_stretch(mesh, r.sphere_points, options.stretch));
  r.threads = threads;
  r.seconds_param = watch.seconds();
  r.seconds_total = r.seconds_param;
  return r;
}

}  // namespace

void SphereParamResult::set_stretch_statistics(const StretchResult& measured) {
  stretch_efficiency = measured.stretch_efficiency;
  rms_stretch = measured.rms_stretch;
  linf_stretch = measured.linf_stretch;
  flipped_triangles = measured.flipped_triangles;
  min_spherical_area = measured.min_spherical_area;
  spherical_area = measured.spherical_area;
}

}  // namespace globe
