// Helpers of the compression tests: analytic geometry images (a radial bumpy surface sampled at
// the normalized domain points, so no parametrization is needed) and a closed-genus-0 check.
#pragma once

#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "globe/gim/domain_grid.h"
#include "globe/mesh/mesh.h"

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

/// Empty when `m` is a closed, consistently oriented 2-manifold with V − E + F = 2; else what is
/// wrong.
inline std::string closed_genus0_problem(const Mesh& m) {
  std::map<std::pair<Index, Index>, int> directed;
  for (const Face& f : m.faces) {
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) return "degenerate face";
    for (int k = 0; k < 3; ++k)
      if (++directed[{f[k], f[(k + 1) % 3]}] > 1) return "directed edge used twice";
  }
  for (const auto& [e, count] : directed)
    if (!directed.count({e.second, e.first})) return "boundary edge";
  std::vector<int> used(m.positions.size(), 0);
  for (const Face& f : m.faces)
    for (Index v : f) used[v] = 1;
  for (int u : used)
    if (!u) return "unreferenced vertex";
  const long e = static_cast<long>(directed.size()) / 2;
  const long chi = m.n_vertices() - e + m.n_faces();
  if (chi != 2) return "Euler characteristic " + std::to_string(chi);
  // Non-manifold vertices: the faces around each vertex form one fan.
  std::vector<std::vector<std::pair<Index, Index>>> ring(m.positions.size());
  for (const Face& f : m.faces)
    for (int k = 0; k < 3; ++k) ring[f[k]].push_back({f[(k + 1) % 3], f[(k + 2) % 3]});
  for (size_t v = 0; v < ring.size(); ++v) {
    std::map<Index, Index> next;
    for (auto [a, b] : ring[v]) next[a] = b;
    Index start = ring[v][0].first, cur = start;
    size_t steps = 0;
    do {
      cur = next.at(cur);
      ++steps;
    } while (cur != start && steps <= ring[v].size());
    if (steps != ring[v].size()) return "non-manifold vertex " + std::to_string(v);
  }
  return {};
}

}  // namespace globe::test
