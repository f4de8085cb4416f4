// Sampling the parametrized surface (paper §5): for every query point on the sphere (a grid
// sample's D → S image), the spherical triangle of the parametrized mesh that contains it, its
// barycentric coordinates through the inverse gnomonic map and the surface point. Because D → S and
// M → S are separate maps, the input's faces are never split along the domain's edges. Per-vertex
// signals (normals — computed if absent — colors, texture coordinates) are resampled with the same
// barycentrics. Samples that land in hole faces (Mesh::hole_faces) are marked invalid.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "globe/core/progress.h"
#include "globe/mesh/mesh.h"
#include "globe/sphere/locate.h"

namespace globe {

struct SampleOptions {
  /// Resample per-vertex normals (area-weighted face normals when the mesh has none).
  bool normals = true;
  /// Resample colors / texture coordinates when the mesh has them.
  bool colors = true;
  bool texcoords = true;
  /// Cells per cube-map side of the point locator (0 = automatic, ~sqrt(#F/6)).
  int locator_resolution = 0;
};

/// One entry per query point (#S).
struct SurfaceSamples {
  std::vector<Vec3> positions;              ///< #S surface points
  std::vector<Vec3> normals;                ///< #S unit normals (empty if not requested)
  std::vector<Vec3f> colors;                ///< #S colors (empty if the mesh has none)
  std::vector<Vec2> texcoords;              ///< #S texture coordinates (empty if none)
  std::vector<std::uint8_t> valid;          ///< #S: 0 for samples in hole faces
  std::vector<Index> face;                  ///< #S containing face of the mesh
  std::vector<std::array<double, 3>> bary;  ///< #S barycentric coordinates in that face
  Index invalid_samples = 0;                ///< samples in hole faces
  /// Samples no spherical triangle contained (rounding or a non-embedded parametrization); they
  /// are still given the nearest triangle.
  Index unlocated_samples = 0;
  double seconds_locator = 0.0;   ///< building the spatial structure
  double seconds_sampling = 0.0;  ///< locating + interpolating all samples
};

/// Area-weighted per-vertex unit normals of a triangle mesh (#V; a vertex of only degenerate
/// faces gets +z).
std::vector<Vec3> vertex_normals(const Mesh& mesh);

/// Samples `mesh`, parametrized by `sphere_points` (#V unit vectors, an embedding of its faces),
/// at the sphere points `queries` (#S unit vectors). Throws globe::Error(InvalidInput) if
/// sphere_points does not have #V entries or the triangulation is invalid (see SphereLocator).
SurfaceSamples sample_surface(const Mesh& mesh, std::span<const Vec3> sphere_points,
                              std::span<const Vec3> queries, const SampleOptions& options = {},
                              const Progress& progress = {});

/// The same with a prebuilt `locator` over sphere_points and mesh.faces (seconds_locator = 0).
SurfaceSamples sample_surface(const Mesh& mesh, const SphereLocator& locator,
                              std::span<const Vec3> queries, const SampleOptions& options = {},
                              const Progress& progress = {});

}  // namespace globe
