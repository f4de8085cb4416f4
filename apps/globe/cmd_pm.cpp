// `globe pm MESH -o out.pm [--json]`: builds the progressive mesh of a closed genus-0 mesh down to
// a tetrahedron (paper §3.5, pm/progressive_mesh.h) and writes it as a .pm file (pm/pm_file.h).
// `globe pm --expand in.pm [--vertices K] -o mesh.obj [--format F]`: writes the mesh refined to K
// vertices (default all: the input again, in its vertex and face order).
#include <cstdio>
#include <filesystem>

#include "cli_common.h"
#include "globe/core/error.h"
#include "globe/core/timer.h"
#include "globe/mesh/io.h"
#include "globe/mesh/validate.h"
#include "globe/pm/pm_file.h"
#include "globe/pm/progressive_mesh.h"

namespace globe::cli {

namespace {

struct PmArgs {
  std::string input;
  std::string expand;
  std::string output;
  std::string format;
  Index vertices = -1;
  ProgressiveMeshOptions options;
  PipelineInputOptions input_options;
  CommonFlags common;
};

void run_build(const PmArgs& args) {
  Stopwatch read_timer;
  std::vector<std::string> notes;
  // The pipeline entry rejects what cannot be parametrized with one line (mesh/validate.h).
  const Mesh mesh = load_pipeline_input(args.input, args.input_options, &notes);
  const double seconds_read = read_timer.seconds();
  if (!args.common.quiet)
    for (const std::string& note : notes)
      std::fprintf(stderr, "%s: note: %s\n", mesh.name.c_str(), note.c_str());
  const ProgressiveMeshResult result =
      build_progressive_mesh(mesh, args.options, make_progress_printer(args.common.quiet));
  Stopwatch write_timer;
  write_progressive_mesh(result.pm, args.output);
  const double seconds_write = write_timer.seconds();
  if (args.common.json) {
    nlohmann::json j;
    j["input"] = args.input;
    j["output"] = args.output;
    j["vertices"] = mesh.n_vertices();
    j["faces"] = mesh.n_faces();
    j["base_vertices"] = result.pm.n_base_vertices();
    j["base_faces"] = result.pm.base.n_faces();
    j["vsplits"] = result.pm.n_vsplits();
    j["collapses"] = result.n_collapses;
    j["rejected_collapses"] = result.n_rejected_collapses;
    j["relaxed_collapses"] = result.n_relaxed_collapses;
    j["topology_collapses"] = result.n_topology_collapses;
    j["seconds"] = result.seconds;
    j["seconds_read"] = seconds_read;
    j["seconds_write"] = seconds_write;
    j["notes"] = notes;
    print_json(j);
  } else {
    std::printf("%s: %d vertices, %d faces -> base %d vertices, %d faces; %d vsplits in %.2f s\n",
                mesh.name.c_str(), mesh.n_vertices(), mesh.n_faces(), result.pm.n_base_vertices(),
                result.pm.base.n_faces(), result.pm.n_vsplits(), result.seconds);
    std::printf("wrote %s\n", args.output.c_str());
  }
}

void run_expand(const PmArgs& args) {
  // A wrong format or a name that contradicts it fails before any work.
  const MeshFormat format = output_mesh_format(args.output, mesh_format_flag(args.format));
  Stopwatch read_timer;
  const ProgressiveMesh pm = read_progressive_mesh(args.expand);
  const double seconds_read = read_timer.seconds();
  if (args.vertices >= 0 &&
      (args.vertices < pm.n_base_vertices() || args.vertices > pm.n_vertices()))
    throw_invalid_input("--vertices " + std::to_string(args.vertices) + " is outside [" +
                        std::to_string(pm.n_base_vertices()) + ", " +
                        std::to_string(pm.n_vertices()) + "] for " + args.expand);
  Stopwatch timer;
  const Mesh mesh = expand_progressive_mesh(pm, args.vertices);
  const double seconds = timer.seconds();
  write_mesh(mesh, args.output, {.format = format});
  if (args.common.json) {
    nlohmann::json j;
    j["input"] = args.expand;
    j["output"] = args.output;
    j["format"] = mesh_format_name(format);
    j["vertices"] = mesh.n_vertices();
    j["faces"] = mesh.n_faces();
    j["full"] = mesh.n_vertices() == pm.n_vertices();
    j["seconds"] = seconds;
    j["seconds_read"] = seconds_read;
    print_json(j);
  } else {
    std::printf("%s: %d of %d vertices, %d faces\nwrote %s\n", args.expand.c_str(),
                mesh.n_vertices(), pm.n_vertices(), mesh.n_faces(), args.output.c_str());
  }
}

}  // namespace

void register_pm_command(CLI::App& app) {
  auto args = std::make_shared<PmArgs>();
  auto* sub = app.add_subcommand(
      "pm", "Build a progressive mesh down to a tetrahedron (paper §3.5), or expand a .pm file");
  sub->add_option("mesh", args->input, "Closed genus-0 input mesh (OBJ, OFF, PLY, STL)");
  sub->add_option("--expand", args->expand, "Expand this .pm file instead of building one");
  sub->add_option("-o,--output", args->output, ".pm file to write, or the mesh with --expand")
      ->required();
  add_mesh_format_flag(sub, args->format,
                       "With --expand: format of the mesh (default: from the -o extension)");
  sub->add_option("--vertices", args->vertices,
                  "With --expand: refine to this many vertices (default: all)");
  sub->add_option("--shape-weight", args->options.shape_weight,
                  "Weight of the aspect-ratio penalty against the quadric error")
      ->capture_default_str();
  sub->add_option("--max-normal-change", args->options.max_normal_change_deg,
                  "Strict pass: refuse collapses that turn a face normal more (degrees)")
      ->capture_default_str();
  sub->add_option("--min-quality", args->options.min_triangle_quality,
                  "Strict pass: refuse collapses that create triangles of lower aspect ratio")
      ->capture_default_str();
  sub->add_flag("--largest-component", args->input_options.largest_component,
                "Keep only the largest connected component instead of rejecting the mesh");
  sub->add_flag("--repair-degenerate", args->input_options.repair_degenerate,
                "Repair degenerate faces instead of rejecting the mesh (docs/mesh.md)");
  add_common_flags(sub, args->common);
  sub->callback([args] {
    if (args->input.empty() == args->expand.empty())
      throw_invalid_input("globe pm: give either a MESH to build from or --expand FILE.pm");
    if (!args->expand.empty()) {
      run_expand(*args);
    } else {
      if (args->vertices >= 0) throw_invalid_input("globe pm: --vertices needs --expand");
      if (!args->format.empty())
        throw_invalid_input("globe pm: --format needs --expand (a .pm file has one format)");
      run_build(*args);
    }
  });
}

}  // namespace globe::cli
