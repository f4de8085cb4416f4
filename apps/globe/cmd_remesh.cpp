// `globe remesh MESH --domain tetra|octa|cube|flat-octa -n N -o DIR [--map NAME] [--param
// PREFIX.ply] [--json]`: spherical remeshing into a geometry image (paper §4–§5,
// remesh/remesh.h). Parametrizes first (sphere/parametrize.h) unless --param names the PREFIX.ply
// written by `globe param` (per-vertex sx sy sz). DIR receives geometry.exr, geometry.npy,
// normals.exr, remesh.ply, remesh.obj, preview.png, mask.png (if samples are invalid) and
// report.json. An open input's holes are closed as `globe param` closes them (deterministic), and
// its PREFIX.ply holds the closed mesh. --modulate-metric (beyond the paper, §7) parametrizes with
// the D → S map's metric so that the stretch of D → M is minimized directly.
#include <cstdio>
#include <memory>

#include "cli_common.h"
#include "globe/remesh/remesh_job.h"
#include "globe/render/figures.h"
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
  std::string pin;
  bool modulate_metric = false;
  int effort = 2;
  bool reproducible = false;
  std::uint64_t seed = 1;
  std::int64_t samples = RemeshOptions{}.compare.samples;
  bool no_metrics = false;
  bool keep_orientation = false;
  int orient_starts = OrientOptions{}.starts;
  std::string split = cell_split_name(RemeshOptions{}.split);
  std::string format;
  PipelineFlags pipeline;
  CommonFlags common;
};

void run_remesh(const RemeshArgs& a) {
  RemeshJobOptions j;
  RemeshOptions& o = j.remesh;
  o.domain = parse_domain_type(a.domain);
  o.n = a.n;  // 0: the paper's size for the domain
  o.map.kind = parse_domain_map_kind(a.map);
  o.metrics = !a.no_metrics;
  o.optimize_orientation = !a.keep_orientation;
  o.orient.starts = a.orient_starts;
  o.split = parse_cell_split(a.split);
  o.compare.samples = a.samples;
  o.compare.seed = a.seed;
  o.modulate_metric = a.modulate_metric;
  j.prepare = a.pipeline.prepare;
  j.param.effort = a.effort;
  j.param.reproducible = a.reproducible;
  j.param.seed = a.seed;
  j.param.stretch.hole_face_weight = a.pipeline.hole_weight;
  j.param_file = a.param;
  j.save_param = a.save_param;
  j.pin_file = a.pin;
  j.output_dir = a.output;
  j.mesh_format = folder_format(a.format);
  const RemeshJobResult r = remesh_job(a.input, j, make_progress_printer(a.common.quiet));
  // remesh.png, sphere.png, remesh.glb (the render stage builds on remesh, not the other way;
  // with --format glb the folder already has remesh.glb).
  write_remesh_views(a.output, r.mesh, r.sphere_points, r.result,
                     {.gltf = j.mesh_format != MeshFormat::Glb});
  if (a.common.json) {
    print_json(r.report());
    return;
  }
  const RemeshResult& m = r.result;
  std::printf("%s: %s n=%d -> %dx%d%s geometry image, remesh %d vertices, %d faces\n",
              a.input.c_str(), domain_name(r.options.domain).c_str(), r.options.n, m.grid.width,
              m.grid.height, m.grid.charts > 1 ? "x6" : "", m.remesh.mesh.n_vertices(),
              m.remesh.mesh.n_faces());
  std::printf("  stretch efficiency S->M %.3f, D->S %.3f, D->M %.3f\n",
              m.stretch_efficiency_sm > 0 ? m.stretch_efficiency_sm : r.stretch_efficiency_sm_param,
              m.stretch_efficiency_ds, m.stretch_dm.efficiency);
  if (r.options.metrics)
    std::printf("  PSNR %.2f dB (rms %.4g, hausdorff %.4g, bbox diagonal %.4g)\n",
                m.accuracy.psnr_db, m.accuracy.rms_symmetric, m.accuracy.hausdorff,
                m.accuracy.bbox_diagonal);
  std::printf("  seconds: param %.2f, sampling %.2f, metrics %.2f, total %.2f\n", r.seconds_param,
              m.seconds_locator + m.seconds_sampling, m.seconds_metrics, r.seconds_total);
  const std::string other = j.mesh_format == MeshFormat::Ply || j.mesh_format == MeshFormat::Glb
                                ? ""
                                : "remesh" + mesh_format_extension(j.mesh_format) + ",";
  std::printf(
      "  wrote %s/{geometry.exr,geometry.npy,normals.exr,remesh.ply,%sdiagonals.npy,preview.png,"
      "remesh.png,sphere.png,remesh.glb,report.json}\n",
      a.output.c_str(), other.c_str());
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
      ->check(CLI::Range(1, RemeshOptions::kMaxN));
  sub->add_option("-o,--output", args->output, "Output directory")->required();
  sub->add_option("--map", args->map,
                  "D->S map: optimized (default), gnomonic, 2-slerp, arvo-turk, buss-fillmore, "
                  "area, subdivision");
  sub->add_option("--param", args->param,
                  "Existing parametrization PREFIX.ply from `globe param` (skips parametrizing)");
  sub->add_option("--save-param", args->save_param,
                  "Also write the parametrization made here to PREFIX.ply (as `globe param` does; "
                  "reuse it with --param)");
  sub->add_option("--pin", args->pin,
                  "Pin file: lines \"v VERTEX x y z\" put input vertex VERTEX exactly on the "
                  "sphere point (x, y, z) in the parametrization made here (docs/morph.md)");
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
  add_mesh_format_flag(sub, args->format, kFolderFormatHelp);
  add_pipeline_flags(sub, args->pipeline);
  add_common_flags(sub, args->common);
  sub->callback([args] { run_remesh(*args); });
}

}  // namespace globe::cli
