// Shapes for the morph suites: star-shaped surfaces over an icosphere, whose sphere map is the
// icosphere itself (an exact embedding, no parametrization needed), asymmetric so that the
// alignment has one answer.
#pragma once

#include <cmath>
#include <vector>

#include "globe/mesh/mesh.h"
#include "globe/mesh/shapes.h"

namespace globe::test {

/// A radial graph r(s) over icosphere(levels); `variant` changes the bumps.
inline Mesh bumpy_shape(int levels, int variant = 0) {
  Mesh m = shapes::icosphere(levels);
  for (Vec3& p : m.positions) {
    const Vec3 s = p.normalized();
    const double r = 1.0 + 0.25 * s.x() + 0.15 * s.y() * s.z() + 0.1 * s.z() * s.z() * s.x() +
                     0.08 * std::sin(3.0 * s.y() + variant) + 0.05 * variant * s.z();
    p = r * Vec3(s.x() * (1.3 + 0.2 * variant), s.y(), s.z() * (0.8 - 0.1 * variant));
  }
  m.name = "bumpy" + std::to_string(variant);
  return m;
}

/// The sphere map of bumpy_shape: the icosphere's directions.
inline std::vector<Vec3> radial_map(const Mesh& mesh) {
  std::vector<Vec3> s;
  for (const Vec3& p : mesh.positions) s.push_back(p.normalized());
  return s;
}

}  // namespace globe::test
