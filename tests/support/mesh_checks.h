// A closed-genus-0 check of meshes that the tests compute independently of the library's own
// validation (mesh/validate.h), for the suites whose outputs must be watertight (remesh, compress).
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "globe/mesh/mesh.h"

namespace globe::test {

/// Empty string when `m` is a closed, consistently oriented 2-manifold with V − E + F = 2 and
/// (with require_outward) positive volume; otherwise what is wrong. The compression tests leave
/// the volume out: a decode at a few dozen bytes is watertight but can have volume ≤ 0.
inline std::string closed_genus0_problem(const Mesh& m, bool require_outward = true) {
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
  if (require_outward && !(vol > 0)) return "not outward oriented";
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
