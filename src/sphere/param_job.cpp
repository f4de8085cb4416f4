#include "globe/sphere/param_job.h"

#include "globe/core/timer.h"
#include "globe/mesh/io.h"
#include "globe/sphere/param_file.h"

namespace globe {

SphereParamOptions ParamJobOptions::pipeline_param_options() {
  SphereParamOptions o;
  o.stretch.hole_face_weight = kDefaultHoleWeight;
  return o;
}

nlohmann::json ParamJobResult::report() const {
  const SphereParamOptions& o = options.param;
  const SphereParamResult& r = result;
  nlohmann::json j;
  j["file"] = input;
  j["vertices"] = vertices;
  j["faces"] = faces;
  j["effort"] = o.effort;
  j["reproducible"] = o.reproducible;
  j["method"] = o.method == VertexOptimizer::PaperLineSearch ? "paper" : "newton";
  j["integration"] = o.stretch.integration == StretchIntegration::PaperPieces ? "paper" : "exact";
  j["seed"] = o.seed;
  j["stretch_efficiency"] = r.stretch_efficiency;
  j["rms_stretch"] = r.rms_stretch;
  j["linf_stretch"] = r.linf_stretch;
  j["flipped_triangles"] = r.flipped_triangles;
  j["min_spherical_area"] = r.min_spherical_area;
  j["spherical_area"] = r.spherical_area;
  j["vertex_visits"] = r.vertex_visits;
  j["global_relaxations"] = r.global_relaxations;
  j["global_newton_iterations"] = r.global_newton_iterations;
  j["seconds_newton_hessians"] = r.seconds_newton_hessians;
  j["seconds_newton_solves"] = r.seconds_newton_solves;
  j["seconds_insertion"] = r.seconds_insertion;
  nlohmann::json levels = nlohmann::json::array();
  for (const SphereParamLevel& l : r.levels)
    levels.push_back({{"vertices", l.vertices},
                      {"newton_iterations", l.newton_iterations},
                      {"healed_vertices", l.healed_vertices},
                      {"energy_before", l.energy_before},
                      {"energy_after", l.energy_after},
                      {"seconds", l.seconds}});
  j["levels"] = levels;
  j["converged"] = r.converged;
  j["seconds_pm"] = r.seconds_pm;
  j["seconds_param"] = r.seconds_param;
  j["seconds_total"] = seconds_total;
  j["threads"] = r.threads;
  j["outputs"] = outputs;
  j.update(holes);
  j["notes"] = notes;
  return j;
}

namespace {

ParamJobResult run(const Mesh& raw, const PreparedInput& in, std::string_view input_name,
                   const ParamJobOptions& options, const Progress& progress,
                   const Stopwatch& total) {
  ParamJobResult out;
  out.input = std::string(input_name);
  out.options = options;
  out.vertices = in.mesh.n_vertices();
  out.faces = in.mesh.n_faces();
  out.holes = in.hole_report();
  out.notes = in.notes;
  out.result = parametrize_sphere(in.mesh, options.param, progress);
  if (!options.output_prefix.empty())
    out.outputs =
        write_parametrization_files(options.output_prefix, raw, in, out.result.sphere_points);
  out.seconds_total = total.seconds();
  return out;
}

}  // namespace

ParamJobResult param_job(const Mesh& raw, const PreparedInput& in, std::string_view input_name,
                         const ParamJobOptions& options, const Progress& progress) {
  const Stopwatch total;
  return run(raw, in, input_name, options, progress, total);
}

ParamJobResult param_job(const std::filesystem::path& input, const ParamJobOptions& options,
                         const Progress& progress) {
  const Stopwatch total;
  const Mesh raw = read_mesh(input);
  const PreparedInput in = prepare_input(raw, options.prepare);
  return run(raw, in, input.string(), options, progress, total);
}

}  // namespace globe
