// `globe smooth` as a library call (Praun & Hoppe 2003 §6, after Losasso et al. 2003): a
// flat-octa geometry image — given, read from a `globe remesh --domain flat-octa` folder, or made
// from a closed genus-0 mesh — becomes one bicubic B-spline surface (smooth/smooth_surface.h),
// tessellated at R × R with analytic normals (smooth/tessellate.h), with its control grid written
// as .npy and EXR for other evaluators (the GLSL one in shaders/, smooth/glsl.h).
#pragma once

#include <filesystem>
#include <span>
#include <vector>

#include "globe/core/progress.h"
#include "globe/mesh/io.h"
#include "globe/mesh/mesh.h"
#include "globe/mesh/validate.h"
#include "globe/metrics/compare.h"
#include "globe/smooth/smooth_surface.h"
#include "globe/smooth/tessellate.h"
#include "globe/sphere/parametrize.h"

namespace globe {

struct SmoothOptions {
  SmoothFitOptions fit;  ///< interpolation (default) or least squares, and the solver's stop
  int resolution = 257;  ///< tessellation R: R × R parameter samples (3 … max_resolution)
  int max_resolution = kDefaultMaxSmoothResolution;  ///< memory guard on R (4097: ~1.5 GB)
};

/// From a mesh: how the geometry image is made before the fit.
struct SmoothMeshOptions {
  SmoothOptions smooth;
  /// Control grid n: (2n+1)² control points. The image is remeshed at n (interpolation) or at
  /// 2n (least squares, which fits the n grid to the 4× denser samples).
  int n = 128;
  PipelineInputOptions input;  ///< validation and repairs of the mesh (closed genus 0)
  SphereParamOptions param;    ///< the spherical parametrization (effort, threads, seed)
  bool metrics = true;         ///< compare the smooth tessellation with the mesh (PSNR, …)
  CompareOptions compare{.samples = 500'000};
};

struct SmoothResult {
  SmoothFitResult fit;              ///< the surface and the fit's statistics
  SmoothTessellation tessellation;  ///< the R × R mesh with analytic normals
  int image_n = 0;                  ///< n of the geometry image the surface was fitted to
  /// From a mesh only: the flat-octa remesh's and the smooth tessellation's accuracy against the
  /// mesh (metrics/compare.h; zeros unless SmoothMeshOptions::metrics), and the timings.
  CompareResult remesh_accuracy;
  CompareResult accuracy;
  double stretch_efficiency_dm = 0.0;  ///< D → M of the remesh (from a mesh)
  double seconds_param = 0.0;
  double seconds_remesh = 0.0;
  double seconds_tessellate = 0.0;
  double seconds_compare = 0.0;
  double seconds = 0.0;  ///< total
};

/// Fits and tessellates the flat-octa image `samples` ((2n+1)² points, row-major). The
/// resolution is checked first. Throws what fit_smooth_surface and tessellate_smooth_surface throw.
SmoothResult smooth_geometry_image(int n, std::span<const Vec3> samples,
                                   const SmoothOptions& options = {},
                                   const Progress& progress = {});

/// Reads a `globe remesh --domain flat-octa` folder (gim/folder.h) and smooths its image. Throws
/// globe::Error(InvalidInput) for another domain or an image with invalid (hole) samples, what
/// read_geometry_image_folder throws for a missing or malformed folder, and what
/// smooth_geometry_image throws. The resolution is checked before the folder is read.
SmoothResult smooth_geometry_image_folder(const std::filesystem::path& dir,
                                          const SmoothOptions& options = {},
                                          const Progress& progress = {});

/// `globe smooth INPUT`: a directory is read as a geometry-image folder
/// (smooth_geometry_image_folder with options.smooth), a file as a mesh (read_mesh, smooth_mesh).
SmoothResult smooth_input(const std::filesystem::path& input, const SmoothMeshOptions& options = {},
                          const Progress& progress = {});

/// Validates `mesh` (closed genus 0), parametrizes it, remeshes it over the flat octahedron and
/// smooths that image. Throws globe::Error(InvalidInput) for a mesh the pipeline rejects, a bad n
/// or resolution.
SmoothResult smooth_mesh(const Mesh& mesh, const SmoothMeshOptions& options = {},
                         const Progress& progress = {});

/// Writes the tessellation to `mesh_path` in `format` (Auto: by its extension; any write_mesh
/// format; PLY and glTF keep the normals; a name contradicting `format` throws) and the
/// control grid beside it as <stem>.control.npy (float32, (2n+1) × (2n+1) × 3, [j][i] = control
/// point (i, j)) and <stem>.control.exr (float32 RGB, row j = image row j), the layout of the
/// geometry image's own files. Every write is atomic. Throws globe::Error(IoError) when a file
/// cannot be written.
void write_smooth_files(const std::filesystem::path& mesh_path, const SmoothResult& result,
                        MeshFormat format = MeshFormat::Auto);

/// The control-grid paths write_smooth_files uses for `mesh_path`.
std::filesystem::path smooth_control_npy_path(const std::filesystem::path& mesh_path);
std::filesystem::path smooth_control_exr_path(const std::filesystem::path& mesh_path);

/// Reads a control grid written by write_smooth_files (.npy or .exr, by extension) back into a
/// surface. Throws globe::Error(IoError / InvalidInput) for a file that is not a (2n+1)² × 3 grid.
SmoothSurface read_smooth_control_grid(const std::filesystem::path& path);

}  // namespace globe
