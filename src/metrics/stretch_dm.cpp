#include "globe/metrics/stretch_dm.h"

#include <cmath>
#include <string>

#include "globe/core/error.h"

namespace globe {

StretchDmResult stretch_efficiency_dm(std::span<const Vec3> domain, std::span<const Vec3> surface,
                                      std::span<const Face> triangles) {
  if (domain.size() != surface.size())
    throw_invalid_input("stretch_efficiency_dm: " + std::to_string(domain.size()) +
                        " domain points but " + std::to_string(surface.size()) +
                        " surface points; they must correspond 1-to-1");
  const auto n = static_cast<Index>(domain.size());
  StretchDmResult r;
  double weighted = 0.0;  // Σ L²(T)² A_M(T)
  for (const Face& t : triangles) {
    for (Index v : t)
      if (v < 0 || v >= n)
        throw_invalid_input("stretch_efficiency_dm: triangle index " + std::to_string(v) +
                            " outside [0, " + std::to_string(n) + ")");
    // Orthonormal frame (s, t) in the plane of the domain triangle.
    const Vec3 d1 = domain[t[1]] - domain[t[0]], d2 = domain[t[2]] - domain[t[0]];
    const double two_ad = d1.cross(d2).norm();
    const Vec3 q1 = surface[t[1]] - surface[t[0]], q2 = surface[t[2]] - surface[t[0]];
    const double am = 0.5 * q1.cross(q2).norm();
    ++r.triangles;
    if (!(two_ad > 0.0)) {
      ++r.degenerate_domain_triangles;
      continue;
    }
    const Vec3 es = d1 / d1.norm();
    const Vec3 et = (d1.cross(d2)).cross(d1).normalized();
    // Domain coordinates: p0 = (0,0), p1 = (s1, 0), p2 = (s2, t2).
    const double s1 = d1.dot(es), s2 = d2.dot(es), t2 = d2.dot(et);
    const double area2 = s1 * t2;  // twice the signed domain area (> 0 by construction)
    // Sander et al.: S_s = ∂q/∂s, S_t = ∂q/∂t of the affine map, with q0 at the origin.
    const Vec3 Ss = q1 * (t2 / area2);  // q2's term vanishes: t(p0) == t(p1)
    const Vec3 St = (q2 * s1 - q1 * s2) / area2;
    const double l2sq = 0.5 * (Ss.squaredNorm() + St.squaredNorm());
    weighted += l2sq * am;
    r.surface_area += am;
    r.domain_area += 0.5 * two_ad;
  }
  if (r.surface_area > 0.0 && r.domain_area > 0.0 && weighted > 0.0) {
    const double l2 = weighted / r.surface_area;
    r.l2_stretch = std::sqrt(l2);
    r.efficiency = (r.surface_area / r.domain_area) / l2;
  }
  return r;
}

}  // namespace globe
