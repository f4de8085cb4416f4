#include "pm/detail/topology_check.h"

#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "globe/core/error.h"

namespace globe::detail {
namespace {

inline int slot_of(const Face& f, Index v) {
  return f[0] == v ? 0 : (f[1] == v ? 1 : 2);
}

Index find_root(std::vector<Index>& parent, Index x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}

}  // namespace

void require_closed_genus0(const Mesh& mesh) {
  const std::string name = mesh.name.empty() ? std::string("mesh") : mesh.name;
  auto fail = [&](const std::string& why) { throw_invalid_input(name + ": " + why); };
  const Index nv = mesh.n_vertices();
  const Index nf = mesh.n_faces();
  if (nv < 4 || nf < 4)
    fail(std::to_string(nv) + " vertices and " + std::to_string(nf) +
         " faces: a closed genus-0 mesh needs at least a tetrahedron (4 and 4)");
  for (Index v = 0; v < nv; ++v)
    if (!mesh.positions[v].allFinite()) fail("vertex " + std::to_string(v) + " is NaN or Inf");
  for (Index f = 0; f < nf; ++f) {
    const Face& t = mesh.faces[f];
    for (Index v : t)
      if (v < 0 || v >= nv)
        fail("face " + std::to_string(f) + " has vertex index " + std::to_string(v) +
             " out of range [0, " + std::to_string(nv) + ")");
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      fail("face " + std::to_string(f) + " repeats a vertex (degenerate face)");
  }
  // Vertex -> faces in CSR form.
  std::vector<Index> start(nv + 1, 0), list(3 * static_cast<std::size_t>(nf));
  for (const Face& t : mesh.faces)
    for (Index v : t) ++start[v + 1];
  for (Index v = 0; v < nv; ++v) {
    if (start[v + 1] == 0) fail("vertex " + std::to_string(v) + " is not used by any face");
    start[v + 1] += start[v];
  }
  {
    std::vector<Index> fill(start.begin(), start.end() - 1);
    for (Index f = 0; f < nf; ++f)
      for (Index v : mesh.faces[f]) list[fill[v]++] = f;
  }
  auto next_in = [&](Index f, Index v) {
    const Face& t = mesh.faces[f];
    return t[(slot_of(t, v) + 1) % 3];
  };
  Index boundary = 0, bad_edges = 0, first_bad = -1;
  for (Index f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) {
      const Index a = mesh.faces[f][k], b = mesh.faces[f][(k + 1) % 3];
      int same = 0, opposite = 0;
      for (Index i = start[a]; i < start[a + 1]; ++i) same += next_in(list[i], a) == b;
      for (Index i = start[b]; i < start[b + 1]; ++i) opposite += next_in(list[i], b) == a;
      if (same != 1 || opposite > 1) {
        ++bad_edges;
        if (first_bad < 0) first_bad = a;
      } else if (opposite == 0) {
        ++boundary;
      }
    }
  }
  if (bad_edges > 0)
    fail(std::to_string(bad_edges) +
         " half-edges are non-manifold or inconsistently oriented (first at vertex " +
         std::to_string(first_bad) + "); the progressive mesh needs an oriented 2-manifold");
  if (boundary > 0)
    fail(std::to_string(boundary) +
         " boundary edges: the progressive mesh needs a closed mesh (fill the holes first)");
  // Vertex manifoldness: the faces around each vertex form a single fan.
  for (Index v = 0; v < nv; ++v) {
    const Index deg = start[v + 1] - start[v];
    Index f = list[start[v]];
    Index steps = 0;
    do {
      const Face& t = mesh.faces[f];
      const Index b = t[(slot_of(t, v) + 2) % 3];
      Index g = -1;
      for (Index i = start[v]; i < start[v + 1]; ++i)
        if (next_in(list[i], v) == b) g = list[i];
      f = g;
      ++steps;
      if (g < 0) break;
    } while (f != list[start[v]] && steps <= deg);
    if (steps != deg)
      fail("vertex " + std::to_string(v) +
           " is non-manifold (its faces form several fans); split it first");
  }
  std::vector<Index> parent(nv);
  std::iota(parent.begin(), parent.end(), 0);
  for (const Face& t : mesh.faces)
    for (int k = 1; k < 3; ++k) {
      const Index a = find_root(parent, t[0]), b = find_root(parent, t[k]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  Index components = 0;
  for (Index v = 0; v < nv; ++v) components += find_root(parent, v) == v;
  if (components != 1)
    fail(std::to_string(components) +
         " connected components: the progressive mesh needs one (keep the largest)");
  const long long euler = static_cast<long long>(nv) - 3LL * nf / 2 + nf;
  if (euler != 2) {
    const long long genus = (2 - euler) / 2;
    fail("genus " + std::to_string(genus) + ": spherical parametrization needs genus 0");
  }
}

}  // namespace globe::detail
