#include "globe/mesh/connectivity.h"

#include <algorithm>
#include <string>

#include "globe/core/error.h"

namespace globe {

Connectivity build_connectivity(const Mesh& mesh, const ConnectivityOptions& options) {
  Connectivity c;
  const Index nv = mesh.n_vertices(), nf = mesh.n_faces();
  c.n_vertices = nv;
  c.n_faces = nf;
  for (Index f = 0; f < nf; ++f) {
    for (Index v : mesh.faces[f]) {
      if (v < 0 || v >= nv) {
        throw_invalid_input(mesh.name + ": face " + std::to_string(f) + " has vertex index " +
                            std::to_string(v) + " out of range (" + std::to_string(nv) +
                            " vertices)");
      }
    }
  }
  const Index nh = 3 * nf;
  c.opposite.assign(nh, -1);
  c.halfedge_edge.assign(nh, -1);

  // Bucket halfedges by their smaller endpoint (counting sort), then group each bucket by the
  // larger endpoint: edge ids come out sorted by (a, b) without a global sort or a hash map.
  std::vector<Index> offsets(nv + 1, 0);
  for (Index h = 0; h < nh; ++h) {
    Index a = Connectivity::from(mesh, h), b = Connectivity::to(mesh, h);
    if (a != b) ++offsets[std::min(a, b) + 1];
  }
  for (Index v = 0; v < nv; ++v) offsets[v + 1] += offsets[v];
  std::vector<Index> bucket(offsets[nv]);
  {
    std::vector<Index> fill(offsets.begin(), offsets.end() - 1);
    for (Index h = 0; h < nh; ++h) {
      Index a = Connectivity::from(mesh, h), b = Connectivity::to(mesh, h);
      if (a != b) bucket[fill[std::min(a, b)]++] = h;
    }
  }
  c.edges.reserve(static_cast<std::size_t>(nh / 2 + 1));
  c.edge_face_count.reserve(static_cast<std::size_t>(nh / 2 + 1));
  std::vector<std::pair<Index, Index>> group;  // (other endpoint, halfedge)
  for (Index lo = 0; lo < nv; ++lo) {
    group.clear();
    for (Index i = offsets[lo]; i < offsets[lo + 1]; ++i) {
      Index h = bucket[i];
      group.emplace_back(std::max(Connectivity::from(mesh, h), Connectivity::to(mesh, h)), h);
    }
    std::sort(group.begin(), group.end());
    for (std::size_t i = 0; i < group.size();) {
      std::size_t j = i;
      while (j < group.size() && group[j].first == group[i].first) ++j;
      const Index e = static_cast<Index>(c.edges.size());
      c.edges.push_back({lo, group[i].first});
      c.edge_face_count.push_back(static_cast<Index>(j - i));
      for (std::size_t k = i; k < j; ++k) c.halfedge_edge[group[k].second] = e;
      if (j - i == 2) {
        c.opposite[group[i].second] = group[i + 1].second;
        c.opposite[group[i + 1].second] = group[i].second;
      }
      i = j;
    }
  }

  c.vertex_halfedge.assign(nv, -1);
  for (Index h = 0; h < nh; ++h) {
    if (c.halfedge_edge[h] < 0) continue;
    Index a = Connectivity::from(mesh, h);
    Index& cur = c.vertex_halfedge[a];
    if (cur < 0 || (!c.is_boundary_halfedge(cur) && c.is_boundary_halfedge(h))) cur = h;
  }
  // Vertices only in faces made entirely of self-loops still get a halfedge.
  for (Index h = 0; h < nh; ++h) {
    Index a = Connectivity::from(mesh, h);
    if (c.vertex_halfedge[a] < 0) c.vertex_halfedge[a] = h;
  }

  // Vertex -> faces (each face once per distinct vertex).
  c.vf_offsets.assign(nv + 1, 0);
  auto distinct = [](const Face& t, int k) {
    return (k == 0) || (k == 1 && t[1] != t[0]) || (k == 2 && t[2] != t[0] && t[2] != t[1]);
  };
  for (Index f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k)
      if (distinct(mesh.faces[f], k)) ++c.vf_offsets[mesh.faces[f][k] + 1];
  for (Index v = 0; v < nv; ++v) c.vf_offsets[v + 1] += c.vf_offsets[v];
  c.vf_faces.resize(c.vf_offsets[nv]);
  {
    std::vector<Index> fill(c.vf_offsets.begin(), c.vf_offsets.end() - 1);
    for (Index f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k)
        if (distinct(mesh.faces[f], k)) c.vf_faces[fill[mesh.faces[f][k]]++] = f;
  }

  if (options.vertex_neighbours) {
    // Vertex -> vertices: filling in edge order yields ascending neighbour lists.
    c.vv_offsets.assign(nv + 1, 0);
    for (const auto& e : c.edges) {
      ++c.vv_offsets[e[0] + 1];
      ++c.vv_offsets[e[1] + 1];
    }
    for (Index v = 0; v < nv; ++v) c.vv_offsets[v + 1] += c.vv_offsets[v];
    c.vv_vertices.resize(c.vv_offsets[nv]);
    {
      std::vector<Index> fill(c.vv_offsets.begin(), c.vv_offsets.end() - 1);
      for (const auto& e : c.edges) {
        c.vv_vertices[fill[e[0]]++] = e[1];
        c.vv_vertices[fill[e[1]]++] = e[0];
      }
    }
  }
  if (!options.boundary_loops) return c;

  // Boundary loops: follow boundary halfedges head to tail.
  std::vector<Index> bout_offsets(nv + 1, 0);
  for (Index h = 0; h < nh; ++h)
    if (c.is_boundary_halfedge(h)) ++bout_offsets[Connectivity::from(mesh, h) + 1];
  for (Index v = 0; v < nv; ++v) bout_offsets[v + 1] += bout_offsets[v];
  if (bout_offsets[nv] > 0) {
    std::vector<Index> bout(bout_offsets[nv]);
    std::vector<Index> fill(bout_offsets.begin(), bout_offsets.end() - 1);
    for (Index h = 0; h < nh; ++h)
      if (c.is_boundary_halfedge(h)) bout[fill[Connectivity::from(mesh, h)]++] = h;
    std::vector<char> used(nh, 0);
    for (Index h0 = 0; h0 < nh; ++h0) {
      if (!c.is_boundary_halfedge(h0) || used[h0]) continue;
      std::vector<Index> loop;
      Index h = h0;
      while (h >= 0 && !used[h]) {
        used[h] = 1;
        loop.push_back(h);
        const Index v = Connectivity::to(mesh, h);
        Index next = -1;
        for (Index i = bout_offsets[v]; i < bout_offsets[v + 1]; ++i) {
          if (!used[bout[i]]) {
            next = bout[i];
            break;
          }
        }
        h = next;
      }
      c.boundary_loops.push_back(std::move(loop));
    }
  }
  return c;
}

}  // namespace globe
