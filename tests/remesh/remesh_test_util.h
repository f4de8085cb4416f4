// Helpers of the remesh tests: a hand-made octahedron grid (independent of the gim stage); the
// closed-genus-0 check is support/mesh_checks.h.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "globe/gim/domain_grid.h"
#include "globe/mesh/mesh.h"
#include "support/mesh_checks.h"

namespace globe::test {

/// Octahedral unfolding of Figure 5: (2n+1)² samples, +z at the centre, −z at the corners.
inline DomainGrid hand_made_octa_grid(int n) {
  DomainGrid g;
  g.type = DomainType::Octahedron;
  g.n = n;
  g.width = g.height = 2 * n + 1;
  std::map<std::array<long, 3>, Index> ids;
  for (int j = 0; j <= 2 * n; ++j)
    for (int i = 0; i <= 2 * n; ++i) {
      const double u = double(i - n) / n, v = double(j - n) / n;
      Vec3 p;
      if (std::abs(u) + std::abs(v) <= 1.0)
        p = Vec3(u, v, 1.0 - std::abs(u) - std::abs(v));
      else
        p = Vec3((u < 0 ? -1 : 1) * (1.0 - std::abs(v)), (v < 0 ? -1 : 1) * (1.0 - std::abs(u)),
                 1.0 - std::abs(u) - std::abs(v));
      g.points.push_back(p);
      const std::array<long, 3> key{std::lround(p.x() * n), std::lround(p.y() * n),
                                    std::lround(p.z() * n)};
      auto it = ids.emplace(key, static_cast<Index>(ids.size())).first;
      g.unique_id.push_back(it->second);
    }
  g.n_unique_ = static_cast<Index>(ids.size());
  auto idx = [&](int i, int j) { return j * g.width + i; };
  for (int j = 0; j < 2 * n; ++j)
    for (int i = 0; i < 2 * n; ++i) {
      const bool same_sign = (i < n) == (j < n);  // quadrants I and III: anti-diagonal
      Face a, b;
      if (same_sign) {
        a = {idx(i, j), idx(i + 1, j), idx(i, j + 1)};
        b = {idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1)};
      } else {
        a = {idx(i, j), idx(i + 1, j), idx(i + 1, j + 1)};
        b = {idx(i, j), idx(i + 1, j + 1), idx(i, j + 1)};
      }
      for (Face f : {a, b}) {
        const Vec3 &p0 = g.points[f[0]], &p1 = g.points[f[1]], &p2 = g.points[f[2]];
        if ((p1 - p0).cross(p2 - p0).dot(p0 + p1 + p2) < 0) std::swap(f[1], f[2]);
        g.triangles.push_back(f);
      }
    }
  return g;
}

}  // namespace globe::test
