// The smooth-surface entry points: fit + tessellate, from an image or from a mesh, and the
// control-grid files.
#include "globe/smooth/smooth.h"

#include <cmath>
#include <string>

#include "globe/core/error.h"
#include "globe/core/timer.h"
#include "globe/gim/folder.h"
#include "globe/gim/image_io.h"
#include "globe/mesh/io.h"
#include "globe/remesh/remesh.h"

namespace globe {

namespace {

void check_resolution(const SmoothOptions& o) {
  // Fail before any work: tessellate_smooth_surface gives the message.
  if (o.resolution < 3 || o.resolution > o.max_resolution)
    (void)tessellate_smooth_surface(SmoothSurface{}, o.resolution, o.max_resolution);
}

// Progress of a sub-step mapped onto [lo, hi] of the caller's bar.
Progress sub_progress(const Progress& p, double lo, double hi) {
  if (!p) return {};
  return [p, lo, hi](std::string_view stage, double f) { return p(stage, lo + (hi - lo) * f); };
}

}  // namespace

SmoothResult smooth_geometry_image(int n, std::span<const Vec3> samples,
                                   const SmoothOptions& options, const Progress& progress) {
  Stopwatch timer;
  check_resolution(options);
  SmoothResult r;
  r.image_n = n;
  r.fit = fit_smooth_surface(n, samples, options.fit, progress);
  Stopwatch t;
  r.tessellation = tessellate_smooth_surface(r.fit.surface, options.resolution,
                                             options.max_resolution, progress);
  r.seconds_tessellate = t.seconds();
  r.seconds = timer.seconds();
  return r;
}

SmoothResult smooth_geometry_image_folder(const std::filesystem::path& dir,
                                          const SmoothOptions& options, const Progress& progress) {
  check_resolution(options);
  const GeometryImageFolder folder = read_geometry_image_folder(dir);
  if (folder.domain != DomainType::FlatOctahedron)
    throw_invalid_input(dir.string() + ": a " + domain_name(folder.domain) +
                        " geometry image; globe smooth needs a flat-octa one (globe remesh "
                        "--domain flat-octa, or pass the mesh itself)");
  if (const Index bad = folder.invalid_samples(); bad > 0)
    throw_invalid_input(dir.string() + ": " + std::to_string(bad) +
                        " invalid (hole) samples; the smooth surface needs every sample of a "
                        "closed surface (remesh without holes, or pass the mesh itself)");
  return smooth_geometry_image(folder.n, folder.positions, options, progress);
}

SmoothResult smooth_input(const std::filesystem::path& input, const SmoothMeshOptions& options,
                          const Progress& progress) {
  if (std::filesystem::is_directory(input))
    return smooth_geometry_image_folder(input, options.smooth, progress);
  check_resolution(options.smooth);
  return smooth_mesh(read_mesh(input), options, progress);
}

SmoothResult smooth_mesh(const Mesh& mesh, const SmoothMeshOptions& options,
                         const Progress& progress) {
  Stopwatch timer;
  check_resolution(options.smooth);
  const bool lsq = options.smooth.fit.fit == SmoothFit::LeastSquares;
  if (options.n < 1 || options.n > (lsq ? 2048 : 4096))
    throw_invalid_input("smooth: n = " + std::to_string(options.n) + " is outside 1 … " +
                        (lsq ? "2048 (least squares remeshes at 2n)" : "4096"));
  const PreparedMesh prepared = prepare_pipeline_input(mesh, options.input);
  const Mesh& m = prepared.mesh;
  Stopwatch t;
  const SphereParamResult param =
      parametrize_sphere(m, options.param, sub_progress(progress, 0.0, 0.6));
  SmoothResult r;
  r.seconds_param = t.seconds();
  t.reset();
  RemeshOptions ro;
  ro.domain = DomainType::FlatOctahedron;
  ro.n = lsq ? 2 * options.n : options.n;
  ro.metrics = options.metrics;
  ro.compare = options.compare;
  ro.stretch_sm = false;
  const RemeshResult remesh =
      remesh_geometry_image(m, param.sphere_points, ro, sub_progress(progress, 0.6, 0.8));
  r.seconds_remesh = t.seconds();
  r.remesh_accuracy = remesh.accuracy;
  r.stretch_efficiency_dm = remesh.stretch_dm.efficiency;
  r.image_n = ro.n;
  r.fit = fit_smooth_surface(ro.n, remesh.samples.positions, options.smooth.fit,
                             sub_progress(progress, 0.8, 0.85));
  t.reset();
  r.tessellation =
      tessellate_smooth_surface(r.fit.surface, options.smooth.resolution,
                                options.smooth.max_resolution, sub_progress(progress, 0.85, 0.9));
  r.seconds_tessellate = t.seconds();
  if (options.metrics) {
    t.reset();
    r.accuracy =
        compare_meshes(m, r.tessellation.mesh, options.compare, sub_progress(progress, 0.9, 1.0));
    r.seconds_compare = t.seconds();
  }
  r.seconds = timer.seconds();
  return r;
}

std::filesystem::path smooth_control_npy_path(const std::filesystem::path& mesh_path) {
  std::filesystem::path p = mesh_path;
  return p.replace_extension(".control.npy");
}
std::filesystem::path smooth_control_exr_path(const std::filesystem::path& mesh_path) {
  std::filesystem::path p = mesh_path;
  return p.replace_extension(".control.exr");
}

void write_smooth_files(const std::filesystem::path& mesh_path, const SmoothResult& result,
                        MeshFormat format) {
  // Checked first, so a contradicting name leaves no control grid behind either.
  format = output_mesh_format(mesh_path, format);
  const SmoothSurface& s = result.fit.surface;
  const int W = s.size();
  std::vector<float> flat(static_cast<std::size_t>(W) * W * 3);
  for (std::size_t k = 0; k < s.control_points().size(); ++k)
    for (int c = 0; c < 3; ++c) flat[3 * k + c] = static_cast<float>(s.control_points()[k][c]);
  write_npy(smooth_control_npy_path(mesh_path), flat, {W, W, 3});
  write_exr(smooth_control_exr_path(mesh_path), FloatImage{W, W, 3, flat});
  write_mesh(result.tessellation.mesh, mesh_path, {.format = format, .binary = true});
}

SmoothSurface read_smooth_control_grid(const std::filesystem::path& path) {
  std::vector<float> data;
  int W = 0;
  if (path.extension() == ".exr") {
    const FloatImage img = read_exr(path);
    if (img.width != img.height)
      throw_invalid_input(path.string() + ": " + std::to_string(img.width) + " x " +
                          std::to_string(img.height) + " is not a square control grid");
    W = img.width;
    for (std::size_t k = 0; k < static_cast<std::size_t>(W) * W; ++k)
      for (int c = 0; c < 3; ++c) data.push_back(img.data[4 * k + c]);
  } else {
    std::vector<std::int64_t> shape;
    data = read_npy(path, shape);
    if (shape.size() != 3 || shape[0] != shape[1] || shape[2] != 3)
      throw_invalid_input(path.string() + ": expected a (2n+1) x (2n+1) x 3 control grid");
    W = static_cast<int>(shape[0]);
  }
  if (W < 3 || W % 2 == 0)
    throw_invalid_input(path.string() + ": " + std::to_string(W) +
                        " control points per side; a flat-octa grid has 2n + 1 (odd, >= 3)");
  std::vector<Vec3> control(static_cast<std::size_t>(W) * W);
  for (std::size_t k = 0; k < control.size(); ++k)
    control[k] = Vec3(data[3 * k], data[3 * k + 1], data[3 * k + 2]);
  return SmoothSurface::from_control_points((W - 1) / 2, std::move(control));
}

}  // namespace globe
