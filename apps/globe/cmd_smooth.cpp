// `globe smooth INPUT -o smooth.ply [--format F] [--resolution R] [--fit
// interpolate|least-squares]`: one bicubic B-spline surface over a flat-octa geometry image (paper
// §6, after Losasso et al. 2003; smooth/smooth.h). INPUT is a `globe remesh --domain flat-octa`
// folder or a closed genus-0 mesh (parametrized and remeshed here at --n). Writes the R × R
// tessellation with analytic normals and the control grid as <stem>.control.npy and
// <stem>.control.exr.
#include <cmath>
#include <cstdio>
#include <memory>

#include "cli_common.h"
#include "globe/smooth/smooth.h"

namespace globe::cli {

namespace {

struct SmoothArgs {
  std::string input;
  std::string output;
  std::string format;
  int resolution = 257;
  int max_resolution = kDefaultMaxSmoothResolution;
  std::string fit = "interpolate";
  int n = 128;
  int effort = 2;
  std::int64_t samples = 500'000;
  bool no_metrics = false;
  CommonFlags common;
};

nlohmann::json accuracy_json(const CompareResult& r) {
  return {{"psnr_db", std::isfinite(r.psnr_db) ? nlohmann::json(r.psnr_db) : nlohmann::json()},
          {"rms_symmetric", r.rms_symmetric},
          {"rms_a_to_b", r.rms_a_to_b},
          {"rms_b_to_a", r.rms_b_to_a},
          {"hausdorff", r.hausdorff},
          {"bbox_diagonal", r.bbox_diagonal},
          {"samples", r.samples},
          {"seconds", r.seconds}};
}

void run_smooth(const SmoothArgs& a) {
  // A wrong format or a name that contradicts it fails before any work.
  const MeshFormat format = output_mesh_format(a.output, mesh_format_flag(a.format));
  SmoothMeshOptions o;
  o.smooth.resolution = a.resolution;
  o.smooth.max_resolution = a.max_resolution;
  o.smooth.fit.fit = parse_smooth_fit(a.fit);
  o.n = a.n;
  o.param.effort = a.effort;
  o.metrics = !a.no_metrics;
  o.compare.samples = a.samples;
  const SmoothResult r = smooth_input(a.input, o, make_progress_printer(a.common.quiet));
  write_smooth_files(a.output, r, format);
  const SmoothFitResult& f = r.fit;
  const Mesh& m = r.tessellation.mesh;
  const bool from_mesh = r.accuracy.samples > 0 || r.seconds_param > 0;
  if (a.common.json) {
    nlohmann::json j;
    j["input"] = a.input;
    j["output"] = a.output;
    j["format"] = mesh_format_name(format);
    j["control_npy"] = smooth_control_npy_path(a.output).string();
    j["control_exr"] = smooth_control_exr_path(a.output).string();
    j["fit"] = smooth_fit_name(f.fit);
    j["image_n"] = r.image_n;
    j["control_n"] = f.surface.n();
    j["control_grid"] = f.surface.size();
    j["resolution"] = r.tessellation.resolution;
    j["vertices"] = m.n_vertices();
    j["faces"] = m.n_faces();
    j["solver"] = {{"iterations", f.iterations},
                   {"residual", f.residual},
                   {"converged", f.converged},
                   {"max_sample_error", f.max_sample_error},
                   {"rms_sample_error", f.rms_sample_error},
                   {"seconds", f.seconds}};
    if (from_mesh) {
      j["stretch_efficiency_dm"] = r.stretch_efficiency_dm;
      if (r.accuracy.samples > 0) {
        j["remesh_accuracy"] = accuracy_json(r.remesh_accuracy);
        j["accuracy"] = accuracy_json(r.accuracy);
      }
      j["seconds_param"] = r.seconds_param;
      j["seconds_remesh"] = r.seconds_remesh;
      j["seconds_compare"] = r.seconds_compare;
    }
    j["seconds_tessellate"] = r.seconds_tessellate;
    j["seconds"] = r.seconds;
    print_json(j);
    return;
  }
  std::printf(
      "%s: %s fit of the n=%d image -> %d x %d control grid (%d CG iterations, max "
      "sample error %.3g)\n",
      a.input.c_str(), smooth_fit_name(f.fit).c_str(), r.image_n, f.surface.size(),
      f.surface.size(), f.iterations, f.max_sample_error);
  if (r.accuracy.samples > 0)
    std::printf("  PSNR %.2f dB (the flat-octa remesh at n=%d: %.2f dB)\n", r.accuracy.psnr_db,
                r.image_n, r.remesh_accuracy.psnr_db);
  std::printf("  wrote %s (%d x %d: %d vertices, %d faces), %s, %s  (%.2f s)\n", a.output.c_str(),
              a.resolution, a.resolution, m.n_vertices(), m.n_faces(),
              smooth_control_npy_path(a.output).string().c_str(),
              smooth_control_exr_path(a.output).string().c_str(), r.seconds);
}

}  // namespace

void register_smooth_command(CLI::App& app) {
  auto args = std::make_shared<SmoothArgs>();
  auto* sub = app.add_subcommand(
      "smooth",
      "One bicubic B-spline surface over a flat-octa geometry image, tessellated at R x R with "
      "analytic normals (paper section 6, Losasso et al. 2003)");
  sub->add_option("input", args->input,
                  "A `globe remesh --domain flat-octa` output directory, or a closed genus-0 mesh")
      ->required();
  sub->add_option("-o,--output", args->output,
                  "Tessellation (.ply keeps the normals); the control grid is written beside it "
                  "as <stem>.control.npy and <stem>.control.exr")
      ->required();
  add_mesh_format_flag(sub, args->format,
                       "Format of the tessellation (default: from the -o extension; ply and glb "
                       "keep the normals)");
  sub->add_option("--resolution", args->resolution,
                  "Tessellation R: R x R parameter samples, welded across the cuts (default 257)");
  sub->add_option("--max-resolution", args->max_resolution,
                  "Memory guard on --resolution (default 4097, ~1.5 GB of mesh)");
  sub->add_option("--fit", args->fit,
                  "interpolate (default: the surface passes through every sample) or "
                  "least-squares (a control grid at n/2 fitted to all samples)");
  sub->add_option("-n", args->n,
                  "Mesh input: control grid n, (2n+1)^2 control points (default 128; least "
                  "squares remeshes at 2n)")
      ->check(CLI::Range(1, 4096));
  sub->add_option("--effort", args->effort, "Mesh input: parametrization effort 0..5 (default 2)")
      ->check(CLI::Range(0, 5));
  sub->add_option("--samples", args->samples,
                  "Mesh input: samples per side for PSNR (default 500000)")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{1} << 34));
  sub->add_flag("--no-metrics", args->no_metrics, "Mesh input: skip the accuracy measurement");
  add_common_flags(sub, args->common);
  sub->callback([args] { run_smooth(*args); });
}

}  // namespace globe::cli
