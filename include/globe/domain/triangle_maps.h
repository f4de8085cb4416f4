// Spherical triangle maps (Praun & Hoppe 2003 §3.2, Table 1): ways to send a point with
// barycentric coordinates (α, β, γ) in a planar triangle onto the spherical triangle with unit
// corners A, B, C, and back. All maps send corners to corners and edges onto the great arcs.
// Properties (Table 1): C⁰ across shared edges for all but Area; arc-length edges for TwoSlerp,
// BussFillmore and Subdivision. Inverses are analytic (Gnomonic, BussFillmore, Area) or solved by
// Newton iteration / recursive descent to |Δbary| < 1e-12.
#pragma once

#include <string>
#include <string_view>

#include "globe/core/spherical.h"  // spherical_triangle_area
#include "globe/core/types.h"
#include "globe/sphere/stretch.h"

namespace globe {

enum class TriangleMap {
  Gnomonic,  ///< central projection of αA + βB + γC
  /// 2-slerp symmetrized: normalized 2slerp(A,B,C) + 2slerp(B,C,A) + 2slerp(C,A,B) (equal
  /// weights: they reproduce Table 2; the paper's text weights by α, β, γ)
  TwoSlerp,
  /// Arvo ∘ Turk⁻¹ symmetrized: normalized α·AT(A,B,C) + β·AT(B,C,A) + γ·AT(C,A,B), AT being
  /// area-uniform (Turk's square ↔ triangle, Arvo's square → spherical triangle)
  ArvoTurk,
  BussFillmore,  ///< spherical weighted average: Σ w_i log_P(A_i) = 0
  Area,          ///< barycentrics = ratios of the spherical sub-triangle areas
  Subdivision,   ///< recursive 1-to-4 subdivision of both triangles (normalized edge midpoints)
};

/// Parses "gnomonic", "2-slerp", "arvo-turk", "buss-fillmore", "area", "subdivision".
/// Throws globe::Error(InvalidInput) naming the accepted values otherwise.
TriangleMap parse_triangle_map(std::string_view name);
/// The names above.
std::string triangle_map_name(TriangleMap map);

/// Forward map: barycentric (α, β, γ) (≥ 0, summing to 1; small negative values are tolerated)
/// → unit vector in the spherical triangle with unit corners A, B, C (CCW, smaller than a
/// hemisphere).
Vec3 triangle_map_forward(TriangleMap map, const Vec3& A, const Vec3& B, const Vec3& C,
                          const Vec3& bary);

/// slerp(A, B, t): the point on the great arc A→B with arclen(A, P) = t · arclen(A, B).
Vec3 slerp(const Vec3& A, const Vec3& B, double t);

/// Inverse map: unit vector P inside (or on) the spherical triangle → barycentric (α, β, γ) with
/// forward(inverse(P)) = P to ~1e-13. Points slightly outside get slightly negative coordinates.
Vec3 triangle_map_inverse(TriangleMap map, const Vec3& A, const Vec3& B, const Vec3& C,
                          const Vec3& P);

}  // namespace globe
