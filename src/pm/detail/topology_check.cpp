#include "pm/detail/topology_check.h"

#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "globe/core/error.h"

namespace globe::detail {
namespace {

Index find_root(std::vector<Index>& parent, Index x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}

}  // namespace

Connectivity require_closed_genus0(const Mesh& mesh) {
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
  // Indices are in range and faces proper: the core's halfedges are all real edges, and its
  // vertex-face lists hold each face once per corner.
  Connectivity c = build_connectivity(mesh, {.vertex_neighbours = false, .boundary_loops = false});
  for (Index v = 0; v < nv; ++v)
    if (c.vf_offsets[v + 1] == c.vf_offsets[v])
      fail("vertex " + std::to_string(v) + " is not used by any face");
  // A halfedge a -> b is bad unless it is the only a -> b and at most one b -> a exists: its
  // edge has one halfedge (a boundary) or two in opposite directions.
  Index boundary = 0, bad_edges = 0, first_bad = -1;
  const Index nh = 3 * nf;
  for (Index h = 0; h < nh; ++h) {
    const Index count = c.edge_face_count[c.halfedge_edge[h]];
    const bool bad = count > 2 || (count == 2 && Connectivity::from(mesh, c.opposite[h]) ==
                                                     Connectivity::from(mesh, h));
    if (bad) {
      ++bad_edges;
      if (first_bad < 0) first_bad = Connectivity::from(mesh, h);
    } else if (count == 1) {
      ++boundary;
    }
  }
  if (bad_edges > 0)
    fail(std::to_string(bad_edges) +
         " half-edges are non-manifold or inconsistently oriented (first at vertex " +
         std::to_string(first_bad) + "); the progressive mesh needs an oriented 2-manifold");
  if (boundary > 0)
    fail(std::to_string(boundary) +
         " boundary edges: the progressive mesh needs a closed mesh (fill the holes first)");
  // Vertex manifoldness: rotating about v (h -> opposite(prev(h))) from one outgoing halfedge
  // visits all of v's faces only if they form a single fan.
  for (Index v = 0; v < nv; ++v) {
    const Index deg = c.vf_offsets[v + 1] - c.vf_offsets[v];
    const Index h0 = c.vertex_halfedge[v];
    Index h = h0, steps = 0;
    do {
      h = c.opposite[Connectivity::prev(h)];
      ++steps;
    } while (h != h0 && steps <= deg);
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
  return c;
}

}  // namespace globe::detail
