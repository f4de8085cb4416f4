// The pictures `globe remesh`, `globe lod` and `globe render` write, all drawn by render_mesh
// (render/render.h): the input beside its remesh (paper §5, Figure 15), the parametrization on
// the sphere (§3; checkerboard on the model, the model's edges on the sphere) and the strip of
// LOD levels (§6). Panels of one figure share one camera and one frame, so sizes compare.
#pragma once

#include <filesystem>
#include <span>
#include <vector>

#include "globe/remesh/lod.h"
#include "globe/remesh/remesh.h"
#include "globe/render/render.h"

namespace globe {

struct FigureOptions {
  int panel_size = 720;  ///< pixels per side of each (square) panel, 16 … 8192
  View view = {};        ///< the camera of every panel
  int supersample = 2;   ///< RenderOptions::supersample
  int gap = 8;           ///< pixels between panels
};

/// Figure 15: `input` (left) beside `remesh` (right), smooth-shaded, both framed by the input.
/// Throws what render_mesh throws.
Picture remesh_figure(const Mesh& input, const Mesh& remesh, const FigureOptions& options = {});

/// The parametrization: left, `input` coloured by a latitude/longitude checkerboard of its
/// sphere points (squares stretched where the map stretches); right, the unit sphere with the
/// input's edges drawn on it (dense where the map shrinks). `sphere_points`: #V unit vectors.
/// Throws globe::Error(InvalidInput) if sphere_points.size() != #V.
Picture sphere_figure(const Mesh& input, std::span<const Vec3> sphere_points,
                      const FigureOptions& options = {});

/// The LOD levels coarsest to finest, left to right, flat-shaded with their edges, all framed by
/// the finest level.
Picture lod_strip(std::span<const LodLevel> levels, const FigureOptions& options = {});

/// A remeshing domain (§4, Table 2; docs/images/domain-*.png): left, the unfolded sample grid
/// (the cube's 6 charts in a 3 × 2 block), each triangle coloured by its domain face; middle and
/// right, the samples on the sphere under the gnomonic and the optimized D → S maps, with the
/// grid's edges. Throws what the domain maps throw (IoError for a missing optimized map).
Picture domain_figure(DomainType type, int n, const FigureOptions& options = {});

struct RemeshViewsOptions {
  FigureOptions figure = {};
  bool pictures = true;  ///< write remesh.png and sphere.png
  bool gltf = true;      ///< write remesh.glb
  /// Write input.ply: the remeshed input (holes closed) with its parametrization as per-vertex
  /// sx sy sz (binary PLY, as `globe param` writes it), which `globe view` shows.
  bool input_ply = true;
};

struct RemeshViewsResult {
  std::vector<std::filesystem::path> written;  ///< the files, in the order written
  double seconds = 0.0;
};

/// Writes DIR/remesh.png (remesh_figure of `input` and result.remesh.mesh), DIR/sphere.png
/// (sphere_figure of `input` and `input_sphere`, its parametrization), DIR/remesh.glb (the
/// remesh as glTF 2.0 binary, mesh/io.h) and DIR/input.ply beside the files of
/// write_remesh_files. Atomic writes. Throws InvalidInput if input_sphere.size() != #V.
RemeshViewsResult write_remesh_views(const std::filesystem::path& dir, const Mesh& input,
                                     std::span<const Vec3> input_sphere, const RemeshResult& result,
                                     const RemeshViewsOptions& options = {});

/// The mesh `globe render` draws for `input`: a mesh file (mesh/io.h formats), or the output
/// directory of `globe remesh` / `globe lod` level (its remesh). Throws globe::Error(IoError)
/// naming what is missing.
Mesh read_render_input(const std::filesystem::path& input);

/// `globe render`: read_render_input(input), render_mesh, and the picture written to `output`
/// (PNG, atomic). Returns the render's statistics (seconds: the whole call).
RenderResult render_file(const std::filesystem::path& input, const std::filesystem::path& output,
                         const RenderOptions& options = {});

/// `globe render A B …`: every input (read_render_input) rendered with `options` into a
/// width × height panel, left to right `gap` pixels apart, all with one camera and one frame
/// (options.frame, or the first input's frame_of when its radius ≤ 0) so that the panels compare
/// at one scale (a decoded mesh at several rates, a remesh beside its smooth surface). Returns
/// the whole picture, the sums of drawn faces and covered pixels and the whole call's seconds.
/// Throws InvalidInput for no input or a gap outside 0 … 4096, and what render_file throws.
RenderResult render_files(std::span<const std::filesystem::path> inputs,
                          const std::filesystem::path& output, const RenderOptions& options = {},
                          int gap = 8);

}  // namespace globe
