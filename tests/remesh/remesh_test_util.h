// Helpers of the remesh tests: a hand-made octahedron grid (independent of the gim stage) and a
// closed-genus-0-manifold check.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "globe/gim/domain_grid.h"
#include "globe/mesh/mesh.h"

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

/// Empty string when `m` is a closed, consistently oriented 2-manifold with V − E + F = 2 and
/// positive volume; otherwise what is wrong.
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
  double vol = 0;
  for (const Face& f : m.faces)
    vol += m.positions[f[0]].dot(m.positions[f[1]].cross(m.positions[f[2]]));
  if (!(vol > 0)) return "not outward oriented";
  // Vertex manifoldness: the faces around each vertex form one fan (count ring cycles).
  std::vector<std::map<Index, Index>> next(m.positions.size());
  for (const Face& f : m.faces)
    for (int k = 0; k < 3; ++k) next[f[k]][f[(k + 1) % 3]] = f[(k + 2) % 3];
  for (std::size_t v = 0; v < next.size(); ++v) {
    if (next[v].empty()) continue;
    Index start = next[v].begin()->first, cur = start;
    std::size_t steps = 0;
    do {
      cur = next[v].at(cur);
      ++steps;
    } while (cur != start && steps <= next[v].size());
    if (steps != next[v].size()) return "non-manifold vertex " + std::to_string(v);
  }
  return "";
}

}  // namespace globe::test
