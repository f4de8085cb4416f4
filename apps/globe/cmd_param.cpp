// `globe param MESH -o PREFIX [--effort N] [--reproducible] [--integration exact|paper]
// [--threads N] [--seed N] [--json] [--quiet]`: spherical parametrization (paper §3,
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
#include "globe/mesh/validate.h"
#include "globe/sphere/param_file.h"
#include "globe/sphere/parametrize.h"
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
  Stopwatch total;
  if (a.output.empty()) throw_invalid_input("globe param: -o PREFIX is required");
  ReadReport rep;
  const Mesh input = read_mesh(a.input, {}, &rep);
  // Holes (paper §5) are closed by faces flagged as holes; the added vertices come after the
  // validated input's, so outputs for the input's vertices are a prefix of the results.
  const PreparedInput pin = prepare_input(input, a.pipeline.prepare);
  const Mesh& mesh = pin.mesh;

  SphereParamOptions o;
  o.effort = a.effort;
  o.reproducible = a.reproducible;
  o.threads = a.threads;
  o.seed = a.seed;
  o.stretch.hole_face_weight = a.pipeline.hole_weight;
  if (a.method == "paper")
    o.method = VertexOptimizer::PaperLineSearch;
  else if (a.method != "newton")
    throw_invalid_input("globe param: --method must be 'newton' or 'paper', not '" + a.method +
                        "'");
  if (a.integration == "paper")
    o.stretch.integration = StretchIntegration::PaperPieces;
  else if (a.integration != "exact")
    throw_invalid_input("globe param: --integration must be 'exact' or 'paper', not '" +
                        a.integration + "'");
  const SphereParamResult r =
      parametrize_sphere(mesh, o, make_param_progress(a.common.quiet, mesh.n_vertices()));

  const std::vector<std::string> outputs =
      write_parametrization_files(a.output, input, pin, r.sphere_points);
  if (a.common.json) {
    nlohmann::json j;
    j["file"] = a.input;
    j["vertices"] = mesh.n_vertices();
    j["faces"] = mesh.n_faces();
    j["effort"] = a.effort;
    j["reproducible"] = a.reproducible;
    j["method"] = a.method;
    j["integration"] = a.integration;
    j["seed"] = a.seed;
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
    j["seconds_total"] = total.seconds();
    j["threads"] = r.threads;
    j["outputs"] = outputs;
    j.update(pin.hole_report());
    j["notes"] = pin.notes;
    print_json(j);
  } else {
    std::printf("%s: %d vertices, %d faces\n", a.input.c_str(), mesh.n_vertices(), mesh.n_faces());
    std::printf("  stretch efficiency %.4f (rms stretch %.4f, worst L-inf %.3f)\n",
                r.stretch_efficiency, r.rms_stretch, r.linf_stretch);
    std::printf("  embedding: %d flipped triangles, min spherical area %.3g, area/4pi %.9f\n",
                r.flipped_triangles, r.min_spherical_area, r.spherical_area / kFourPi);
    std::printf("  seconds: pm %.2f, param %.2f, total %.2f (%d thread%s)\n", r.seconds_pm,
                r.seconds_param, total.seconds(), r.threads, r.threads == 1 ? "" : "s");
    std::printf("  wrote %s, %s\n", outputs[0].c_str(), outputs[1].c_str());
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
  add_pipeline_flags(sub, args->pipeline);
  add_common_flags(sub, args->common);
  sub->callback([args] { run_param(*args); });
}

}  // namespace globe::cli
