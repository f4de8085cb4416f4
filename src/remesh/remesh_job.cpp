#include "globe/remesh/remesh_job.h"

#include <cmath>
#include <future>
#include <optional>

#include "globe/core/error.h"
#include "globe/core/timer.h"
#include "globe/gim/folder.h"
#include "globe/mesh/holes.h"
#include "globe/mesh/io.h"
#include "globe/sphere/param_file.h"

namespace globe {

nlohmann::json RemeshJobResult::report() const {
  const RemeshOptions& o = options;
  const RemeshResult& r = result;
  nlohmann::json j;
  j["input"] = input;
  j["input_vertices"] = mesh.n_vertices();
  j["input_faces"] = mesh.n_faces();
  j["domain"] = domain_name(o.domain);
  j["n"] = o.n;
  j["map"] = domain_map_kind_name(o.map.kind);
  j["modulate_metric"] = o.modulate_metric;
  j["grid"] = {{"width", r.grid.width}, {"height", r.grid.height}, {"charts", r.grid.charts}};
  j["samples_total"] = r.grid.n_samples();
  j["unique_vertices"] = r.remesh.mesh.n_vertices();
  j["faces"] = r.remesh.mesh.n_faces();
  j.update(holes);
  j["non_hole_vertices"] = r.remesh.mesh.n_vertices();
  j["remesh_boundary_loops"] = remesh_boundary_loops;
  j["invalid_samples"] = r.samples.invalid_samples;
  j["hole_cell_samples"] = r.hole_cell_samples;
  j["unlocated_samples"] = r.samples.unlocated_samples;
  j["dropped_faces"] = r.remesh.dropped_faces;
  j["stretch_efficiency_sm"] =
      r.stretch_efficiency_sm > 0 ? r.stretch_efficiency_sm : stretch_efficiency_sm_param;
  j["flipped_triangles"] = r.flipped_triangles;
  j["spherical_area_over_4pi"] = r.spherical_area / kFourPi;
  j["stretch_efficiency_ds"] = r.stretch_efficiency_ds;
  j["stretch_efficiency_dm"] = r.stretch_dm.efficiency;
  {
    const OrientResult& ot = r.orientation;
    nlohmann::json rot = nlohmann::json::array();
    for (int i = 0; i < 3; ++i)
      rot.push_back({ot.rotation(i, 0), ot.rotation(i, 1), ot.rotation(i, 2)});
    j["orientation"] = {{"optimized", o.optimize_orientation},
                        {"rotation", rot},
                        {"angle_degrees", ot.angle * 180.0 / kPi},
                        {"coarse_n", ot.n},
                        {"coarse_efficiency_dm_before", ot.efficiency_before},
                        {"coarse_efficiency_dm_after", ot.efficiency_after},
                        {"evaluations", ot.evaluations},
                        {"starts", o.orient.starts},
                        {"start", ot.start}};
  }
  if (pinned.seconds > 0.0)
    j["pin"] = {{"max_error", pinned.max_error},
                {"stretch_efficiency_free", stretch_efficiency_free},
                {"stretch_ratio", stretch_efficiency_free > 0.0
                                      ? stretch_efficiency_sm_param / stretch_efficiency_free
                                      : 0.0},
                {"coarse_vertices", pinned.coarse_vertices},
                {"homotopy_steps", pinned.steps},
                {"seconds", pinned.seconds}};
  j["split"] = cell_split_name(o.split);
  if (o.metrics) {
    auto num = [](double v) {
      return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
    };
    j["psnr_db"] = num(r.accuracy.psnr_db);
    j["rms_symmetric"] = r.accuracy.rms_symmetric;
    j["rms_a_to_b"] = r.accuracy.rms_a_to_b;
    j["rms_b_to_a"] = r.accuracy.rms_b_to_a;
    j["hausdorff"] = r.accuracy.hausdorff;
    j["bbox_diagonal"] = r.accuracy.bbox_diagonal;
    j["metric_samples"] = r.accuracy.samples;
  }
  j["seconds"] = {{"read", seconds_read},         {"param", seconds_param},
                  {"domain", r.seconds_domain},   {"locator", r.seconds_locator},
                  {"orient", r.seconds_orient},   {"sampling", r.seconds_sampling},
                  {"remesh", r.seconds_remesh},   {"stretch", r.seconds_stretch},
                  {"compare", r.seconds_compare}, {"metrics", r.seconds_metrics},
                  {"write", seconds_write},       {"total", seconds_total}};
  j["outputs"] = output_dir;
  j["notes"] = notes;
  return j;
}

namespace {

RemeshJobResult run(const Mesh& raw, std::string_view input_name, const RemeshJobOptions& options,
                    const Progress& progress, const Stopwatch& total) {
  RemeshJobResult out;
  out.input = std::string(input_name);
  out.output_dir = options.output_dir;
  RemeshOptions o = options.remesh;
  o.n = o.resolved_n();
  // The same validation and (deterministic) hole filling as the parametrization job, so an open
  // input is remeshed as exactly the closed mesh that was parametrized.
  const PreparedInput pin = prepare_input(raw, options.prepare);
  out.notes = pin.notes;
  out.holes = pin.hole_report();

  // What does not depend on the parametrization is prepared on a second thread meanwhile: the
  // domain grid and maps, and (when parametrizing here) the input's closest-point tree. The
  // progressive-mesh build at the start of the parametrization is serial, so this mostly fills
  // the idle core.
  struct Early {
    std::optional<RemeshDomain> domain;
    std::optional<AccuracyReference> accuracy;
  };
  std::future<Early> early;
  auto start_early = [&](const Mesh* reference) {
    early = std::async(std::launch::async, [o, reference] {
      Early e;
      e.domain.emplace(prepare_remesh_domain(o));
      if (reference) e.accuracy.emplace(accuracy_reference(*reference));
      return e;
    });
  };
  std::vector<Vec3> sphere;
  if (!options.param_file.empty() && !options.pin_file.empty())
    throw_invalid_input(std::string(input_name) + ": --pin " + options.pin_file +
                        " constrains the parametrization made here; drop --param " +
                        options.param_file + " (or pin when making it: globe param --pin)");
  if (!options.param_file.empty()) {
    const std::filesystem::path ply = param_file_path(options.param_file);
    start_early(nullptr);  // the mesh is known only after reading the PLY
    ParamFile file = read_param_file(ply);
    sphere = std::move(file.sphere_points);
    if (o.modulate_metric) {
      out.notes.push_back(
          "--modulate-metric has no effect with --param (the parametrization is given); run "
          "without --param to parametrize with the D->M-modulated metric");
      o.modulate_metric = false;
    }
    out.mesh = match_param_file(file, ply, raw, input_name, pin, out.notes);
  } else {
    out.mesh = pin.mesh;
    start_early(o.metrics ? &out.mesh : nullptr);
    SphereParamResult pr =
        parametrize_sphere(out.mesh, remesh_param_options(o, options.param), progress);
    if (!options.pin_file.empty()) {
      out.stretch_efficiency_free = pr.stretch_efficiency;
      ConstrainOptions co = options.pin;
      co.stretch = options.param.stretch;
      std::vector<Index> pinned;
      std::vector<Vec3> targets;
      out.pinned = pin_sphere_map(pin, options.pin_file, co, pr, pinned, targets, progress);
    }
    sphere = pr.sphere_points;
    out.seconds_param = pr.seconds_total + out.pinned.seconds;
    out.stretch_efficiency_sm_param = pr.stretch_efficiency;
    if (!options.save_param.empty()) write_closed_param_file(options.save_param, pin, sphere);
  }
  out.seconds_read = total.seconds() - out.seconds_param;

  Early prepared_early = early.get();
  // The files are written (and the remesh's boundary counted) while the stretch and the
  // accuracy are measured.
  RemeshPrepared prepared;
  prepared.domain = &*prepared_early.domain;
  if (prepared_early.accuracy) prepared.accuracy = &*prepared_early.accuracy;
  prepared.beside_metrics = [&](const RemeshResult& partial) {
    if (!options.output_dir.empty()) {
      Stopwatch w;
      write_remesh_files(options.output_dir, partial, options.mesh_format);
      out.seconds_write = w.seconds();
    }
    out.remesh_boundary_loops = static_cast<Index>(find_boundary_loops(partial.remesh.mesh).size());
  };
  out.result = remesh_geometry_image(out.mesh, sphere, o, progress, prepared);
  out.sphere_points = std::move(sphere);
  out.options = o;
  out.seconds_total = total.seconds();
  if (!options.output_dir.empty()) write_geometry_image_report(options.output_dir, out.report());
  return out;
}

}  // namespace

RemeshJobResult remesh_job(const Mesh& raw, std::string_view input_name,
                           const RemeshJobOptions& options, const Progress& progress) {
  const Stopwatch total;
  return run(raw, input_name, options, progress, total);
}

RemeshJobResult remesh_job(const std::filesystem::path& input, const RemeshJobOptions& options,
                           const Progress& progress) {
  const Stopwatch total;
  const Mesh raw = read_mesh(input);
  return run(raw, input.string(), options, progress, total);
}

}  // namespace globe
