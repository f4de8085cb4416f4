// Spherical point location (paper §5, "a spatial data structure"): for a unit vector, the spherical
// triangle of an embedded spherical triangulation (the parametrized mesh S) that contains it, and
// its barycentric coordinates through the inverse gnomonic map (the spherical triangle map chosen
// for S → M, paper §3.2): the ray from the centre through the point meets the planar triangle.
// Buckets: a cube map (6 faces × G × G cells); each triangle is listed in every cell its gnomonic
// projection may touch. A query tests the few triangles of one cell with orientation tests; points
// on edges and vertices get a consistent answer (most-inside triangle, ties to the lowest index).
#pragma once

#include <array>
#include <span>
#include <vector>

#include "globe/core/types.h"

namespace globe {

/// Result of a point-location query.
struct SphereLocation {
  Index face = -1;  ///< containing triangle (index into the triangulation's faces)
  /// Barycentric coordinates (sum 1, each ≥ 0) of the point's inverse gnomonic projection onto
  /// the planar triangle: the surface point is Σ bary[k] · position[face[k]].
  std::array<double, 3> bary{1.0, 0.0, 0.0};
  /// Smallest normalized orientation value over the triangle's three edges; ≥ 0 (up to rounding)
  /// when the point is inside, negative when no triangle contained it (a non-embedding).
  double inside_margin = 0.0;
};

struct SphereLocatorOptions {
  /// Cells per cube-face side; 0 chooses about sqrt(#F / 6) (one or two triangles per cell).
  int resolution = 0;
};

/// Point locator over an embedded spherical triangulation. Built once, queried concurrently
/// (queries are const and thread-safe).
class SphereLocator {
 public:
  /// `sphere_points` (#V unit vectors) and `faces` (#F CCW triangles seen from outside) must form
  /// an embedding (each triangle smaller than a hemisphere). Throws globe::Error(InvalidInput) on
  /// an empty triangulation, an index out of range or a non-finite point. Both spans must outlive
  /// the locator.
  SphereLocator(std::span<const Vec3> sphere_points, std::span<const Face> faces,
                const SphereLocatorOptions& options = {});

  /// Locates `direction` (any nonzero vector; it is normalized). Always returns a face: if no
  /// triangle contains the point (only possible for a non-embedding or rounding at a vertex), the
  /// one it is closest to being inside, with barycentrics clamped to the triangle.
  SphereLocation locate(const Vec3& direction) const;

  int resolution() const { return resolution_; }
  /// Average number of triangles listed per cell (a measure of the query cost).
  double mean_cell_occupancy() const;

 private:
  double score(Index f, const Vec3& p) const;
  std::span<const Vec3> points_;
  std::span<const Face> faces_;
  int resolution_ = 1;
  std::vector<Index> cell_start_;  // CSR: 6·G·G + 1 offsets
  std::vector<Index> cell_faces_;
};

}  // namespace globe
