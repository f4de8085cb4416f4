// Orthonormal tangent frame at a point of the unit sphere, shared by the one-vertex relaxation and
// the all-vertex Newton step (both optimize in tangent-plane coordinates).
#pragma once

#include "globe/core/types.h"

namespace globe::detail {

/// (u, w) orthonormal and orthogonal to the unit vector p, with p × u = w. The helper axis is the
/// coordinate axis least aligned with p, so the frame is well conditioned everywhere.
inline void tangent_basis(const Vec3& p, Vec3& u, Vec3& w) {
  const Vec3 a = p.cwiseAbs();
  Vec3 e = Vec3::UnitX();
  if (a.y() <= a.x() && a.y() <= a.z())
    e = Vec3::UnitY();
  else if (a.z() <= a.x() && a.z() <= a.y())
    e = Vec3::UnitZ();
  u = p.cross(e).normalized();
  w = p.cross(u);
}

}  // namespace globe::detail
