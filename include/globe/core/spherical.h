// Elementary geometry of the unit sphere shared by the stages that work on it (sphere/: the
// parametrization and its stretch, §3; domain/: the spherical triangle maps and the D → S maps,
// §3.2 and §4.2). Points are unit vectors; a spherical triangle is bounded by the great arcs
// between its corners and is counter-clockwise seen from outside when positive.
#pragma once

#include <algorithm>
#include <cmath>

#include "globe/core/types.h"

namespace globe {

/// Area of the spherical triangle (a, b, c) of unit vectors, signed (negative if clockwise seen
/// from outside), by the formula of Van Oosterom & Strackee: 2 atan2(a·(b×c), 1 + a·b + b·c + c·a).
inline double spherical_triangle_area(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double det = a.dot(b.cross(c));
  const double denom = 1.0 + a.dot(b) + b.dot(c) + c.dot(a);
  return 2.0 * std::atan2(det, denom);
}

/// det[a, b, c] > relative_tolerance · (longest chord)²: the spherical triangle is positively
/// oriented and not degenerate relative to its size. Every embedding-preserving move of the
/// optimizers checks it on the moved vertex's triangles.
inline bool is_positive_spherical_triangle(const Vec3& a, const Vec3& b, const Vec3& c,
                                           double relative_tolerance = 1e-12) {
  const double det = a.dot(b.cross(c));
  const double c2 = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  return det > relative_tolerance * c2 && det > 0.0;
}

/// Great-circle distance (the angle) between unit vectors a and b; accurate for tiny and for
/// nearly antipodal angles, unlike acos of the dot product.
inline double arc_length(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace globe
