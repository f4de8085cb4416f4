#include "globe/remesh/lod.h"

#include <string>

#include "globe/core/atomic_file.h"
#include "globe/core/error.h"
#include "globe/gim/folder.h"

namespace globe {

std::vector<LodLevel> geometry_image_lod(const DomainGrid& grid, std::span<const Vec3> positions,
                                         std::span<const std::uint8_t> valid,
                                         std::span<const Vec3> normals,
                                         const BuildRemeshOptions& options) {
  const int n = grid.n;
  if (n < 1 || (n & (n - 1)) != 0)
    throw_invalid_input("lod: n = " + std::to_string(n) +
                        " is not a power of two; remesh with n = 2^k (e.g. 128) to get levels");
  const auto ns = static_cast<std::size_t>(grid.n_samples());
  if (positions.size() != ns || (!valid.empty() && valid.size() != ns) ||
      (!normals.empty() && normals.size() != ns))
    throw_invalid_input("lod: " + std::to_string(positions.size()) + " samples for a grid of " +
                        std::to_string(ns));
  std::vector<LodLevel> levels;
  for (int m = n; m >= 1; m /= 2) {
    LodLevel level;
    level.n = m;
    level.grid = make_domain_grid(grid.type, m);
    const int stride = n / m;
    const Index nm = level.grid.n_samples();
    level.samples.positions.resize(nm);
    if (!valid.empty()) level.samples.valid.resize(nm);
    if (!normals.empty()) level.samples.normals.resize(nm);
    for (int c = 0; c < level.grid.charts; ++c)
      for (int j = 0; j < level.grid.height; ++j)
        for (int i = 0; i < level.grid.width; ++i) {
          const Index s = level.grid.index(c, i, j);
          const Index fine = grid.index(c, stride * i, stride * j);
          level.samples.positions[s] = positions[fine];
          if (!valid.empty()) level.samples.valid[s] = valid[fine];
          if (!normals.empty()) level.samples.normals[s] = normals[fine];
        }
    BuildRemeshOptions bo{.split = options.split};
    std::vector<Vec3> centers;
    std::vector<std::uint8_t> center_valid;
    if (stride == 1) {
      bo.cell_centers = options.cell_centers;
      bo.cell_center_valid = options.cell_center_valid;
      bo.cell_diagonal_02 = options.cell_diagonal_02;
    } else if (options.split == CellSplit::CenterSample) {
      // The centre of a level-m cell (i, j) is the fine sample (stride·i + stride/2, …): the
      // unfolding is linear inside each domain face, and only cells inside a face use it.
      const std::vector<GridCell> cells = grid_cells(level.grid);
      centers.assign(cells.size(), Vec3::Zero());
      center_valid.assign(cells.size(), 0);
      const bool wraps = grid_columns_wrap(grid);
      for (std::size_t k = 0; k < cells.size(); ++k) {
        const GridCell& cell = cells[k];
        if (!cell.inside_face) continue;
        int fi = stride * cell.i + stride / 2;
        if (wraps) fi %= grid.width;
        const Index fine = grid.index(cell.chart, fi, stride * cell.j + stride / 2);
        centers[k] = positions[fine];
        center_valid[k] = valid.empty() ? 1 : valid[fine];
      }
      bo.cell_centers = centers;
      bo.cell_center_valid = center_valid;
    }
    level.remesh = build_remesh(level.grid, level.samples, bo);
    levels.push_back(std::move(level));
  }
  return levels;
}

nlohmann::json LodFolderResult::report() const {
  nlohmann::json out;
  out["input"] = input;
  out["domain"] = domain_name(domain);
  out["split"] = cell_split_name(split);
  out["levels"] = nlohmann::json::array();
  for (std::size_t k = 0; k < levels.size(); ++k) {
    const LodLevel& l = levels[k];
    out["levels"].push_back(
        {{"n", l.n},
         {"grid", {{"width", l.grid.width}, {"height", l.grid.height}, {"charts", l.grid.charts}}},
         {"vertices", l.remesh.mesh.n_vertices()},
         {"faces", l.remesh.mesh.n_faces()},
         {"dir", k < level_dirs.size() ? level_dirs[k] : std::string()},
         {"mesh", k < level_meshes.size() ? level_meshes[k] : std::string()}});
  }
  return out;
}

LodFolderResult lod_geometry_image_folder(const std::filesystem::path& input,
                                          const std::filesystem::path& output,
                                          const Progress& progress) {
  return lod_geometry_image_folder(input, output, LodFolderOptions{}, progress);
}

LodFolderResult lod_geometry_image_folder(const std::filesystem::path& input,
                                          const std::filesystem::path& output,
                                          const LodFolderOptions& options,
                                          const Progress& progress) {
  const GeometryImageFolder folder = read_geometry_image_folder(input);
  LodFolderResult r;
  r.input = input.string();
  r.output = output.string();
  r.domain = folder.domain;
  // The remesh's cell split (older reports have none: the domain's). With the centre rule,
  // level n takes its diagonals from diagonals.npy, the coarser levels from the image.
  BuildRemeshOptions bo;
  if (folder.report.contains("split"))
    bo.split = parse_cell_split(folder.report["split"].get<std::string>());
  if (bo.split == CellSplit::CenterSample) bo.cell_diagonal_02 = folder.cell_diagonal_02;
  r.split = bo.split;
  // Levels first: a non-power-of-two n fails here, before any progress or file.
  r.levels = geometry_image_lod(folder.grid, folder.positions, folder.valid, folder.normals, bo);
  report_progress(progress, "lod", 0.0);
  for (std::size_t k = 0; k < r.levels.size(); ++k) {
    const LodLevel& l = r.levels[k];
    std::filesystem::path ld = output / "n";  // (+= avoids GCC 12's false -Wrestrict on "n" + s)
    ld += std::to_string(l.n);
    write_geometry_image_files(ld, l.grid, l.samples, l.remesh.mesh, options.mesh_format);
    r.level_dirs.push_back(ld.string());
    const MeshFormat f =
        options.mesh_format == MeshFormat::Auto ? MeshFormat::Obj : options.mesh_format;
    r.level_meshes.push_back((ld / ("remesh" + mesh_format_extension(f))).string());
    report_progress(progress, "lod", static_cast<double>(k + 1) / r.levels.size());
  }
  write_string_atomically(output / "lod.json", r.report().dump(2) + "\n");
  return r;
}

}  // namespace globe
