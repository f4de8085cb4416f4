// Private: area, "numerically zero area" and smallest angle of one triangle, shared by the
// analysis (counting) and the degenerate-face repair (so both agree on what is degenerate).
#pragma once

#include <algorithm>
#include <cmath>

#include "globe/core/types.h"

namespace globe::detail {

struct FaceQuality {
  double area = 0.0;
  double min_angle = 0.0;  ///< radians
  bool zero_area = false;  ///< |e1 × e2| <= 1e-12 · (longest edge)²: sine of an angle below ~1e-12
};

inline FaceQuality face_quality(const Vec3& a, const Vec3& b, const Vec3& c) {
  FaceQuality q;
  const Vec3 ab = b - a, bc = c - b, ca = a - c;
  const double cross = ab.cross(-ca).norm();
  q.area = 0.5 * cross;
  const double lmax2 = std::max({ab.squaredNorm(), bc.squaredNorm(), ca.squaredNorm()});
  q.zero_area = !(cross > 1e-12 * lmax2);
  if (q.zero_area) return q;
  // atan2(|u × v|, u · v) is accurate for tiny angles, unlike acos of a normalized dot.
  const double angle_a = std::atan2(cross, ab.dot(-ca));
  const double angle_b = std::atan2(cross, bc.dot(-ab));
  const double angle_c = std::atan2(cross, ca.dot(-bc));
  q.min_angle = std::min({angle_a, angle_b, angle_c});
  return q;
}

}  // namespace globe::detail
