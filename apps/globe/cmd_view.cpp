// `globe view DIR -o view.html [--input PREFIX.ply] [--no-lod]`: one self-contained HTML page of
// a remesh (render/view.h): input, sphere and remesh in orbit views, the geometry image, LOD.
#include <cstdio>
#include <memory>

#include "cli_common.h"
#include "globe/render/view.h"

namespace globe::cli {

namespace {

struct ViewArgs {
  std::string dir;
  std::string output;
  std::string input;
  bool no_lod = false;
  CommonFlags common;
};

void run_view(const ViewArgs& a) {
  ViewOptions o;
  o.input = a.input;
  o.lod = !a.no_lod;
  const ViewResult r = write_view_html(a.dir, a.output, o);
  if (a.common.json) {
    print_json({{"dir", a.dir},
                {"output", a.output},
                {"bytes", r.bytes},
                {"lod_levels", r.lod_levels},
                {"has_input", r.has_input},
                {"notes", r.notes},
                {"seconds", r.seconds}});
    return;
  }
  if (a.common.quiet) return;
  for (const std::string& n : r.notes) std::fprintf(stderr, "globe view: note: %s\n", n.c_str());
  std::printf("%s -> %s (%.1f MB, %d LOD levels, %.2f s); open it in a browser\n", a.dir.c_str(),
              a.output.c_str(), r.bytes / 1e6, r.lod_levels, r.seconds);
}

}  // namespace

void register_view_command(CLI::App& app) {
  auto args = std::make_shared<ViewArgs>();
  auto* sub = app.add_subcommand(
      "view",
      "Write one self-contained HTML page (three.js inside, no network) showing a remesh: "
      "input, sphere, remesh, geometry image, LOD slider, report");
  sub->add_option("dir", args->dir, "Output directory of `globe remesh`")->required();
  sub->add_option("-o,--output", args->output, "The page to write (e.g. view.html)")->required();
  sub->add_option("--input", args->input,
                  "Input with its parametrization (PLY with sx sy sz; default DIR/input.ply)");
  sub->add_flag("--no-lod", args->no_lod, "Do not embed the levels of detail");
  add_common_flags(sub, args->common);
  sub->callback([args] { run_view(*args); });
}

}  // namespace globe::cli
