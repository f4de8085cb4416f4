// Helpers of the compression tests: analytic geometry images (a radial bumpy surface sampled at
// the normalized domain points, so no parametrization is needed); the closed-genus-0 check is
// support/mesh_checks.h.
#pragma once

#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "globe/gim/domain_grid.h"
#include "globe/mesh/mesh.h"
#include "support/mesh_checks.h"

namespace globe::test {

/// r(u) u for the unit vector u of each domain point: an ellipsoid with bumps of amplitude
/// `bumps` and frequency `freq` (a star-shaped closed surface).
inline std::vector<Vec3> bumpy_image(const DomainGrid& grid, double bumps = 0.15, int freq = 3) {
  std::vector<Vec3> p(grid.points.size());
  for (size_t s = 0; s < p.size(); ++s) {
    const Vec3 u = grid.points[s].normalized();
    const double r =
        1.0 + bumps * std::sin(freq * 3.0 * u.x()) * std::cos(freq * 2.0 * u.y() + u.z());
    p[s] = Vec3(1.6 * u.x(), 1.0 * u.y(), 0.7 * u.z()) * r + Vec3(3.0, -1.0, 2.0);
  }
  return p;
}

}  // namespace globe::test
