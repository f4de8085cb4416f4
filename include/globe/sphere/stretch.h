// Spherical stretch metric (paper §3.3–§3.4, and the D→S direction of §4.2).
// A spherical map assigns every vertex a unit vector; each mesh triangle maps to the spherical
// triangle bounded by great-circle arcs, points inside related through the gnomonic map (§3.2).
// Per face, by default (StretchIntegration::Exact, new, not in the paper): the S → M energy of the
// gnomonic map integrated in closed form, the Jacobian of the central projection included; the
// paper's numerical integration (PaperPieces) splits the spherical triangle by the perpendicular
// from its longest edge (caps become needles, no "accordion effect"), subdivides 1-to-4 until
// pieces are nearly planar, and evaluates each piece with the planar triangle through its
// vertices, which underestimates every face's spherical area and so overestimates its stretch.
// Energies use the mesh scaled to A_M = 4π.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "globe/core/spherical.h"  // spherical_triangle_area, is_positive_spherical_triangle
#include "globe/core/types.h"
#include "globe/mesh/holes.h"
#include "globe/mesh/mesh.h"

namespace globe {

/// Which map's stretch is measured.
enum class StretchDirection {
  /// φ: S → M (§3.4): L²(T)² = (1/A_T) ∫_T ½(1/γ² + 1/Γ²) dA_M, γ ≤ Γ the singular values of
  /// J_{φ⁻¹}; integrated over the surface. Efficiency = (A_M/4π) / L²(M)².
  SphereToSurface,
  /// ψ: M → S (§4.2, used for flat domain polyhedra D → S): the stretch of the map from the mesh to
  /// the sphere, integrated over the sphere's area (singular values are reciprocals of φ's).
  /// Efficiency = (4π/A_M) / L²(S)².
  SurfaceToSphere,
};

/// How a face's stretch integral is evaluated (docs/sphere.md, "Stretch metric").
enum class StretchIntegration {
  /// The integral of the gnomonic map's S → M density in closed form: on the planar triangle
  /// through the corners (distance d from the centre, foot f = d·n) the density is
  /// ½|p|²(‖A‖² + |A(p − f)|²/d²) per unit planar area times det A (A the affine map to the mesh
  /// triangle), a polynomial of degree 4 integrated exactly by a 6-point rule. Smooth in the
  /// corners (no discrete split or depth), exact for any face size, and infinite for a
  /// degenerating cap (d → 0) as the analytic stretch is. The regularizer and the L∞ stretch use
  /// the same 6 points. Applies to SphereToSurface without a metric; the rest use PaperPieces.
  Exact,
  /// §3.4's numerical integration (split by the perpendicular, subdivide to max_piece_chord,
  /// planar pieces), kept to reproduce the paper: its planar pieces are smaller than the
  /// spherical triangle, so it overestimates stretch by O(chord²) (igea: efficiency 0.961959
  /// where the exact integral of the same map gives 0.961974).
  PaperPieces,
};

struct StretchOptions {
  /// Integration rule (Exact by default; PaperPieces is the paper's).
  StretchIntegration integration = StretchIntegration::Exact;
  /// Direction of the measured map (see StretchDirection).
  StretchDirection direction = StretchDirection::SphereToSurface;
  /// ε of the inverse-stretch regularizer ε(A_M/4π)^{p/2+1}Γ^p (§3.4), added to the paper's
  /// integrand (1/γ² + 1/Γ²) before the ½ normalization, i.e. the energy density is
  /// ½(1/γ² + 1/Γ² + εΓ^p) at A_M = 4π: the same minimizer as the paper's energy.
  /// 0 disables it. Never included in the reported efficiency.
  double regularizer_epsilon = 1e-4;
  /// p of the regularizer (§3.4 uses 6); any value ≥ 2.
  double regularizer_power = 6.0;
  /// PaperPieces: pieces are subdivided 1-to-4 until their longest chord is below this (unit
  /// sphere, radians ~ chord); smaller is more accurate and slower. Range (0, 2].
  double max_piece_chord = 0.1;
  /// PaperPieces: hard cap on the 1-to-4 subdivision depth per piece (4^levels sub-pieces).
  int max_subdivision_levels = 5;
  /// Energy weight of faces flagged in Mesh::hole_faces (§5: holes may shrink but not vanish;
  /// kDefaultHoleWeight = 3e-2, holes.h says why it is not the paper's 1e-6).
  double hole_face_weight = kDefaultHoleWeight;
  /// Fill StretchResult::face_stretch.
  bool per_face = false;
};

/// A metric on the sphere sampled for one face (SphereParamOptions::sphere_metric): `tensor` is
/// T(at), symmetric, acting on the tangent plane at the unit vector `at`.
struct FaceMetric {
  Mat3 tensor = Mat3::Identity();
  Vec3 at = Vec3::UnitZ();
};

/// Stretch of one mesh triangle under the spherical map, in the scale where A_M = 4π.
struct FaceStretch {
  double energy = 0.0;        ///< ∫ L²(x)² dA (+ regularizer) over the face; +inf if degenerate
  double energy_plain = 0.0;  ///< the same without the regularizer
  double mesh_area = 0.0;     ///< area of the mesh triangle
  double sphere_area = 0.0;   ///< sum of the planar piece areas (Exact: the planar triangle's)
  double linf = 0.0;          ///< largest L∞ stretch over the pieces (Exact: the 6 points)
};

/// Stretch of the mesh triangle (p0, p1, p2) (positions already scaled so that A_M = 4π) mapped to
/// the spherical triangle (a, b, c) (unit vectors). The orientation is not checked here; a
/// degenerate spherical or mesh piece gives energy = +inf.
///
/// `metric` (optional, SphereToSurface only): a symmetric tensor T on the tangent plane at
/// metric->at that replaces ‖J‖² by tr(J T Jᵀ) in the energy density, J the Jacobian of S → M
/// (SphereParamOptions::sphere_metric). Each integration piece's chords are rotated from the
/// piece's plane into that tangent plane before T is applied, so only T's tangent part matters
/// and T = I − at atᵀ gives exactly the plain energy. Null = identity.
FaceStretch face_stretch(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& a,
                         const Vec3& b, const Vec3& c, const StretchOptions& options = {},
                         const FaceMetric* metric = nullptr);

/// #F energy weights: 1, or options.hole_face_weight for faces flagged in mesh.hole_faces.
std::vector<double> stretch_face_weights(const Mesh& mesh, const StretchOptions& options = {});

struct StretchResult {
  double stretch_efficiency = 0.0;   ///< ≤ 1, without the regularizer; 0 if not an embedding area
  double rms_stretch = 0.0;          ///< 1/√efficiency
  double linf_stretch = 0.0;         ///< worst L∞ stretch over all faces (scale A_M = 4π)
  double energy = 0.0;               ///< weighted total energy with the regularizer (A_M = 4π)
  Index flipped_triangles = 0;       ///< faces with det[a, b, c] ≤ 0
  double min_spherical_area = 0.0;   ///< smallest signed spherical triangle area
  double spherical_area = 0.0;       ///< sum of signed spherical areas (4π for an embedding)
  std::vector<double> face_stretch;  ///< #F L² stretch per face (if options.per_face), 1 = ideal
  double seconds = 0.0;
};

/// Measures the stretch of the spherical map `sphere_points` (#V unit vectors, one per mesh
/// vertex) of the closed mesh `mesh`. Hole faces are weighted by options.hole_face_weight.
/// Throws globe::Error(InvalidInput) if sizes differ, the mesh has no area or a point is not
/// finite.
StretchResult measure_stretch(const Mesh& mesh, std::span<const Vec3> sphere_points,
                              const StretchOptions& options = {});

}  // namespace globe
