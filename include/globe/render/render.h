// Pictures of meshes: one small software rasterizer (z-buffer, flat or smooth shading, optional
// wireframe, vertex or per-pixel surface colours) on flat arrays, parallel over screen tiles. The
// figures of the paper (§5 Figure 15: input beside remesh; §3 the parametrization on the sphere;
// §6 LOD) are built on it in render/figures.h. Why not Mesa's off-screen OpenGL: docs/render.md
// (both measured; this one renders a 131k-face remesh at 1024² in a few tens of milliseconds,
// needs no GL context and gives the same pixels on every machine and thread count).
// Pictures are 8-bit RGB, row 0 at the top; model space is right-handed, `View::up` points up.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "globe/mesh/mesh.h"

namespace globe {

/// An 8-bit RGB picture: rgb[(row * width + col) * 3 + c], row 0 at the top.
struct Picture {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< height × width × 3
};

/// The sphere a view frames: pictures given the same Frame have the same scale and centre (the
/// input beside its remesh). radius ≤ 0 means "the mesh's own" (frame_of).
struct Frame {
  Vec3 center = Vec3::Zero();
  double radius = 0.0;
};

/// Centre of the bounding box and the largest distance of a vertex from it (radius 0 for an
/// empty mesh; 1 for a single point).
Frame frame_of(const Mesh& mesh);

/// Where the camera looks from. The camera looks at the frame's centre; azimuth 0 / elevation 0
/// looks along −z with `up` = +y (a "front" view of a y-up model).
struct View {
  double azimuth_degrees = 30.0;    ///< rotation of the camera about `up`, counter-clockwise
  double elevation_degrees = 20.0;  ///< height of the camera above the horizon, −90 … 90
  Vec3 up = Vec3::UnitY();          ///< model direction shown pointing up (non-zero)
  double fov_degrees = 0.0;  ///< 0 = orthographic; else perspective vertical angle, 1 … 120
  double margin = 0.04;      ///< free border around the framed sphere, fraction of a side
};

/// Parses a --view value: front, back, left, right, top, bottom, default (30°, 20°), or
/// "AZIMUTH,ELEVATION" in degrees. Throws globe::Error(InvalidInput) naming the accepted values.
View parse_view(const std::string& text);

enum class Shading {
  Flat,    ///< one normal per face (shows the tessellation)
  Smooth,  ///< interpolated vertex normals (the mesh's own, else area-weighted)
};

/// Colour of the visible surface point in face `face` at barycentric coordinates `bary` (of
/// the face's corners 0, 1, 2). Called once per covered pixel, concurrently: must be thread-safe.
using SurfaceColor = std::function<Vec3f(Index face, const Vec3f& bary)>;

struct RenderOptions {
  int width = 1024;   ///< picture width in pixels, 1 … 16384
  int height = 1024;  ///< picture height in pixels, 1 … 16384
  View view = {};
  Frame frame = {};  ///< what to fit into the picture (radius ≤ 0: frame_of(mesh))
  Shading shading = Shading::Smooth;
  bool wireframe = false;                   ///< draw every triangle's edges over the shading
  float wire_width = 1.0f;                  ///< wireframe line width in output pixels (> 0)
  Vec3f wire_color = {0.08f, 0.1f, 0.16f};  ///< wireframe colour, RGB in [0, 1]
  Vec3f color = {0.75f, 0.76f, 0.8f};       ///< surface colour without vertex or surface colours
  bool use_vertex_colors = true;            ///< mesh.colors (when present) colour the surface
  SurfaceColor surface_color = {};          ///< when set, overrides `color` and vertex colours
  Vec3f background = {1.0f, 1.0f, 1.0f};    ///< RGB in [0, 1]
  /// Samples per pixel along each axis (1 … 4): the picture is rasterized supersample² times as
  /// large and box-filtered, which smooths silhouettes and wireframe lines.
  int supersample = 2;
  /// Skip triangles facing away from the camera. Only for closed meshes (an open mesh shows its
  /// inside through a hole); the z-buffer gives the same picture either way, culling is faster.
  bool cull_back_faces = false;
};

struct RenderResult {
  Picture picture;
  Index drawn_faces = 0;  ///< faces rasterized (not culled, not off-screen, not degenerate)
  std::int64_t covered_pixels = 0;  ///< output pixels where the surface is visible (any sample)
  double seconds = 0.0;             ///< wall-clock time of render_mesh
};

/// Renders `mesh` (faces CCW seen from outside; back faces are lit from their own side).
/// Throws globe::Error(InvalidInput) for sizes or options out of range, a face index out of
/// range, attribute arrays whose size is not #V, or non-finite positions.
RenderResult render_mesh(const Mesh& mesh, const RenderOptions& options = {});

/// The pictures left to right, vertically centred, `gap` pixels apart, on `background`.
Picture side_by_side(std::span<const Picture> pictures, int gap = 0,
                     const Vec3f& background = {1.0f, 1.0f, 1.0f});

/// PNG bytes of `picture` (stb_image_write). Throws InvalidInput for an inconsistent picture.
std::string encode_png(const Picture& picture);

/// Writes `picture` as a PNG atomically. Throws IoError when the file cannot be written.
void write_picture(const std::filesystem::path& path, const Picture& picture);

/// A latitude/longitude checkerboard in sphere coordinates (`cells` squares per half turn of
/// longitude; latitude alike): the colour of a surface point is that of its interpolated
/// parametrization point, so the squares show the parametrization's stretch on the surface.
/// `sphere_points` (#V unit vectors) and `faces` must outlive the returned function.
SurfaceColor sphere_checkerboard(std::span<const Vec3> sphere_points, std::span<const Face> faces,
                                 int cells = 12);

}  // namespace globe
