#include "globe/remesh/remesh.h"

#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "globe/core/error.h"
#include "globe/core/timer.h"
#include "globe/domain/metric_field.h"
#include "globe/gim/folder.h"
#include "globe/mesh/io.h"
#include "globe/sphere/stretch.h"

namespace globe {

SphereParamOptions remesh_param_options(const RemeshOptions& options, SphereParamOptions base) {
  if (!options.modulate_metric) return base;
  base.sphere_metric =
      DomainMetricField(DomainMap(options.domain, options.map), {.fill_normal = true});
  base.canonical_orientation = false;
  return base;
}

int default_n(DomainType domain) {
  switch (domain) {
    case DomainType::Tetrahedron:
      return 181;
    case DomainType::Cube:
      return 104;
    case DomainType::Octahedron:
    case DomainType::FlatOctahedron:
      break;
  }
  return 128;
}

int RemeshOptions::resolved_n() const {
  const int m = n == 0 ? default_n(domain) : n;
  if (m < 1 || m > kMaxN)
    throw_invalid_input("remesh: n must be in [1, " + std::to_string(kMaxN) + "] (got " +
                        std::to_string(m) + ")");
  return m;
}

RemeshDomain prepare_remesh_domain(const RemeshOptions& options) {
  const int n = options.resolved_n();
  Stopwatch watch;
  RemeshDomain d{.domain = options.domain,
                 .n = n,
                 .map = DomainMap(options.domain, options.map),
                 .grid = make_domain_grid(options.domain, n)};
  d.sphere_points = grid_sphere_points(d.grid, d.map);
  if (options.split == CellSplit::CenterSample) {
    // One more surface sample per cell inside a domain face: the centre of the cell on the
    // domain (the midpoint of its default diagonal's domain points), mapped like the grid.
    d.cells = grid_cells(d.grid);
    d.cell_center_points.assign(d.cells.size(), Vec3::UnitZ());
    tbb::parallel_for(std::size_t{0}, d.cells.size(), [&](std::size_t k) {
      const GridCell& c = d.cells[k];
      if (!c.inside_face) return;
      const Index a = c.corners[c.default_diagonal_02 ? 0 : 1],
                  b = c.corners[c.default_diagonal_02 ? 2 : 3];
      d.cell_center_points[k] = d.map.to_sphere(0.5 * (d.grid.points[a] + d.grid.points[b]));
    });
  }
  d.stretch_domain = stretch_domain_points(d.grid);
  const DomainTessellation tess = tessellate_domain(options.domain, n);
  d.stretch_efficiency_ds = stretch_efficiency_d2s(tess, map_tessellation(tess, d.map));
  d.seconds = watch.seconds();
  return d;
}

namespace {

// The original surface: the input without the faces that close its holes.
Mesh real_surface(const Mesh& mesh) {
  Mesh surface;
  surface.positions = mesh.positions;
  surface.name = mesh.name;
  surface.faces.reserve(mesh.faces.size());
  for (Index f = 0; f < mesh.n_faces(); ++f)
    if (!mesh.is_hole_face(f)) surface.faces.push_back(mesh.faces[f]);
  return surface;
}

}  // namespace

AccuracyReference accuracy_reference(const Mesh& mesh) {
  Mesh surface = real_surface(mesh);
  TriangleBvh tree = compare_tree(surface);
  return {std::move(surface), std::move(tree)};
}

CompareResult remesh_accuracy(const Mesh& mesh, const RemeshResult& result,
                              const CompareOptions& options, const Progress& progress) {
  if (mesh.hole_faces.empty()) return compare_meshes(mesh, result.remesh.mesh, options, progress);
  return compare_meshes(real_surface(mesh), result.remesh.mesh, options, progress);
}

CompareResult remesh_accuracy(const AccuracyReference& reference, const RemeshResult& result,
                              const CompareOptions& options, const Progress& progress) {
  return compare_meshes(reference.surface, reference.tree, result.remesh.mesh, options, progress);
}

RemeshResult remesh_geometry_image(const Mesh& mesh, std::span<const Vec3> sphere_points,
                                   const RemeshOptions& options, const Progress& progress,
                                   const RemeshPrepared& prepared) {
  const int n = options.resolved_n();
  if (sphere_points.size() != mesh.positions.size())
    throw_invalid_input("remesh: the parametrization has " + std::to_string(sphere_points.size()) +
                        " sphere points but '" + mesh.name + "' has " +
                        std::to_string(mesh.n_vertices()) +
                        " vertices; it must be the parametrization of this mesh");
  if (prepared.domain &&
      (prepared.domain->domain != options.domain || prepared.domain->n != n ||
       prepared.domain->map.kind() != options.map.kind ||
       (options.split == CellSplit::CenterSample && prepared.domain->cells.empty())))
    throw_invalid_input(
        "remesh: the prepared domain is not prepare_remesh_domain of these options (domain " +
        domain_name(prepared.domain->domain) + " n " + std::to_string(prepared.domain->n) +
        " map " + domain_map_kind_name(prepared.domain->map.kind()) + " vs " +
        domain_name(options.domain) + " n " + std::to_string(n) + " map " +
        domain_map_kind_name(options.map.kind) + ")");
  Stopwatch total, watch;
  RemeshResult r;
  report_progress(progress, "domain", 0.0);
  std::optional<RemeshDomain> own;
  const RemeshDomain& dom =
      prepared.domain ? *prepared.domain : own.emplace(prepare_remesh_domain(options));
  const DomainMap& map = dom.map;
  r.grid = dom.grid;
  r.sphere_points = dom.sphere_points;
  r.seconds_domain = dom.seconds;

  watch.reset();
  report_progress(progress, "locator", 0.0);
  const SphereLocator locator(sphere_points, mesh.faces,
                              {.resolution = options.sample.locator_resolution});
  r.seconds_locator = watch.seconds();
  if (options.optimize_orientation) {
    report_progress(progress, "orientation", 0.0);
    r.orientation = optimize_orientation(mesh, sphere_points, locator, map, options.orient);
    const Mat3 Rt = r.orientation.rotation.transpose();
    for (Vec3& q : r.sphere_points) q = Rt * q;
  }
  r.seconds_orient = r.orientation.seconds;
  r.samples = sample_surface(mesh, locator, r.sphere_points, options.sample, progress);
  r.samples.seconds_locator = r.seconds_locator;
  r.seconds_sampling = r.samples.seconds_sampling;

  // Hole faces shrink on the sphere (their energy is down-weighted) and may fall between samples;
  // the remesh would then bridge the hole with triangles far from the surface. A grid cell with
  // only valid corners whose hole faces (those with their spherical centroid in it) cover at
  // least one mean cell area gets its corners (and their duplicates) invalidated, so the hole
  // stays open in the remesh. A smaller hole cannot be represented at this resolution anyway, and
  // opening its cell loses four real samples (docs/robustness.md has the with-holes models'
  // numbers). Areas are summed in face order: deterministic.
  if (options.open_hole_cells && !mesh.hole_faces.empty()) {
    const DomainGrid& g = r.grid;
    const bool wraps = grid_columns_wrap(g);
    const int cells_x = grid_cells_per_row(g), cells_y = g.height - 1;
    std::vector<std::uint8_t> bad(static_cast<std::size_t>(g.n_unique()), 0);
    // Hole area per cell, keyed by the cell's first corner sample (unique per cell).
    std::vector<double> cell_hole_area(static_cast<std::size_t>(g.n_samples()), 0.0);
    const double n_cells =
        static_cast<double>(g.charts) * std::max(cells_x, 1) * std::max(cells_y, 1);
    const double min_area = kFourPi / n_cells;
    for (Index f = 0; f < mesh.n_faces(); ++f) {
      if (!mesh.is_hole_face(f)) continue;
      const Face& t = mesh.faces[f];
      const Vec3 c = sphere_points[t[0]] + sphere_points[t[1]] + sphere_points[t[2]];
      if (!(c.norm() > 0.0)) continue;
      const Vec3 s = r.orientation.rotation * c.normalized();  // into the domain map's frame
      const GridCoord gc = domain_to_grid(g, map.to_domain(s));
      const int i = std::clamp(static_cast<int>(std::floor(gc.x)), 0, std::max(cells_x - 1, 0));
      const int j = std::clamp(static_cast<int>(std::floor(gc.y)), 0, std::max(cells_y - 1, 0));
      Index corner[4];
      bool all_valid = true;
      for (int k = 0; k < 4; ++k) {
        const int ii = wraps ? (i + k % 2) % g.width : std::min(i + k % 2, g.width - 1);
        const int jj = std::min(j + k / 2, g.height - 1);
        corner[k] = g.index(gc.chart, ii, jj);
        all_valid = all_valid && r.samples.valid[corner[k]];
      }
      // A cell with an invalid corner already drops its triangles; only cells that would bridge
      // the hole (all corners on real faces) are opened, so the real surface keeps its samples.
      if (!all_valid) continue;
      double& area = cell_hole_area[corner[0]];
      const bool was_open = area >= min_area;
      area +=
          spherical_triangle_area(sphere_points[t[0]], sphere_points[t[1]], sphere_points[t[2]]);
      if (!was_open && area >= min_area)
        for (Index k : corner) bad[g.unique_id[k]] = 1;
    }
    for (Index k = 0; k < g.n_samples(); ++k)
      if (bad[g.unique_id[k]] && r.samples.valid[k]) {
        r.samples.valid[k] = 0;
        ++r.samples.invalid_samples;
        ++r.hole_cell_samples;
      }
  }

  watch.reset();
  BuildRemeshOptions bo{.split = options.split};
  if (options.split == CellSplit::CenterSample) {
    const std::vector<GridCell>& cells = dom.cells;
    const Mat3 Rt = r.orientation.rotation.transpose();
    std::vector<Vec3> queries(cells.size());
    for (std::size_t k = 0; k < cells.size(); ++k) queries[k] = Rt * dom.cell_center_points[k];
    SampleOptions so = options.sample;
    so.normals = so.colors = so.texcoords = false;
    SurfaceSamples centre = sample_surface(mesh, locator, queries, so);
    r.cell_centers = std::move(centre.positions);
    r.cell_center_valid = std::move(centre.valid);
    for (std::size_t k = 0; k < cells.size(); ++k)
      if (!cells[k].inside_face) r.cell_center_valid[k] = 0;
    bo.cell_centers = r.cell_centers;
    bo.cell_center_valid = r.cell_center_valid;
  }
  r.remesh = build_remesh(r.grid, r.samples, bo);
  r.split = options.split;
  r.remesh.mesh.name = mesh.name.empty() ? "remesh" : mesh.name + " remesh";
  r.seconds_remesh = watch.seconds();

  watch.reset();
  report_progress(progress, "metrics", 0.0);
  // The stretch measures and prepared.beside_metrics run on workers beside the accuracy
  // measurement (which reports progress, so it stays on this thread); the stretch writes fields
  // of r that neither of the others reads. Errors are rethrown in a fixed order.
  std::exception_ptr stretch_error, accuracy_error, beside_error;
  tbb::task_group side;
  side.run([&] {
    try {
      Stopwatch sw;
      r.stretch_dm =
          stretch_efficiency_dm(dom.stretch_domain, r.samples.positions, r.remesh.sample_faces);
      r.stretch_efficiency_ds = dom.stretch_efficiency_ds;
      if (options.stretch_sm) {
        // Hole faces get weight 0: the efficiency is the real surface's (shrunken hole faces
        // would dominate it even at the parametrization's 1e-6), the embedding check covers
        // every face.
        StretchOptions so;
        so.hole_face_weight = 0.0;
        const StretchResult st = measure_stretch(mesh, sphere_points, so);
        r.stretch_efficiency_sm = st.stretch_efficiency;
        r.flipped_triangles = st.flipped_triangles;
        r.spherical_area = st.spherical_area;
      }
      r.seconds_stretch = sw.seconds();
    } catch (...) {
      stretch_error = std::current_exception();
    }
  });
  if (prepared.beside_metrics)
    side.run([&] {
      try {
        prepared.beside_metrics(r);
      } catch (...) {
        beside_error = std::current_exception();
      }
    });
  try {
    if (options.metrics) {
      Stopwatch cw;
      r.accuracy = prepared.accuracy
                       ? remesh_accuracy(*prepared.accuracy, r, options.compare, progress)
                       : remesh_accuracy(mesh, r, options.compare, progress);
      r.seconds_compare = cw.seconds();
    }
  } catch (...) {
    accuracy_error = std::current_exception();
  }
  side.wait();
  for (const std::exception_ptr& e : {stretch_error, accuracy_error, beside_error})
    if (e) std::rethrow_exception(e);
  r.seconds_metrics = watch.seconds();
  r.seconds = total.seconds();
  return r;
}

void write_geometry_image_files(const std::filesystem::path& dir, const DomainGrid& grid,
                                const SurfaceSamples& samples, const Mesh& remesh,
                                MeshFormat mesh_format) {
  write_geometry_image_folder(dir, grid,
                              {.positions = samples.positions,
                               .valid = samples.valid,
                               .normals = samples.normals,
                               .colors = samples.colors,
                               .texcoords = samples.texcoords},
                              &remesh, mesh_format);
}

void write_remesh_files(const std::filesystem::path& dir, const RemeshResult& result,
                        MeshFormat mesh_format) {
  // The centre rule used samples that are not in the image: keep its choice per cell.
  const bool diagonals = result.split == CellSplit::CenterSample;
  write_geometry_image_folder(
      dir, result.grid,
      {.positions = result.samples.positions,
       .valid = result.samples.valid,
       .normals = result.samples.normals,
       .colors = result.samples.colors,
       .texcoords = result.samples.texcoords,
       .cell_diagonal_02 = diagonals ? std::span<const std::uint8_t>(result.remesh.cell_diagonal_02)
                                     : std::span<const std::uint8_t>()},
      &result.remesh.mesh, mesh_format);
}

}  // namespace globe
