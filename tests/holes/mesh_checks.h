// Independent topology checks for the robustness suite: a closed-surface check written from
// scratch (not the library's validator) so the hole filler is tested against its definition.
#pragma once

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include "globe/mesh/mesh.h"

namespace globe::test {

struct SurfaceFacts {
  bool closed = true;                 ///< every directed edge has its twin
  bool consistently_oriented = true;  ///< no directed edge used twice
  bool edge_manifold = true;          ///< no undirected edge with > 2 faces
  bool vertex_manifold = true;        ///< faces around every vertex form one fan
  Index components = 0;               ///< face-connected components
  Index euler = 0;                    ///< V − E + F (over referenced vertices)
  Index unreferenced_vertices = 0;
  double min_area = 0;  ///< smallest face area
  std::string problem;  ///< first problem found, for the failure message
  bool closed_genus0() const {
    return closed && consistently_oriented && edge_manifold && vertex_manifold && components == 1 &&
           euler == 2 && unreferenced_vertices == 0;
  }
};

inline SurfaceFacts surface_facts(const Mesh& mesh) {
  SurfaceFacts s;
  std::map<std::pair<Index, Index>, int> directed;  // directed edge -> use count
  for (const Face& t : mesh.faces)
    for (int c = 0; c < 3; ++c) ++directed[{t[c], t[(c + 1) % 3]}];
  std::map<std::pair<Index, Index>, int> undirected;
  for (const auto& [e, count] : directed) {
    if (count > 1) {
      s.consistently_oriented = false;
      if (s.problem.empty()) s.problem = "directed edge used twice";
    }
    if (!directed.count({e.second, e.first})) {
      s.closed = false;
      if (s.problem.empty())
        s.problem = "open edge " + std::to_string(e.first) + "-" + std::to_string(e.second);
    }
    undirected[{std::min(e.first, e.second), std::max(e.first, e.second)}] += count;
  }
  for (const auto& [e, count] : undirected)
    if (count > 2) {
      s.edge_manifold = false;
      if (s.problem.empty()) s.problem = "non-manifold edge";
    }
  // Around v, the face (v, a, b) leads from outgoing edge v->a to v->b.
  const Index nv = mesh.n_vertices();
  std::vector<std::vector<std::pair<Index, Index>>> around(nv);
  for (const Face& t : mesh.faces)
    for (int c = 0; c < 3; ++c) around[t[c]].emplace_back(t[(c + 1) % 3], t[(c + 2) % 3]);
  for (Index v = 0; v < nv; ++v) {
    auto& fan = around[v];
    if (fan.empty()) {
      ++s.unreferenced_vertices;
      continue;
    }
    std::sort(fan.begin(), fan.end());
    std::size_t steps = 0;
    Index a = fan[0].first;
    do {
      auto it = std::lower_bound(fan.begin(), fan.end(), std::make_pair(a, Index{-1}));
      if (it == fan.end() || it->first != a) break;
      a = it->second;
      ++steps;
    } while (a != fan[0].first && steps <= fan.size());
    if (steps != fan.size()) {
      s.vertex_manifold = false;
      if (s.problem.empty()) s.problem = "non-manifold vertex " + std::to_string(v);
    }
  }
  // Components by union-find over vertices of faces.
  std::vector<Index> parent(nv);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](Index x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const Face& t : mesh.faces) {
    parent[find(t[1])] = find(t[0]);
    parent[find(t[2])] = find(t[0]);
  }
  for (Index v = 0; v < nv; ++v)
    if (!around[v].empty() && find(v) == v) ++s.components;
  s.euler = (nv - s.unreferenced_vertices) - static_cast<Index>(undirected.size()) + mesh.n_faces();
  s.min_area = mesh.faces.empty() ? 0.0 : face_area(mesh, 0);
  for (Index f = 0; f < mesh.n_faces(); ++f) s.min_area = std::min(s.min_area, face_area(mesh, f));
  return s;
}

}  // namespace globe::test
