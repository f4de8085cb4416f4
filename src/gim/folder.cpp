#include "globe/gim/folder.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <exception>
#include <fstream>
#include <functional>
#include <string>

#include "globe/core/atomic_file.h"
#include "globe/core/error.h"
#include "globe/gim/image_io.h"
#include "globe/mesh/io.h"

namespace globe {

namespace {

// Charts side by side: pixel (row j, column c·W + i) is sample (c, i, j).
FloatImage chart_strip(const DomainGrid& grid, int channels,
                       const std::function<void(Index s, float* px)>& fill) {
  FloatImage img;
  img.width = grid.width * grid.charts;
  img.height = grid.height;
  img.channels = channels;
  img.data.assign(static_cast<std::size_t>(img.width) * img.height * channels, 0.0f);
  for (int c = 0; c < grid.charts; ++c)
    for (int j = 0; j < grid.height; ++j)
      for (int i = 0; i < grid.width; ++i)
        fill(grid.index(c, i, j),
             &img.data[(static_cast<std::size_t>(j) * img.width + c * grid.width + i) * channels]);
  return img;
}

// The inverse of chart_strip for an RGBA image read back: calls take(s, px) for every sample.
void unstrip(const FloatImage& img, const DomainGrid& g, const std::filesystem::path& file,
             const std::function<void(Index s, const float* px)>& take) {
  if (img.width != g.width * g.charts || img.height != g.height)
    throw_invalid_input(file.string() + ": image is " + std::to_string(img.width) + "x" +
                        std::to_string(img.height) + " but the report's domain and n need " +
                        std::to_string(g.width * g.charts) + "x" + std::to_string(g.height));
  for (int c = 0; c < g.charts; ++c)
    for (int j = 0; j < g.height; ++j)
      for (int i = 0; i < g.width; ++i)
        take(g.index(c, i, j),
             &img.data[(static_cast<std::size_t>(j) * img.width + c * g.width + i) * 4]);
}

void check_size(std::size_t size, std::size_t expected, const char* what) {
  if (size != 0 && size != expected)
    throw_invalid_input(std::string("write_geometry_image_folder: ") + what + " has " +
                        std::to_string(size) + " entries but the grid needs " +
                        std::to_string(expected));
}

}  // namespace

Index GeometryImageFolder::invalid_samples() const {
  return static_cast<Index>(std::count(valid.begin(), valid.end(), std::uint8_t{0}));
}

GeometryImageChannels GeometryImageFolder::channels() const {
  return {.positions = positions,
          .valid = valid,
          .normals = normals,
          .colors = colors,
          .texcoords = texcoords,
          .cell_diagonal_02 = cell_diagonal_02};
}

GeometryImageFolder read_geometry_image_folder(const std::filesystem::path& dir) {
  const std::filesystem::path report_file = dir / "report.json";
  std::ifstream in(report_file);
  if (!in)
    throw_io_error(report_file.string() +
                   ": not found; DIR must be the output directory of `globe remesh`");
  GeometryImageFolder f;
  try {
    in >> f.report;
  } catch (const std::exception& e) {
    throw_io_error(report_file.string() + ": not valid JSON (" + e.what() + ")");
  }
  if (!f.report.is_object() || !f.report.contains("domain") || !f.report.contains("n") ||
      !f.report["domain"].is_string() || !f.report["n"].is_number_integer())
    throw_io_error(report_file.string() + ": has no 'domain' or 'n'");
  f.domain = parse_domain_type(f.report["domain"].get<std::string>());
  f.n = f.report["n"].get<int>();
  f.grid = make_domain_grid(f.domain, f.n);
  const auto ns = static_cast<std::size_t>(f.grid.n_samples());

  f.positions.resize(ns);
  f.valid.resize(ns);
  unstrip(read_exr(dir / "geometry.exr"), f.grid, dir / "geometry.exr",
          [&](Index s, const float* px) {
            f.positions[s] = Vec3(px[0], px[1], px[2]);
            f.valid[s] = px[3] > 0.5f ? 1 : 0;
          });
  if (std::filesystem::exists(dir / "normals.exr")) {
    f.normals.resize(ns);
    unstrip(read_exr(dir / "normals.exr"), f.grid, dir / "normals.exr",
            [&](Index s, const float* px) { f.normals[s] = Vec3(px[0], px[1], px[2]); });
  }
  if (std::filesystem::exists(dir / "colors.exr")) {
    f.colors.resize(ns);
    unstrip(read_exr(dir / "colors.exr"), f.grid, dir / "colors.exr",
            [&](Index s, const float* px) { f.colors[s] = Vec3f(px[0], px[1], px[2]); });
  }
  if (std::filesystem::exists(dir / "texcoords.exr")) {
    f.texcoords.resize(ns);
    unstrip(read_exr(dir / "texcoords.exr"), f.grid, dir / "texcoords.exr",
            [&](Index s, const float* px) { f.texcoords[s] = Vec2(px[0], px[1]); });
  }
  if (std::filesystem::exists(dir / "diagonals.npy")) {
    std::vector<std::int64_t> shape;
    const std::vector<float> d = read_npy(dir / "diagonals.npy", shape);
    const std::size_t n_cells = grid_cells(f.grid).size();
    if (d.size() != n_cells)
      throw_invalid_input((dir / "diagonals.npy").string() + ": " + std::to_string(d.size()) +
                          " cells, but the report's domain and n have " + std::to_string(n_cells));
    f.cell_diagonal_02.reserve(d.size());
    for (float v : d) f.cell_diagonal_02.push_back(v > 0.5f ? 1 : 0);
  }
  return f;
}

void write_geometry_image_folder(const std::filesystem::path& dir, const DomainGrid& grid,
                                 const GeometryImageChannels& ch, const Mesh* remesh,
                                 MeshFormat remesh_format) {
  const auto ns = static_cast<std::size_t>(grid.n_samples());
  if (ch.positions.size() != ns)
    throw_invalid_input("write_geometry_image_folder: sample count does not match the grid");
  check_size(ch.valid.size(), ns, "valid");
  check_size(ch.normals.size(), ns, "normals");
  check_size(ch.colors.size(), ns, "colors");
  check_size(ch.texcoords.size(), ns, "texcoords");
  const int cells_x = grid_cells_per_row(grid);
  const std::size_t n_cells = static_cast<std::size_t>(grid.charts) * (grid.height - 1) * cells_x;
  check_size(ch.cell_diagonal_02.size(), n_cells, "cell_diagonal_02");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (!std::filesystem::is_directory(dir))
    throw_io_error(dir.string() + ": cannot create the output directory");
  const bool masked =
      std::any_of(ch.valid.begin(), ch.valid.end(), [](std::uint8_t v) { return !v; });
  auto ok = [&](Index s) { return ch.valid.empty() || ch.valid[s] != 0; };

  // The files are independent: write them concurrently. Errors are collected per file and the
  // first in this fixed order is rethrown, so the message does not depend on the scheduling.
  std::vector<std::function<void()>> jobs;
  jobs.emplace_back([&] {
    write_exr(dir / "geometry.exr", chart_strip(grid, masked ? 4 : 3, [&](Index s, float* px) {
                for (int k = 0; k < 3; ++k) px[k] = static_cast<float>(ch.positions[s][k]);
                if (masked) px[3] = ok(s) ? 1.0f : 0.0f;
              }));
  });
  if (!ch.normals.empty())
    jobs.emplace_back([&] {
      write_exr(dir / "normals.exr", chart_strip(grid, 3, [&](Index s, float* px) {
                  for (int k = 0; k < 3; ++k) px[k] = static_cast<float>(ch.normals[s][k]);
                }));
    });
  if (!ch.colors.empty())
    jobs.emplace_back([&] {
      write_exr(dir / "colors.exr", chart_strip(grid, 3, [&](Index s, float* px) {
                  for (int k = 0; k < 3; ++k) px[k] = ch.colors[s][k];
                }));
    });
  if (!ch.texcoords.empty())
    jobs.emplace_back([&] {
      write_exr(dir / "texcoords.exr", chart_strip(grid, 3, [&](Index s, float* px) {
                  for (int k = 0; k < 2; ++k) px[k] = static_cast<float>(ch.texcoords[s][k]);
                }));
    });
  jobs.emplace_back([&] {
    std::vector<float> flat(ns * 3);
    for (std::size_t s = 0; s < ns; ++s)
      for (int k = 0; k < 3; ++k) flat[3 * s + k] = static_cast<float>(ch.positions[s][k]);
    std::vector<std::int64_t> shape{grid.height, grid.width, 3};
    if (grid.charts > 1) shape.insert(shape.begin(), grid.charts);
    write_npy(dir / "geometry.npy", flat, shape);
  });
  if (masked)
    jobs.emplace_back([&] {
      std::vector<std::uint8_t> mask(ns);
      const FloatImage strip = chart_strip(grid, 1, [&](Index s, float* px) { px[0] = ok(s); });
      for (std::size_t k = 0; k < ns; ++k) mask[k] = strip.data[k] > 0.5f ? 255 : 0;
      write_png(dir / "mask.png", mask, strip.width, strip.height, 1);
    });
  jobs.emplace_back([&] {
    const std::vector<std::uint8_t> rgb =
        shade_geometry_image(ch.positions, ch.valid, grid.width, grid.height, grid.charts);
    write_png(dir / "preview.png", rgb, grid.width * grid.charts, grid.height, 3);
  });
  if (!ch.cell_diagonal_02.empty())
    jobs.emplace_back([&] {
      const std::vector<float> flat(ch.cell_diagonal_02.begin(), ch.cell_diagonal_02.end());
      std::vector<std::int64_t> shape{grid.height - 1, cells_x};
      if (grid.charts > 1) shape.insert(shape.begin(), grid.charts);
      write_npy(dir / "diagonals.npy", flat, shape);
    });
  if (remesh) {
    jobs.emplace_back([&] { write_mesh(*remesh, dir / "remesh.ply", {.binary = true}); });
    const MeshFormat other = remesh_format == MeshFormat::Auto ? MeshFormat::Obj : remesh_format;
    if (other != MeshFormat::Ply) {
      const std::filesystem::path path = dir / ("remesh" + mesh_format_extension(other));
      jobs.emplace_back([&remesh, path] { write_mesh(*remesh, path); });
    }
  }
  std::vector<std::exception_ptr> errors(jobs.size());
  tbb::parallel_for(std::size_t{0}, jobs.size(), [&](std::size_t k) {
    try {
      jobs[k]();
    } catch (...) {
      errors[k] = std::current_exception();
    }
  });
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

void write_geometry_image_report(const std::filesystem::path& dir, const nlohmann::json& report) {
  write_string_atomically(dir / "report.json", report.dump(2) + "\n");
}

}  // namespace globe
