#include "pipeline.h"

#include "globe/core/error.h"

namespace globe::python {

PreparedInput prepare_input(const Mesh& raw, const InputOptions& options) {
  PipelineInputOptions po;
  po.largest_component = options.largest_component;
  po.repair_degenerate = options.repair_degenerate;
  po.allow_boundaries = true;
  PreparedInput in;
  in.prepared = prepare_pipeline_input(raw, po);
  in.notes = in.prepared.notes;
  if (in.prepared.info.boundary_loops == 0) {
    in.mesh = in.prepared.mesh;
    return in;
  }
  HoleFillResult filled = fill_holes(in.prepared.mesh);
  in.mesh = std::move(filled.mesh);
  in.boundary_loops = filled.boundary_loops;
  in.loop_lengths = filled.loop_lengths;
  in.hole_faces = filled.hole_faces;
  in.added_vertices = filled.added_vertices;
  in.notes.push_back("closed " + std::to_string(filled.boundary_loops) + " boundary loop(s) with " +
                     std::to_string(filled.hole_faces) + " hole faces (" +
                     std::to_string(filled.added_vertices) +
                     " added vertices); hole faces are weighted by hole_weight");
  return in;
}

ParamJob parametrize_job(const Mesh& raw, const InputOptions& input, const SphereParamOptions& o,
                         const Progress& progress) {
  ParamJob job;
  job.input = prepare_input(raw, input);
  SphereParamOptions po = o;
  po.stretch.hole_face_weight = input.hole_weight;
  job.result = parametrize_sphere(job.input.mesh, po, progress);
  return job;
}

RemeshJob remesh_job(const Mesh& raw, const InputOptions& input, const SphereParamOptions& param,
                     const RemeshOptions& options, const std::vector<Vec3>* sphere_points,
                     const Progress& progress) {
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
    job.input = prepare_input(raw, input);
    job.notes = job.input->notes;
    job.mesh = job.input->mesh;
    SphereParamOptions po = param;
    po.stretch.hole_face_weight = input.hole_weight;
    po = remesh_param_options(o, po);
    SphereParamResult pr = parametrize_sphere(job.mesh, po, progress);
    sphere = std::move(pr.sphere_points);
    job.seconds_param = pr.seconds_total;
    job.stretch_efficiency_sm_param = pr.stretch_efficiency;
  }
  job.result = remesh_geometry_image(job.mesh, sphere, o, progress);
  return job;
}

}  // namespace globe::python
