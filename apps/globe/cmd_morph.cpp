// `globe morph A B [C …] --domain D -n N --frames K -o DIR [--rotation qw,qx,qy,qz]… [--no-align]
// [--features A.txt B.txt …] [--strip P] [--strip-view V] [--up AXIS] [--effort E] [--threads T]
// [--json] [--quiet]`: morphable geometry images (paper §6; morph/morph.h). A, B … are meshes or
// geometry-image folders of `globe remesh`. Writes DIR/frame_000.ply …, DIR/morph.glb,
// DIR/strip.png and DIR/report.json. Flags map one-to-one onto MorphOptions; all the work is
// morph_files.
#include <cstdio>
#include <memory>

#include "cli_common.h"
#include "globe/core/error.h"
#include "globe/morph/morph.h"
#include "globe/render/render.h"

namespace globe::cli {

namespace {

Vec3 parse_axis(const std::string& text) {
  const std::string axes = "xyz";
  const bool negative = !text.empty() && text[0] == '-';
  const std::string name = text.substr(!text.empty() && (text[0] == '-' || text[0] == '+'));
  if (name.size() != 1 || axes.find(name[0]) == std::string::npos)
    throw_invalid_input("globe morph: --up '" + text + "': use x, y, z, -x, -y or -z");
  Vec3 v = Vec3::Zero();
  v[static_cast<int>(axes.find(name[0]))] = negative ? -1.0 : 1.0;
  return v;
}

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
  int strip = MorphStripOptions{}.panels;
  int strip_size = MorphStripOptions{}.panel_size;
  std::string strip_view;
  std::string up = "y";
  bool keep_pose = false;
  bool grid_given = false;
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
  for (const auto& f : a.features) {
    o.features.push_back(read_feature_file(f));
    o.feature_names.push_back(f);
  }
  o.normalize = !a.keep_pose;
  o.inputs_set_grid = !a.grid_given;
  o.strip.panels = a.strip;
  o.strip.panel_size = a.strip_size;
  if (!a.strip_view.empty()) {
    View v;
    try {
      v = parse_view(a.strip_view);
    } catch (const Error& e) {  // the render stage names its own flag, --view
      std::string text = e.what();
      if (text.rfind("--view", 0) == 0) text = "--strip-view" + text.substr(6);
      throw_invalid_input("globe morph: " + text);
    }
    o.strip.view.azimuth_degrees = v.azimuth_degrees;
    o.strip.view.elevation_degrees = v.elevation_degrees;
  }
  o.strip.view.up = parse_axis(a.up);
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
  for (const auto& note : r.notes) std::printf("  note: %s\n", note.c_str());
  for (const auto& m : r.models) {
    if (m.input == "geometry image") {
      std::printf("  %s: geometry image, placed at scale %.4g\n", m.name.c_str(), m.scale);
      continue;
    }
    std::printf(
        "  %s: efficiency %.4f (free %.4f), rotation %.6f,%.6f,%.6f,%.6f, residual %.6g "
        "(identity %.6g), placed at scale %.4g turned %.6f,%.6f,%.6f,%.6f",
        m.name.c_str(), m.stretch_efficiency, m.stretch_efficiency_free, m.rotation.w(),
        m.rotation.x(), m.rotation.y(), m.rotation.z(), m.residual, m.residual_identity, m.scale,
        m.surface_rotation.w(), m.surface_rotation.x(), m.surface_rotation.y(),
        m.surface_rotation.z());
    if (!r.feature_targets.empty()) std::printf(", feature error %.2g", m.feature_max_error);
    std::printf("\n");
  }
}

}  // namespace

void register_morph_command(CLI::App& app) {
  auto args = std::make_shared<MorphArgs>();
  auto* sub = app.add_subcommand(
      "morph", "Morph between models through geometry images of one domain and n (paper §6)");
  sub->add_option("models", args->inputs,
                  "Two or more closed genus-0 meshes, or geometry-image folders of `globe remesh` "
                  "over one domain and n (used as sampled)")
      ->required();
  sub->add_option("-o,--output", args->output,
                  "Output folder: frame_NNN.ply, morph.glb (glTF morph targets), strip.png, "
                  "report.json")
      ->required();
  auto* domain = sub->add_option("--domain", args->domain,
                                 "tetra, octa (default), cube or flat-octa (folders: theirs)");
  auto* n = sub->add_option("-n", args->n,
                            "Tessellation: n + 1 samples per domain edge (default 64; folders: "
                            "theirs)");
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
  sub->add_option("--strip", args->strip,
                  "Frames drawn side by side in strip.png (default 6; 0 = no strip)");
  sub->add_option("--strip-size", args->strip_size, "Pixels per strip panel (default 320)");
  sub->add_option("--strip-view", args->strip_view,
                  "Camera of the strip: front, back, left, right, top, bottom or AZIMUTH,ELEVATION "
                  "(default 90,10: the side of a model standing along --up)");
  sub->add_option("--up", args->up,
                  "Axis the models stand along in the strip: x, y (default), z, "
                  "-x, -y, -z");
  sub->add_flag("--keep-pose", args->keep_pose,
                "Keep every model's own position, size and orientation (default: placed at the "
                "first model's, turned by the alignment)");
  add_common_flags(sub, args->common);
  sub->callback([args, domain, n] {
    args->grid_given = domain->count() > 0 || n->count() > 0;
    run_morph(*args);
  });
}

}  // namespace globe::cli
