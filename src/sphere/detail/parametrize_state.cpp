#include "sphere/detail/parametrize_state.h"

#include <cmath>
#include <utility>

#include "globe/core/error.h"

namespace globe::detail {

ParamState::ParamState(const Mesh& mesh, const ProgressiveMesh& pm_,
                       const SphereParamOptions& options_, const ParamSchedule& schedule_,
                       const StretchOptions& stretch_, int threads_)
    : pm(pm_),
      options(options_),
      schedule(schedule_),
      stretch(stretch_),
      threads(threads_),
      name(mesh.name.empty() ? std::string("mesh") : mesh.name),
      refiner(pm_),
      relaxer(stretch_, options_.method, kPaperLineSearchDirections, options_.seed) {
  const double area = surface_area(mesh);
  if (!(area > 0.0) || !std::isfinite(area))
    throw_invalid_input(name + ": the surface has no area");
  const double scale = std::sqrt(kFourPi / area);
  const Index n_total = pm.n_vertices();
  positions.resize(n_total);
  for (Index v = 0; v < kBaseVertices; ++v) positions[v] = scale * pm.base.positions[v];
  for (std::size_t i = 0; i < pm.vsplits.size(); ++i)
    positions[kBaseVertices + static_cast<Index>(i)] = scale * pm.vsplits[i].position;
  const std::vector<double> input_weight = stretch_face_weights(mesh, stretch);
  weight.assign(pm.n_faces(), 1.0);
  for (Index f = 0; f < pm.n_faces(); ++f) weight[f] = input_weight[pm.face_to_input[f]];
  sphere.assign(n_total, Vec3::Zero());

  // Base tetrahedron → regular tetrahedron, reflected if needed so its faces are positive.
  const Vec3 tet[kBaseVertices] = {Vec3(1, 1, 1).normalized(), Vec3(1, -1, -1).normalized(),
                                   Vec3(-1, 1, -1).normalized(), Vec3(-1, -1, 1).normalized()};
  for (Index v = 0; v < kBaseVertices; ++v) sphere[v] = tet[v];
  const Face& f0 = refiner.faces()[0];
  if (sphere[f0[0]].dot(sphere[f0[1]].cross(sphere[f0[2]])) < 0.0) std::swap(sphere[0], sphere[1]);
  for (Index f = 0; f < kBaseVertices; ++f) {  // the tetrahedron's 4 faces
    const Face& t = refiner.faces()[f];
    if (!is_positive_spherical_triangle(sphere[t[0]], sphere[t[1]], sphere[t[2]]))
      throw_numerical_error(name + ": base tetrahedron of the progressive mesh is inconsistent");
  }

  relax_problem.faces = &refiner.faces();
  relax_problem.vertex_faces = [this](Index v) { return refiner.vertex_faces(v); };
  relax_problem.positions = positions.data();
  relax_problem.sphere = sphere.data();
  relax_problem.face_weight = weight.data();
}

void ParamState::update_metric(Index first_face) {
  if (!options.sphere_metric) return;
  face_metric.resize(refiner.n_faces());
  for (Index f = first_face; f < refiner.n_faces(); ++f) {
    const Face& t = refiner.faces()[f];
    const Vec3 at = (sphere[t[0]] + sphere[t[1]] + sphere[t[2]]).normalized();
    face_metric[f] = {options.sphere_metric(at), at};
  }
  metric = face_metric.data();
  relax_problem.face_metric = metric;
}

}  // namespace globe::detail
