#include "globe/sphere/optimize.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <thread>

#include "globe/core/error.h"
#include "globe/core/timer.h"
#include "sphere/detail/global_newton.h"
#include "sphere/detail/relax.h"

namespace globe {
namespace {

double total_energy(const Mesh& mesh, const std::vector<Vec3>& pos, const std::vector<Vec3>& sph,
                    const std::vector<double>& weight, const StretchOptions& o) {
  double e = 0.0;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const Face& t = mesh.faces[f];
    e += weight[f] *
         face_stretch(pos[t[0]], pos[t[1]], pos[t[2]], sph[t[0]], sph[t[1]], sph[t[2]], o).energy;
  }
  return e;
}

}  // namespace

SphereOptimizeResult optimize_sphere_map(const Mesh& mesh, std::vector<Vec3>& sphere_points,
                                         const SphereOptimizeOptions& options,
                                         const Progress& progress) {
  Stopwatch watch;
  const std::string name = mesh.name.empty() ? std::string("mesh") : mesh.name;
  const std::size_t nv = mesh.positions.size();
  if (sphere_points.size() != nv)
    throw_invalid_input(name + ": " + std::to_string(sphere_points.size()) + " sphere points for " +
                        std::to_string(nv) + " vertices; pass one sphere point per vertex");
  if (!options.fixed_vertices.empty() && options.fixed_vertices.size() != nv)
    throw_invalid_input(name + ": fixed_vertices has " +
                        std::to_string(options.fixed_vertices.size()) + " entries for " +
                        std::to_string(nv) + " vertices");
  for (std::size_t v = 0; v < nv; ++v) {
    if (!sphere_points[v].allFinite() || std::abs(sphere_points[v].norm() - 1.0) > 1e-6)
      throw_invalid_input(name + ": sphere point " + std::to_string(v) +
                          " is not a finite unit vector");
  }
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const Face& t = mesh.faces[f];
    for (Index c : t)
      if (c < 0 || static_cast<std::size_t>(c) >= nv)
        throw_invalid_input(name + ": face " + std::to_string(f) + " has vertex index " +
                            std::to_string(c) + " out of range");
    if (!is_positive_spherical_triangle(sphere_points[t[0]], sphere_points[t[1]],
                                        sphere_points[t[2]]))
      throw_invalid_input(name + ": spherical triangle " + std::to_string(f) +
                          " is flipped or degenerate; optimize_sphere_map needs an embedding");
  }
  const double area = surface_area(mesh);
  if (!(area > 0.0)) throw_invalid_input(name + ": the surface has no area");
  const double scale = std::sqrt(kFourPi / area);
  std::vector<Vec3> pos(nv);
  for (std::size_t v = 0; v < nv; ++v) pos[v] = scale * mesh.positions[v];
  const std::vector<double> weight = stretch_face_weights(mesh, options.stretch);
  std::vector<std::vector<Index>> vf(nv);
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    for (Index c : mesh.faces[f]) vf[c].push_back(static_cast<Index>(f));

  SphereOptimizeResult r;
  r.energy_before = total_energy(mesh, pos, sphere_points, weight, options.stretch);
  if (options.newton_iterations > 0) {
    detail::GlobalNewtonProblem gp;
    gp.faces = &mesh.faces;
    gp.n_faces = mesh.n_faces();
    gp.n_vertices = static_cast<Index>(nv);
    gp.positions = pos.data();
    gp.sphere = sphere_points.data();
    gp.face_weight = weight.data();
    gp.fixed = options.fixed_vertices.empty() ? nullptr : options.fixed_vertices.data();
    detail::GlobalNewtonOptions go;
    go.max_iterations = options.newton_iterations;
    go.relative_tolerance = options.newton_tolerance;
    go.threads = options.threads > 0
                     ? options.threads
                     : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    detail::global_newton(gp, options.stretch, go);
  }
  detail::VertexRelaxer relaxer(options.stretch, options.method, options.line_search_directions,
                                options.seed);
  detail::RelaxProblem pr;
  pr.faces = &mesh.faces;
  pr.vertex_faces = [&vf](Index v) { return std::span<const Index>(vf[v]); };
  pr.positions = pos.data();
  pr.sphere = sphere_points.data();
  pr.face_weight = weight.data();
  pr.fixed = options.fixed_vertices.empty() ? nullptr : options.fixed_vertices.data();
  pr.n_vertices = static_cast<Index>(nv);
  report_progress(progress, "optimize", 0.0);
  const auto max_visits =
      static_cast<std::int64_t>(options.max_visits_per_vertex * static_cast<double>(nv)) + 1;
  const detail::RelaxStats st =
      detail::relax_vertices(pr, relaxer, {}, options.convergence_threshold, max_visits);
  report_progress(progress, "optimize", 1.0);
  r.vertex_visits = st.visits;
  r.moves_accepted = st.moves;
  r.converged = st.converged;
  r.energy_after = total_energy(mesh, pos, sphere_points, weight, options.stretch);
  r.seconds = watch.seconds();
  return r;
}

}  // namespace globe
