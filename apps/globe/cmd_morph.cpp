// `globe morph A B [C …] --domain D -n N --frames K -o DIR [--rotation qw,qx,qy,qz]… [--no-align]
// [--features A.txt B.txt …] [--effort E] [--threads T] [--json] [--quiet]`: morphable geometry
// images (paper §6; morph/morph.h). Writes DIR/frame_000.ply …, DIR/morph.glb and
// DIR/report.json. Flags map one-to-one onto MorphOptions; all the work is morph_files.
#include <cstdio>
#include <memory>

#include "cli_common.h"
#include "globe/core/error.h"
#include "globe/morph/morph.h"

namespace globe::cli {

namespace {

struct MorphArgs {
  std::vector<std::string> inputs;
  std::string output;
  std::string domain = "octa";
  int n = 64;
  int frames = 30;
  int effort = 2;
  int threads = 0;
  std::vector<std::string> rotations;
  bool no_align = false;
  std::vector<std::string> features;
  CommonFlags common;
};

void run_morph(const MorphArgs& a) {
  MorphOptions o;
  o.domain = parse_domain_type(a.domain);
  o.n = a.n;
  o.frames = a.frames;
  o.param.effort = a.effort;
  o.param.threads = a.threads;
  if (a.no_align && !a.rotations.empty())
    throw_invalid_input("globe morph: --no-align and --rotation exclude each other");
  if (a.no_align) o.align = AlignMode::None;
  if (!a.rotations.empty()) {
    o.align = AlignMode::Given;
    for (const auto& r : a.rotations) o.rotations.push_back(parse_quaternion(r));
  }
  if (!a.features.empty() && a.features.size() != a.inputs.size())
    throw_invalid_input("globe morph: " + std::to_string(a.features.size()) +
                        " feature files for " + std::to_string(a.inputs.size()) +
                        " models; give one per model, in the same order");
  for (const auto& f : a.features) o.features.push_back(read_feature_file(f));
  const std::vector<std::filesystem::path> inputs(a.inputs.begin(), a.inputs.end());
  const MorphResult r = morph_files(inputs, a.output, o, make_progress_printer(a.common.quiet));
  if (!a.common.quiet) std::fputc('\n', stderr);
  if (a.common.json) {
    print_json(morph_report(r));
    return;
  }
  std::printf("morph: %d models over %s n=%d: %d vertices, %d faces -> %s\n", r.morph.n_models(),
              domain_name(r.domain).c_str(), r.n, r.morph.n_vertices(), r.morph.n_faces(),
              a.output.c_str());
  for (const auto& m : r.models) {
    std::printf("  %s: efficiency %.4f (free %.4f), rotation %.6f,%.6f,%.6f,%.6f, residual %.6g",
                m.name.c_str(), m.stretch_efficiency, m.stretch_efficiency_free, m.rotation.w(),
                m.rotation.x(), m.rotation.y(), m.rotation.z(), m.residual);
    if (!r.feature_targets.empty()) std::printf(", feature error %.2g", m.feature_max_error);
    std::printf("\n");
  }
}

}  // namespace

void register_morph_command(CLI::App& app) {
  auto args = std::make_shared<MorphArgs>();
  auto* sub = app.add_subcommand(
      "morph", "Morph between models through geometry images of one domain and n (paper §6)");
  sub->add_option("models", args->inputs, "Two or more closed genus-0 meshes")->required();
  sub->add_option("-o,--output", args->output,
                  "Output folder: frame_NNN.ply, morph.glb (glTF morph targets), report.json")
      ->required();
  sub->add_option("--domain", args->domain, "tetra, octa (default), cube or flat-octa");
  sub->add_option("-n", args->n, "Tessellation: n + 1 samples per domain edge (default 64)");
  sub->add_option("--frames", args->frames,
                  "Frames along model 1 -> 2 -> ... (default 30; 0 = none)");
  sub->add_option("--effort", args->effort, "Parametrization effort 0..5 (default 2)")
      ->check(CLI::Range(0, 5));
  sub->add_option("--threads", args->threads, "Worker threads (0 = all cores)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--rotation", args->rotations,
                  "Sphere rotation qw,qx,qy,qz of each model after the first (or one for all) "
                  "instead of the automatic alignment");
  sub->add_flag("--no-align", args->no_align, "Keep the sphere maps as parametrized");
  sub->add_option("--features", args->features,
                  "One feature file per model (lines \"v INDEX\" or \"f FACE b0 b1 b2\"), "
                  "corresponding line by line");
  add_common_flags(sub, args->common);
  sub->callback([args] { run_morph(*args); });
}

}  // namespace globe::cli
