// `globe remesh MESH --domain tetra|octa|cube|flat-octa -n N -o DIR [--map NAME] [--param
// PREFIX.ply] [--json]`: spherical remeshing into a geometry image (paper §4–§5,
// remesh/remesh.h). Parametrizes first (sphere/parametrize.h) unless --param names the PREFIX.ply
// written by `globe param` (per-vertex sx sy sz). DIR receives geometry.exr, geometry.npy,
// normals.exr, remesh.ply, remesh.obj, preview.png, mask.png (if samples are invalid) and
// report.json. An open input's holes are closed as `globe param` closes them (deterministic), and
// its PREFIX.ply holds the closed mesh. --modulate-metric (beyond the paper, §7) parametrizes with
// the D → S map's metric so that the stretch of D → M is minimized directly.
#include <cmath>
#include <cstdio>
#include <exception>
#include <future>
#include <memory>
#include <optional>

#include "cli_common.h"
#include "globe/core/atomic_file.h"
#include "globe/core/error.h"
#include "globe/core/timer.h"
#include "globe/mesh/io.h"
#include "globe/mesh/validate.h"
#include "globe/remesh/remesh.h"
#include "globe/render/figures.h"
#include "globe/sphere/param_file.h"
#include "globe/sphere/parametrize.h"
#include "pipeline_input.h"

