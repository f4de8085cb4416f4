// The metric that a domain map D → S induces on the sphere (beyond the paper: §7's "direct
// minimization of stretch across D → M"). With ψ: D → S the domain map and K(s) = J_ψ at ψ⁻¹(s)
// (3 × 2, from the domain's tangent plane to the sphere's tangent plane at s), T(s) = K Kᵀ turns
// the S → M stretch density ½‖J_φ‖² into the D → M one ½ tr(J_φ T J_φᵀ) = ½‖J_φ K‖², so the
// sphere optimizer (SphereParamOptions::sphere_metric) can minimize the stretch of D → M directly.
// Normalization: the domain is scaled to total area 4π (the sphere's), so T = identity on the
// tangent plane for an isometric map and ∫_S 1/√det T dA_S = A_D = 4π for every map.
//   for each triangle t of the n-tessellation: K_t from the chord map of its domain layout to its
//     three sphere points, projected onto the tangent plane at its centroid direction and rescaled
//     so that det K_tᵀK_t = (A_sph(t) / A_D(t))² exactly (the spherical, not the chord, area)
//   query s: locate s in the spherical triangulation (sphere/locate.h), return T_t projected onto
//     the tangent plane at s, or (smooth) the barycentric blend of the per-vertex averages of T_t
#pragma once

#include <memory>

#include "globe/core/types.h"
#include "globe/domain/domain_map.h"

namespace globe {

struct DomainMetricFieldOptions {
  /// Tessellation on which K is computed: 0 = the stored map's own n for optimized maps (the
  /// field is then exactly piecewise linear like the map), 64 for procedural maps. Range 1..1024.
  int n = 0;
  /// true: T is continuous (per-vertex area-weighted averages of the triangles' T, blended with
  /// the barycentrics of the containing spherical triangle), friendlier to Newton steps; false:
  /// piecewise constant per triangle (then ∫ 1/√det T dA_S = 4π holds exactly up to quadrature).
  bool smooth = true;
  /// Add μ s sᵀ, μ = √det of the tangent part (its geometric-mean eigenvalue), so T is positive
  /// definite in 3D; the tangent-plane part (all the energy of tangent vectors) is unchanged.
  /// The sphere optimizer freezes each face's metric at its spherical centroid between
  /// refreshes and applies it to chord edges that are not tangent there; with T s = 0 their normal
  /// component is discarded and the optimization degrades badly (cow, effort 2: the identity
  /// metric I − s sᵀ gives S → M 0.232 instead of 0.435; I gives 0.435). remesh_param_options
  /// turns this on. Off (default): T s = 0 exactly.
  bool fill_normal = false;
};

/// T(s) of a domain map D → S (see the header comment). Cheap to copy (shared immutable data),
/// callable concurrently from any number of threads; usable directly as
/// SphereParamOptions::sphere_metric.
class DomainMetricField {
 public:
  /// Builds the field of `map` on its n-tessellation. Throws globe::Error(InvalidInput) for a bad
  /// n or a tessellation that does not map to an embedding (a spherical triangle with area ≤ 0).
  explicit DomainMetricField(const DomainMap& map, const DomainMetricFieldOptions& options = {});

  /// T(s) for a unit vector s (any nonzero vector; it is normalized): a symmetric positive
  /// semi-definite 3 × 3 matrix with T s = 0 whose restriction to the tangent plane is K Kᵀ
  /// (with fill_normal: T s = μ s instead).
  Mat3 operator()(const Vec3& s) const;

  /// Number of tessellation triangles (the resolution of the field).
  Index n_triangles() const;
  /// The tessellation n used.
  int n() const;
  /// Domain scale: domain lengths are multiplied by this so that A_D = 4π.
  double domain_scale() const;

  struct Data;  ///< implementation detail

 private:
  std::shared_ptr<const Data> data_;
};

/// det of T restricted to the tangent plane at s (the product of its two nonzero eigenvalues,
/// (A_S / A_D)² locally), for a symmetric T with T s = 0: ½((tr T)² − tr(T²)).
double tangent_determinant(const Mat3& T);

}  // namespace globe
