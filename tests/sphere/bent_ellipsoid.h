// A smooth genus-0 test surface for the sphere stage's optimizer tests: far enough from round
// that the coarse-to-fine optimization and the Newton steps have real work to do, small and
// procedural so the tests need no model files.
#pragma once

#include "globe/mesh/mesh.h"
#include "globe/mesh/shapes.h"

namespace globe::test {

/// shapes::icosphere(levels) mapped by (x, y, z) → (2x, y + 0.3x², z_scale·z).
inline Mesh bent_ellipsoid(int levels, double z_scale = 0.7) {
  Mesh m = shapes::icosphere(levels);
  for (Vec3& p : m.positions) p = Vec3(2.0 * p.x(), p.y() + 0.3 * p.x() * p.x(), z_scale * p.z());
  return m;
}

}  // namespace globe::test
