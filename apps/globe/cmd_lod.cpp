// `globe lod DIR -o LODDIR [--format F] [--json] [--quiet]`: level of detail from a geometry image
// (paper §6, remesh/lod.h lod_geometry_image_folder): reads the folder `globe remesh` wrote (n a
// power of two), subsamples by 2 down to n = 1 and writes LODDIR/n<m>/ (the geometry-image files
// and remesh.ply + remesh.obj, or remesh.<F>, of every level), LODDIR/lod.json and lod.png.
#include <cstdio>
#include <memory>

#include "cli_common.h"
#include "globe/remesh/lod.h"
#include "globe/render/figures.h"

namespace globe::cli {

namespace {

struct LodArgs {
  std::string input;
  std::string output;
  std::string format;
  CommonFlags common;
};

void run_lod(const LodArgs& a) {
  const LodFolderResult r =
      lod_geometry_image_folder(a.input, a.output, {.mesh_format = folder_format(a.format)},
                                make_progress_printer(a.common.quiet));
  write_picture(std::filesystem::path(a.output) / "lod.png", lod_strip(r.levels));  // the strip
  if (a.common.json) {
    print_json(r.report());
  } else {
    for (std::size_t k = 0; k < r.levels.size(); ++k)
      std::printf("n=%-5d %8d vertices %8d faces  -> %s\n", r.levels[k].n,
                  r.levels[k].remesh.mesh.n_vertices(), r.levels[k].remesh.mesh.n_faces(),
                  r.level_meshes[k].c_str());
  }
}

}  // namespace

void register_lod_command(CLI::App& app) {
  auto args = std::make_shared<LodArgs>();
  auto* sub = app.add_subcommand(
      "lod", "Level of detail: subsample a geometry image by 2 down to n=1 (paper section 6)");
  sub->add_option("dir", args->input, "Output directory of `globe remesh` (n a power of two)")
      ->required();
  sub->add_option("-o,--output", args->output, "Output directory for the levels")->required();
  add_mesh_format_flag(sub, args->format, kFolderFormatHelp);
  add_common_flags(sub, args->common);
  sub->callback([args] { run_lod(*args); });
}

}  // namespace globe::cli
