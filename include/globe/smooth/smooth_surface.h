// One bicubic B-spline surface over the flattened-octahedron geometry image (Praun & Hoppe 2003
// §6, after Losasso, Hoppe, Schaefer & Warren 2003): the control points live on the image lattice
// and continue across its four sides by the §4.1 extension rules (180° rotations about the side
// midpoints, gim/geometry_image.h), so one uniform tensor-product patch covers the closed surface.
//   lattice coordinates x = u·2n, y = v·2n ∈ [0, 2n]; S(x, y) = Σ_kl C[ext(k, l)] B(x − k) B(y − l)
//   with B the centred cubic B-spline. The extension is a symmetry of the control lattice, so S is
//   C² in (x, y) everywhere, and across a cut S(−x, 2n − y) = S(x, y): positions and second
//   derivatives agree, first derivatives flip sign (the normal S_u × S_v is continuous).
// At the four side midpoints (the cone points, the octahedron's equator vertices) S_u = S_v = 0;
// the normal there is the mean of the normals on a small circle around the point,
// S_uu × S_uv + S_uv × S_vv. The four image corners are one regular point of the surface.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "globe/core/progress.h"
#include "globe/core/types.h"

namespace globe {

/// Position, first derivatives (per unit of u, v ∈ [0, 1]) and unit normal of the surface.
struct SurfacePoint {
  Vec3 position = Vec3::Zero();
  Vec3 du = Vec3::Zero();
  Vec3 dv = Vec3::Zero();
  Vec3 normal = Vec3::Zero();  ///< unit, outward when the image is oriented like a remesh
};

/// Second derivatives (per unit of u, v) at a point.
struct SurfaceSecondDerivatives {
  Vec3 duu = Vec3::Zero();
  Vec3 duv = Vec3::Zero();
  Vec3 dvv = Vec3::Zero();
};

class SmoothSurface {
 public:
  SmoothSurface() = default;

  /// The surface of the control grid `control` ((2n+1)² points, row-major: point (i, j) at
  /// [j·(2n+1) + i], like the flat-octa geometry image). Throws globe::Error(InvalidInput) unless
  /// 1 ≤ n ≤ 4096 and the size matches, or if points the extension rules identify (the side
  /// duplicates (s, n+k) ≡ (s, n−k), the four corners) differ or are not finite.
  static SmoothSurface from_control_points(int n, std::vector<Vec3> control);

  /// n of the control grid: (2n+1)² control points.
  int n() const { return n_; }
  /// Control points per side, 2n + 1.
  int size() const { return 2 * n_ + 1; }
  const std::vector<Vec3>& control_points() const { return control_; }

  /// Point, ∂u, ∂v and normal at (u, v) ∈ [0, 1]² (values outside are clamped). u runs along the
  /// image columns (i), v along the rows (j).
  SurfacePoint evaluate(double u, double v) const;
  /// Second derivatives at (u, v) (clamped like evaluate).
  SurfaceSecondDerivatives second_derivatives(double u, double v) const;
  /// evaluate() at every (u, v) of `uv` into `out` (same size; in parallel). Throws
  /// globe::Error(InvalidInput) if the sizes differ.
  void evaluate(std::span<const Vec2> uv, std::span<SurfacePoint> out) const;

  /// The four cone points (u, v): the side midpoints (0, ½), (1, ½), (½, 0), (½, 1).
  static std::array<Vec2, 4> cone_points();

 private:
  // Padded control lattice: positions x, y ∈ [−1, 2n+1], stored at [(y+1)·(2n+3) + x+1], so that
  // evaluation reads its 4 × 4 points without applying the extension rules.
  const Vec3& padded(int x, int y) const {
    return padded_[static_cast<std::size_t>(y + 1) * (size() + 2) + (x + 1)];
  }
  Vec3 cone_normal(double u, double v, const SurfacePoint& p) const;

  int n_ = 0;
  std::vector<Vec3> control_;
  std::vector<Vec3> padded_;
  double scale_ = 1.0;  ///< bounding-box diagonal of the control points (for degeneracy tests)
};

/// How the control points are chosen from the geometry-image samples.
enum class SmoothFit {
  /// The surface passes through every sample: solve B C = P, B the tensor product of the
  /// [1 4 1] / 6 B-spline stencil on the extended lattice (condition number ≤ 9). Control grid n =
  /// the image's n.
  Interpolate,
  /// A control grid of half the image's resolution (n / 2, so n must be even) fitted to every
  /// sample in the least-squares sense (each sample weighted by its share of the closed surface:
  /// ½ at the four cone points). Same storage as an interpolated surface of the image at n / 2,
  /// but fitted to 4× as many surface samples; it also averages noise instead of ringing through
  /// it.
  LeastSquares,
};

/// Parses "interpolate" or "least-squares"; throws globe::Error(InvalidInput) naming them.
SmoothFit parse_smooth_fit(std::string_view name);
/// "interpolate" or "least-squares".
std::string smooth_fit_name(SmoothFit fit);

struct SmoothFitOptions {
  SmoothFit fit = SmoothFit::Interpolate;  ///< interpolation or least squares
  /// Conjugate-gradient stop: residual ≤ tolerance · |right-hand side| (per coordinate).
  double tolerance = 1e-13;
  int max_iterations = 2000;  ///< per coordinate; the interpolation needs about 30
};

struct SmoothFitResult {
  SmoothSurface surface;
  SmoothFit fit = SmoothFit::Interpolate;
  int iterations = 0;           ///< conjugate-gradient iterations (largest of x, y, z)
  double residual = 0.0;        ///< relative residual reached (largest of x, y, z)
  bool converged = true;        ///< residual ≤ tolerance within max_iterations
  double max_sample_error = 0;  ///< max |S(sample) − sample| over the samples (0 up to rounding
                                ///< for the interpolation)
  double rms_sample_error = 0;  ///< rms of the same over the distinct samples
  double seconds = 0.0;
};

/// Fits a SmoothSurface to the flat-octa geometry image `samples` ((2n+1)² points, row-major,
/// duplicates equal) as options.fit says. Throws globe::Error(InvalidInput) for a size that is not
/// (2n+1)², an odd n with LeastSquares, n < 2 for LeastSquares, or samples that the extension rules
/// identify but differ by more than 1e-6 of the image's size (not a flat-octa image).
SmoothFitResult fit_smooth_surface(int n, std::span<const Vec3> samples,
                                   const SmoothFitOptions& options = {},
                                   const Progress& progress = {});

}  // namespace globe
