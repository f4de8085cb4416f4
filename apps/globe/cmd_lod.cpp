// `globe lod DIR -o LODDIR [--json] [--quiet]`: level of detail from a geometry image (paper §6,
// remesh/lod.h). Reads DIR/report.json (domain, n — a power of two) and DIR/geometry.exr (and
// normals.exr when present; diagonals.npy for the centre split), subsamples by 2 down to n = 1 and
// writes LODDIR/n<m>/ (the geometry-image files and remesh.ply / remesh.obj of every level) plus
// LODDIR/lod.json.
#include <cstdio>
#include <fstream>
#include <memory>

#include "cli_common.h"
#include "globe/core/atomic_file.h"
#include "globe/core/error.h"
#include "globe/remesh/image_io.h"
#include "globe/remesh/lod.h"

namespace globe::cli {

namespace {

struct LodArgs {
  std::string input;
  std::string output;
  CommonFlags common;
};

// Undoes the side-by-side chart layout of write_geometry_image_files.
void unstrip(const FloatImage& img, const DomainGrid& g, std::vector<Vec3>& xyz,
             std::vector<std::uint8_t>* valid, const std::string& name) {
  if (img.width != g.width * g.charts || img.height != g.height)
    throw_invalid_input(name + ": image is " + std::to_string(img.width) + "x" +
                        std::to_string(img.height) + " but the report's domain and n need " +
                        std::to_string(g.width * g.charts) + "x" + std::to_string(g.height));
  xyz.resize(g.n_samples());
  if (valid) valid->resize(g.n_samples());
  for (int c = 0; c < g.charts; ++c)
    for (int j = 0; j < g.height; ++j)
      for (int i = 0; i < g.width; ++i) {
        const float* px =
            &img.data[(static_cast<std::size_t>(j) * img.width + c * g.width + i) * 4];
        const Index s = g.index(c, i, j);
        xyz[s] = Vec3(px[0], px[1], px[2]);
        if (valid) (*valid)[s] = px[3] > 0.5f ? 1 : 0;
      }
}

void run_lod(const LodArgs& a) {
  const std::filesystem::path dir(a.input);
  std::ifstream in(dir / "report.json");
  if (!in)
    throw_io_error((dir / "report.json").string() +
                   ": not found; DIR must be the output directory of `globe remesh`");
  nlohmann::json rep;
  try {
    in >> rep;
  } catch (const std::exception& e) {
    throw_io_error((dir / "report.json").string() + ": not valid JSON (" + e.what() + ")");
  }
  if (!rep.contains("domain") || !rep.contains("n"))
    throw_io_error((dir / "report.json").string() + ": has no 'domain' or 'n'");
  const DomainType type = parse_domain_type(rep["domain"].get<std::string>());
  const int n = rep["n"].get<int>();
  const DomainGrid grid = make_domain_grid(type, n);
  std::vector<Vec3> positions, normals;
  std::vector<std::uint8_t> valid;
  unstrip(read_exr(dir / "geometry.exr"), grid, positions, &valid, (dir / "geometry.exr").string());
  if (std::filesystem::exists(dir / "normals.exr"))
    unstrip(read_exr(dir / "normals.exr"), grid, normals, nullptr, (dir / "normals.exr").string());
  // The remesh's cell split (report.json "split"; older reports: the domain's). With the centre
  // rule, level n takes its diagonals from diagonals.npy, the coarser levels from the image.
  BuildRemeshOptions bo;
  if (rep.contains("split")) bo.split = parse_cell_split(rep["split"].get<std::string>());
  std::vector<std::uint8_t> diagonals;
  if (bo.split == CellSplit::CenterSample && std::filesystem::exists(dir / "diagonals.npy")) {
    std::vector<std::int64_t> shape;
    const std::vector<float> d = read_npy(dir / "diagonals.npy", shape);
    const std::size_t n_cells = grid_cells(grid).size();
    if (d.size() != n_cells)
      throw_invalid_input((dir / "diagonals.npy").string() + ": " + std::to_string(d.size()) +
                          " cells, but the report's domain and n have " + std::to_string(n_cells));
    for (float v : d) diagonals.push_back(v > 0.5f ? 1 : 0);
    bo.cell_diagonal_02 = diagonals;
  }
  // Levels first: a non-power-of-two n fails here, before any progress line is printed.
  const std::vector<LodLevel> levels = geometry_image_lod(grid, positions, valid, normals, bo);
  const Progress progress = make_progress_printer(a.common.quiet);
  report_progress(progress, "lod", 0.0);
  nlohmann::json out;
  out["input"] = a.input;
  out["domain"] = domain_name(type);
  out["split"] = cell_split_name(bo.split);
  out["levels"] = nlohmann::json::array();
  const std::filesystem::path od(a.output);
  for (std::size_t k = 0; k < levels.size(); ++k) {
    const LodLevel& l = levels[k];
    const std::filesystem::path ld = od / ("n" + std::to_string(l.n));
    write_geometry_image_files(ld, l.grid, l.samples, l.remesh.mesh);
    out["levels"].push_back(
        {{"n", l.n},
         {"grid", {{"width", l.grid.width}, {"height", l.grid.height}, {"charts", l.grid.charts}}},
         {"vertices", l.remesh.mesh.n_vertices()},
         {"faces", l.remesh.mesh.n_faces()},
         {"dir", ld.string()}});
    report_progress(progress, "lod", static_cast<double>(k + 1) / levels.size());
  }
  write_string_atomically(od / "lod.json", out.dump(2) + "\n");
  if (a.common.json) {
    print_json(out);
  } else {
    for (const LodLevel& l : levels)
      std::printf("n=%-5d %8d vertices %8d faces  -> %s/n%d/remesh.obj\n", l.n,
                  l.remesh.mesh.n_vertices(), l.remesh.mesh.n_faces(), a.output.c_str(), l.n);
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
  add_common_flags(sub, args->common);
  sub->callback([args] { run_lod(*args); });
}

}  // namespace globe::cli
