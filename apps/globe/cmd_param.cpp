// `globe param MESH -o PREFIX [--effort N] [--reproducible] [--integration exact|paper]
// [--threads N] [--seed N] [--pin FILE] [--json] [--quiet]`: spherical parametrization (paper §3,
// sphere/parametrize.h). Writes PREFIX.sphere.obj (the input's faces in input order, every vertex
// replaced by its unit-sphere point) and PREFIX.ply (the input mesh with per-vertex float
// properties sx sy sz; for an input with holes the closed mesh: input vertices and faces, then the
// added ones), both atomically.
#include <unistd.h>
#include <chrono>
#include <cstdio>
#include <memory>

#include "cli_common.h"
#include "globe/core/error.h"
#include "globe/core/timer.h"
#include "globe/mesh/io.h"
#include "globe/sphere/param_job.h"
#include "pipeline_input.h"

namespace globe::cli {

namespace {

struct ParamArgs {
  std::string input;
  std::string output;
  int effort = 2;
  bool reproducible = false;
  int threads = 0;
  std::uint64_t seed = 1;
  std::string method = "newton";
  std::string integration = "exact";
  std::string pin;
  PipelineFlags pipeline;
  CommonFlags common;
};

// Progress line for the "param" stage with vertices inserted / total; other stages go to the
// shared printer.
Progress make_param_progress(bool quiet, Index n_vertices) {
  if (quiet) return {};
  Progress shared = make_progress_printer(false);
  struct State {
    Stopwatch watch;
    double last = -1.0;
    bool started = false;
    bool tty = ::isatty(2) != 0;
  };
  auto st = std::make_shared<State>();
  return [shared, st, n_vertices](std::string_view stage, double fraction) {
    if (stage != "param") return shared(stage, fraction);
    if (!st->started) {
      st->started = true;
      st->watch.reset();
      std::fputc('\n', stderr);
    }
    const double t = st->watch.seconds();
    const double interval = st->tty ? 0.1 : 2.0;
    if (fraction < 1.0 && t - st->last < interval) return true;
    st->last = t;
    const auto inserted = static_cast<long long>(4 + fraction * (n_vertices - 4));
    const double eta = fraction > 1e-3 ? t * (1.0 - fraction) / fraction : 0.0;
    std::fprintf(stderr, "%sparam  vertices %lld/%d  %5.1f%%  elapsed %6.1fs  ETA %6.1fs%s",
                 st->tty ? "\r" : "", inserted, n_vertices, 100.0 * fraction, t, eta,
                 st->tty ? (fraction >= 1.0 ? "\n" : " ") : "\n");
    return true;
  };
}

void run_param(const ParamArgs& a) {
  if (a.output.empty()) throw_invalid_input("globe param: -o PREFIX is required");
  ParamJobOptions o;
  o.prepare = a.pipeline.prepare;
  o.output_prefix = a.output;
  o.param.effort = a.effort;
  o.param.reproducible = a.reproducible;
  o.param.threads = a.threads;
  o.param.seed = a.seed;
  o.param.stretch.hole_face_weight = a.pipeline.hole_weight;
  o.pin_file = a.pin;
  o.pin.threads = a.threads;
  if (a.method == "paper")
    o.param.method = VertexOptimizer::PaperLineSearch;
  else if (a.method != "newton")
    throw_invalid_input("globe param: --method must be 'newton' or 'paper', not '" + a.method +
                        "'");
  if (a.integration == "paper")
    o.param.stretch.integration = StretchIntegration::PaperPieces;
  else if (a.integration != "exact")
    throw_invalid_input("globe param: --integration must be 'exact' or 'paper', not '" +
                        a.integration + "'");
  // Read and prepared here (library calls) only so that the progress line can count the closed
  // mesh's vertices; the job itself is param_job.
  const Stopwatch total;
  const Mesh input = read_mesh(a.input);
  const PreparedInput pin = prepare_input(input, o.prepare);
  ParamJobResult r =
      param_job(input, pin, a.input, o, make_param_progress(a.common.quiet, pin.mesh.n_vertices()));
  r.seconds_total = total.seconds();
  if (a.common.json) {
    print_json(r.report());
  } else {
    const SphereParamResult& p = r.result;
    std::printf("%s: %d vertices, %d faces\n", a.input.c_str(), r.vertices, r.faces);
    std::printf("  stretch efficiency %.4f (rms stretch %.4f, worst L-inf %.3f)\n",
                p.stretch_efficiency, p.rms_stretch, p.linf_stretch);
    if (!a.pin.empty())
      std::printf("  %zu pins on their targets (max error %.2g), efficiency %.4f unpinned\n",
                  r.pinned_vertices.size(), r.pinned.max_error, r.stretch_efficiency_free);
    std::printf("  embedding: %d flipped triangles, min spherical area %.3g, area/4pi %.9f\n",
                p.flipped_triangles, p.min_spherical_area, p.spherical_area / kFourPi);
    std::printf("  seconds: pm %.2f, param %.2f, total %.2f (%d thread%s)\n", p.seconds_pm,
                p.seconds_param, r.seconds_total, p.threads, p.threads == 1 ? "" : "s");
    std::printf("  wrote %s, %s\n", r.outputs[0].c_str(), r.outputs[1].c_str());
  }
}

}  // namespace

void register_param_command(CLI::App& app) {
  auto args = std::make_shared<ParamArgs>();
  auto* sub = app.add_subcommand(
      "param", "Spherical parametrization of a genus-0 mesh (holes are closed, paper §5)");
  sub->add_option("mesh", args->input, "Input mesh (OBJ, OFF, PLY, STL)")->required();
  sub->add_option("-o,--output", args->output,
                  "Output prefix: writes PREFIX.sphere.obj and PREFIX.ply")
      ->required();
  sub->add_option("--effort", args->effort, "Time/quality trade-off 0..5 (default 2)")
      ->check(CLI::Range(0, 5));
  sub->add_flag("--reproducible", args->reproducible,
                "Converge the final level to its minimum, so scaled/translated copies "
                "that reach the same minimum agree to 1e-10 in efficiency (knight, bunny-7k, "
                "dinosaur-4k, spot; cow's and the horse's reach several; 2.5-10x the time; "
                "docs/robustness.md)");
  sub->add_option("--threads", args->threads, "Worker threads (0 = all cores)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--seed", args->seed, "Random seed (results are deterministic for a seed)");
  sub->add_option("--method", args->method,
                  "Vertex optimizer: newton (default) or paper (random great-circle searches)");
  sub->add_option("--integration", args->integration,
                  "Stretch integral: exact (default; the gnomonic map's, in closed form) or paper "
                  "(§3.4's planar pieces, which overestimate stretch slightly)");
  sub->add_option("--pin", args->pin,
                  "Pin file: lines \"v VERTEX x y z\" put input vertex VERTEX exactly on the "
                  "sphere point (x, y, z) (docs/morph.md)");
  add_pipeline_flags(sub, args->pipeline);
  add_common_flags(sub, args->common);
  sub->callback([args] { run_param(*args); });
}

}  // namespace globe::cli