namespace globe::cli {

namespace {

struct RemeshArgs {
  std::string input;
  std::string domain = "octa";
  int n = 0;
  std::string output;
  std::string map = "optimized";
  std::string param;
  std::string save_param;
  bool modulate_metric = false;
  int effort = 2;
  bool reproducible = false;
  std::uint64_t seed = 1;
  std::int64_t samples = RemeshOptions{}.compare.samples;
  bool no_metrics = false;
  bool keep_orientation = false;
  int orient_starts = OrientOptions{}.starts;
  std::string split = cell_split_name(RemeshOptions{}.split);
  PipelineFlags pipeline;
  CommonFlags common;
};

int default_n(DomainType t) {
  switch (t) {  // the paper's Table 3 sizes (about 65K unique samples each)
    case DomainType::Tetrahedron:
      return 181;
    case DomainType::Cube:
      return 104;
    default:
      return 128;
  }
}

void run_remesh(const RemeshArgs& a) {
  Stopwatch total, watch;
  const DomainType type = parse_domain_type(a.domain);
  RemeshOptions o;
  o.domain = type;
  o.n = a.n > 0 ? a.n : default_n(type);
  o.map.kind = parse_domain_map_kind(a.map);
  const bool metrics = !a.no_metrics;
  o.metrics = metrics;
  o.optimize_orientation = !a.keep_orientation;
  o.orient.starts = a.orient_starts;
  o.split = parse_cell_split(a.split);
  o.compare.samples = a.samples;
  o.compare.seed = a.seed;
  const Progress progress = make_progress_printer(a.common.quiet);

  Mesh mesh;
  std::vector<Vec3> sphere;
  std::vector<std::string> notes;
  double seconds_param = 0.0, stretch_sm_param = 0.0;
  const Mesh raw = read_mesh(a.input);
  // The same validation and (deterministic) hole filling as `globe param`, so an open input is
  // remeshed as exactly the closed mesh that was parametrized.
  PreparedInput pin = prepare_input(raw, a.pipeline.prepare);
  notes = pin.notes;
  o.modulate_metric = a.modulate_metric;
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
  if (!a.param.empty()) {
    const std::filesystem::path ply = param_file_path(a.param);
    start_early(nullptr);  // the mesh is known only after reading the PLY
    ParamFile file = read_param_file(ply);
    sphere = std::move(file.sphere_points);
    if (a.modulate_metric) {
      notes.push_back(
          "--modulate-metric has no effect with --param (the parametrization is given); run "
          "without --param to parametrize with the D->M-modulated metric");
      o.modulate_metric = false;
    }
    mesh = match_param_file(file, ply, raw, a.input, pin, notes);
  } else {
    mesh = pin.mesh;
    start_early(metrics ? &mesh : nullptr);
    SphereParamOptions po;
    po.effort = a.effort;
    po.reproducible = a.reproducible;
    po.seed = a.seed;
    po.stretch.hole_face_weight = a.pipeline.hole_weight;
    po = remesh_param_options(o, po);
    const SphereParamResult pr = parametrize_sphere(mesh, po, progress);
    sphere = pr.sphere_points;
    seconds_param = pr.seconds_total;
    stretch_sm_param = pr.stretch_efficiency;
    if (!a.save_param.empty()) write_closed_param_file(a.save_param, pin, sphere);
  }
  const double seconds_read = watch.seconds() - seconds_param;

  Early prepared_early = early.get();
  // The files are written (and the remesh's boundary counted) while the stretch and the
  // accuracy are measured.
  double seconds_write = 0.0;
  RemeshPrepared prepared;
  prepared.domain = &*prepared_early.domain;
  if (prepared_early.accuracy) prepared.accuracy = &*prepared_early.accuracy;
  Index remesh_boundary_loops = 0;
  prepared.beside_metrics = [&](const RemeshResult& partial) {
    Stopwatch w;
    write_remesh_files(a.output, partial);
    write_remesh_views(a.output, mesh, sphere, partial);  // remesh.png, sphere.png, remesh.glb
    seconds_write = w.seconds();
    remesh_boundary_loops = static_cast<Index>(find_boundary_loops(partial.remesh.mesh).size());
  };
  RemeshResult r = remesh_geometry_image(mesh, sphere, o, progress, prepared);

  nlohmann::json j;
  j["input"] = a.input;
  j["input_vertices"] = mesh.n_vertices();
  j["input_faces"] = mesh.n_faces();
  j["domain"] = domain_name(type);
  j["n"] = o.n;
  j["map"] = domain_map_kind_name(o.map.kind);
  j["modulate_metric"] = o.modulate_metric;
  j["grid"] = {{"width", r.grid.width}, {"height", r.grid.height}, {"charts", r.grid.charts}};
  j["samples_total"] = r.grid.n_samples();
  j["unique_vertices"] = r.remesh.mesh.n_vertices();
  j["faces"] = r.remesh.mesh.n_faces();
  j.update(pin.hole_report());
  j["non_hole_vertices"] = r.remesh.mesh.n_vertices();
  j["remesh_boundary_loops"] = remesh_boundary_loops;
  j["invalid_samples"] = r.samples.invalid_samples;
  j["hole_cell_samples"] = r.hole_cell_samples;
  j["unlocated_samples"] = r.samples.unlocated_samples;
  j["dropped_faces"] = r.remesh.dropped_faces;
  j["stretch_efficiency_sm"] =
      r.stretch_efficiency_sm > 0 ? r.stretch_efficiency_sm : stretch_sm_param;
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
  j["split"] = cell_split_name(o.split);
  if (metrics) {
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
                  {"write", seconds_write},       {"total", total.seconds()}};
  j["outputs"] = a.output;
  j["notes"] = notes;
  write_string_atomically(std::filesystem::path(a.output) / "report.json", j.dump(2) + "\n");
  if (a.common.json) {
    print_json(j);
  } else {
    std::printf("%s: %s n=%d -> %dx%d%s geometry image, remesh %d vertices, %d faces\n",
                a.input.c_str(), domain_name(type).c_str(), o.n, r.grid.width, r.grid.height,
                r.grid.charts > 1 ? "x6" : "", r.remesh.mesh.n_vertices(), r.remesh.mesh.n_faces());
    std::printf("  stretch efficiency S->M %.3f, D->S %.3f, D->M %.3f\n",
                j["stretch_efficiency_sm"].get<double>(), r.stretch_efficiency_ds,
                r.stretch_dm.efficiency);
    if (metrics)
      std::printf("  PSNR %.2f dB (rms %.4g, hausdorff %.4g, bbox diagonal %.4g)\n",
                  r.accuracy.psnr_db, r.accuracy.rms_symmetric, r.accuracy.hausdorff,
                  r.accuracy.bbox_diagonal);
    std::printf("  seconds: param %.2f, sampling %.2f, metrics %.2f, total %.2f\n", seconds_param,
                r.seconds_locator + r.seconds_sampling, r.seconds_metrics, total.seconds());
    std::printf(
        "  wrote %s/{geometry.exr,geometry.npy,normals.exr,remesh.ply,remesh.obj,"
        "preview.png,report.json}\n",
        a.output.c_str());
  }
}

}  // namespace

void register_remesh_command(CLI::App& app) {
  auto args = std::make_shared<RemeshArgs>();
  auto* sub = app.add_subcommand("remesh",
                                 "Remesh a genus-0 mesh (holes closed, paper §5) into a geometry "
                                 "image over a spherical domain");
  sub->add_option("mesh", args->input, "Input mesh (OBJ, OFF, PLY, STL)")->required();
  sub->add_option("--domain", args->domain, "tetra, octa (default), cube or flat-octa");
  sub->add_option("-n", args->n,
                  "Tessellation (n+1 samples per domain edge); default: the paper's sizes "
                  "tetra 181, octa 128, cube 104, flat-octa 128")
      ->check(CLI::Range(1, 4096));
  sub->add_option("-o,--output", args->output, "Output directory")->required();
  sub->add_option("--map", args->map,
                  "D->S map: optimized (default), gnomonic, 2-slerp, arvo-turk, buss-fillmore, "
                  "area, subdivision");
  sub->add_option("--param", args->param,
                  "Existing parametrization PREFIX.ply from `globe param` (skips parametrizing)");
  sub->add_option("--save-param", args->save_param,
                  "Also write the parametrization made here to PREFIX.ply (as `globe param` does; "
                  "reuse it with --param)");
  sub->add_flag("--modulate-metric", args->modulate_metric,
                "Beyond the paper: parametrize minimizing the stretch of D->M (the sphere metric "
                "modulated by the domain map) instead of S->M; ignored with --param");
  sub->add_option("--effort", args->effort, "Parametrization effort 0..5 (default 2)")
      ->check(CLI::Range(0, 5));
  sub->add_flag("--reproducible", args->reproducible,
                "Parametrize with SphereParamOptions::reproducible (see globe param --help)");
  sub->add_option("--seed", args->seed, "Random seed (parametrization and metric samples)");
  sub->add_option("--samples", args->samples,
                  "Samples per side for PSNR (default 500000: within 0.02 dB of 10^6)")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{1} << 34));
  sub->add_flag("--no-metrics", args->no_metrics, "Skip PSNR/rms/Hausdorff");
  sub->add_flag("--keep-orientation", args->keep_orientation,
                "Sample the parametrization as given instead of rotating it to the orientation "
                "that maximizes the D->M stretch efficiency");
  sub->add_option("--orient-starts", args->orient_starts,
                  "Starts of the orientation search (the given frame, then fixed spread "
                  "rotations; the best is kept)")
      ->check(CLI::Range(1, 1000));
  sub->add_option("--split", args->split,
                  "How grid cells inside a domain face are split: domain (tetra/octa: the "
                  "domain's pattern; cube: shorter), shorter (shorter diagonal on the surface), "
                  "center (the diagonal closest to the surface at the cell centre)");
  add_pipeline_flags(sub, args->pipeline);
  add_common_flags(sub, args->common);
  sub->callback([args] { run_remesh(*args); });
}

}  // namespace globe::cli
