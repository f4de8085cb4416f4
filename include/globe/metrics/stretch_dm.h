// L² stretch efficiency of the composed map D → M (Table 3 of Praun & Hoppe 2003): the
// planar-domain stretch of Sander et al. 2001 (paper §3.3) measured on the remesh, where every
// remesh triangle is the image of one triangle of the n-tessellated domain D. Each domain triangle
// is flat (it lies inside one domain face), so its Jacobian to the surface triangle is constant.
//   L²(T)² = (Γ² + γ²)/2,  L²(M)² = Σ_T L²(T)² A_M(T) / Σ_T A_M(T),  efficiency = (A_M/A_D)/L²(M)².
// The efficiency is scale-invariant and at most 1 (reached by a similarity).
#pragma once

#include <span>

#include "globe/core/types.h"

namespace globe {

struct StretchDmResult {
  double efficiency = 0.0;                ///< (A_M / A_D) / L²(M)², in (0, 1]; 0 when undefined
  double l2_stretch = 0.0;                ///< L²(M), in surface units per domain unit
  double domain_area = 0.0;               ///< A_D: sum of the domain triangle areas
  double surface_area = 0.0;              ///< A_M: sum of the surface triangle areas
  Index triangles = 0;                    ///< triangles measured
  Index degenerate_domain_triangles = 0;  ///< domain triangles of zero area (skipped)
};

/// Stretch efficiency of the piecewise-linear map taking triangle (domain[t0], domain[t1],
/// domain[t2]) to (surface[t0], surface[t1], surface[t2]) for every t of `triangles`.
/// `domain` (#S points) holds each sample's domain point: a 3D point on the domain polyhedron
/// (tetrahedron, octahedron, cube) or a planar point with z = 0 (flat octahedron, image square);
/// `surface` (#S points) the sampled surface points. Each domain triangle must lie in one domain
/// face (true for the n-tessellation). A_D is the total area of the given domain triangles, i.e.
/// the domain polyhedron's surface area (or the square's area for the flat octahedron).
/// Throws globe::Error(InvalidInput) if the arrays differ in size or an index is out of range.
StretchDmResult stretch_efficiency_dm(std::span<const Vec3> domain, std::span<const Vec3> surface,
                                      std::span<const Face> triangles);

}  // namespace globe
