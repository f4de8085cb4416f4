#include "globe/sphere/param_job.h"

#include <filesystem>

#include "globe/core/error.h"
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
  if (!options.pin_file.empty()) {
    nlohmann::json pins = nlohmann::json::array();
    for (size_t i = 0; i < pinned_vertices.size(); ++i)
      pins.push_back({{"vertex", pinned_vertices[i]},
                      {"target", {pin_targets[i].x(), pin_targets[i].y(), pin_targets[i].z()}}});
    j["pin"] = {
        {"file", options.pin_file},
        {"pins", pins},
        {"max_error", pinned.max_error},
        {"stretch_efficiency_free", stretch_efficiency_free},
        {"stretch_ratio",
         stretch_efficiency_free > 0.0 ? result.stretch_efficiency / stretch_efficiency_free : 0.0},
        {"coarse_vertices", pinned.coarse_vertices},
        {"homotopy_steps", pinned.steps},
        {"max_distance", pinned.max_distance},
        {"seconds_pm", pinned.seconds_pm},
        {"seconds_coarse", pinned.seconds_coarse},
        {"seconds_levels", pinned.seconds_levels},
        {"seconds_final", pinned.seconds_final},
        {"seconds", pinned.seconds}};
  }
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
  // A missing output folder is found before the parametrization, not after it (minutes on
  // large inputs).
  if (!options.output_prefix.empty()) {
    const std::filesystem::path folder = std::filesystem::path(options.output_prefix).parent_path();
    if (!folder.empty() && !std::filesystem::is_directory(folder))
      throw_io_error(options.output_prefix + ": the folder " + folder.string() +
                     " does not exist; create it or write the parametrization elsewhere");
  }
  out.result = parametrize_sphere(in.mesh, options.param, progress);
  if (!options.pin_file.empty()) {
    out.stretch_efficiency_free = out.result.stretch_efficiency;
    ConstrainOptions pin = options.pin;
    pin.stretch = options.param.stretch;  // the hole weight of the parametrization
    out.pinned = pin_sphere_map(in, options.pin_file, pin, out.result, out.pinned_vertices,
                                out.pin_targets, progress);
  }
  if (!options.output_prefix.empty())
    out.outputs =
        write_parametrization_files(options.output_prefix, raw, in, out.result.sphere_points);
  out.seconds_total = total.seconds();
  return out;
}

}  // namespace

ConstrainResult pin_sphere_map(const PreparedInput& in, const std::string& pin_file,
                               const ConstrainOptions& options, SphereParamResult& result,
                               std::vector<Index>& vertices, std::vector<Vec3>& targets,
                               const Progress& progress) {
  const std::vector<PinPoint> pins = read_pin_file(pin_file);
  // Pin indices are the raw input's; validation may have renumbered (prepared.vertex_map).
  const std::vector<Index>& map = in.prepared.vertex_map;
  std::vector<Index> to_mesh(static_cast<std::size_t>(in.input_vertices), -1);
  for (std::size_t v = 0; v < map.size(); ++v)
    if (map[v] >= 0 && map[v] < in.input_vertices) to_mesh[map[v]] = static_cast<Index>(v);
  if (map.empty())
    for (Index v = 0; v < in.input_vertices && v < in.mesh.n_vertices(); ++v) to_mesh[v] = v;
  std::vector<PinPoint> local = pins;
  for (PinPoint& p : local) {
    const std::string where = pin_file + ":" + std::to_string(p.line) + ": ";
    if (p.point.vertex < 0)
      throw_invalid_input(where +
                          "a face pin; globe param and globe remesh pin vertices (give the "
                          "nearest vertex); face points are for globe morph's feature files");
    if (p.point.vertex >= in.input_vertices)
      throw_invalid_input(where + "vertex " + std::to_string(p.point.vertex) +
                          " is out of range (the input has " + std::to_string(in.input_vertices) +
                          " vertices, 0.." + std::to_string(in.input_vertices - 1) + ")");
    const Index m = to_mesh[p.point.vertex];
    if (m < 0)
      throw_invalid_input(where + "vertex " + std::to_string(p.point.vertex) +
                          " is not used by any face (validation dropped it); pin another vertex");
    p.point.vertex = m;
  }
  Mesh mesh = in.mesh;
  resolve_pins(mesh, pin_file, local, vertices, targets);
  const ConstrainResult c =
      constrain_sphere_map(in.mesh, result.sphere_points, vertices, targets, options, progress);
  result.set_stretch_statistics(measure_stretch(in.mesh, result.sphere_points, options.stretch));
  return c;
}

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
