#include "pipeline.h"

#include "globe/core/error.h"
#include "globe/mesh/analysis.h"

namespace globe::python {

RemeshJob remesh_job(const Mesh& raw, const PrepareInputOptions& prepare,
                     const SphereParamOptions& param, const RemeshOptions& options,
                     const std::vector<Vec3>* sphere_points, const Progress& progress) {
  RemeshJob job;
  RemeshOptions o = options;
  std::vector<Vec3> sphere;
  if (sphere_points) {
    const MeshInfo info = analyze_mesh(raw);
    const std::string name = raw.name.empty() ? std::string("mesh") : raw.name;
    if (!info.is_closed_genus0())
      throw_invalid_input(name +
                          ": sphere_points need the closed genus-0 mesh they parametrize (the "
                          "`mesh` of globe.parametrize's result)");
    if (o.modulate_metric) {
      job.notes.push_back(
          "modulate_metric has no effect with sphere_points (the parametrization is given)");
      o.modulate_metric = false;
    }
    job.mesh = raw;
    sphere = *sphere_points;
  } else {
    job.input = prepare_input(raw, prepare);
    job.notes = job.input->notes;
    job.mesh = job.input->mesh;
    const SphereParamOptions po = remesh_param_options(o, param);
    SphereParamResult pr = parametrize_sphere(job.mesh, po, progress);
    sphere = std::move(pr.sphere_points);
    job.seconds_param = pr.seconds_total;
    job.stretch_efficiency_sm_param = pr.stretch_efficiency;
  }
  job.result = remesh_geometry_image(job.mesh, sphere, o, progress);
  return job;
}

}  // namespace globe::python
