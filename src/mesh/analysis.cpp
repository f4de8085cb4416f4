#include "globe/mesh/analysis.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numeric>
#include <unordered_set>

#include "globe/core/timer.h"
#include "globe/mesh/connectivity.h"
#include "mesh/detail/face_quality.h"

namespace globe {

namespace {

class UnionFind {
 public:
  explicit UnionFind(Index n) : parent_(static_cast<std::size_t>(n)) {
    std::iota(parent_.begin(), parent_.end(), 0);
  }
  Index find(Index x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  void unite(Index a, Index b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<Index> parent_;
};

}  // namespace

bool MeshInfo::is_closed_genus0() const {
  return components == 1 && boundary_edges == 0 && non_manifold_edges == 0 &&
         non_manifold_vertices == 0 && duplicate_faces == 0 && degenerate_faces == 0 &&
         euler_characteristic == 2;
}

MeshInfo analyze_mesh(const Mesh& mesh) {
  Stopwatch timer;
  const Connectivity c = build_connectivity(mesh);
  MeshInfo info = analyze_mesh(mesh, c);
  info.seconds = timer.seconds();
  return info;
}

MeshInfo analyze_mesh(const Mesh& mesh, const Connectivity& c) {
  Stopwatch timer;
  MeshInfo info;
  const Index nv = mesh.n_vertices(), nf = mesh.n_faces(), ne = c.n_edges();
  info.vertices = nv;
  info.faces = nf;
  info.edges = ne;

  for (Index v = 0; v < nv; ++v) {
    if (c.vf_offsets[v + 1] > c.vf_offsets[v]) ++info.referenced_vertices;
  }
  info.unreferenced_vertices = nv - info.referenced_vertices;
  info.euler_characteristic = info.referenced_vertices - ne + nf;

  // Face components through shared edges.
  {
    UnionFind uf(nf);
    std::vector<Index> first(ne, -1);
    for (Index h = 0; h < 3 * nf; ++h) {
      const Index e = c.halfedge_edge[h];
      if (e < 0) continue;
      if (first[e] < 0)
        first[e] = h;
      else
        uf.unite(Connectivity::face(h), Connectivity::face(first[e]));
    }
    std::vector<Index> size(nf, 0);
    for (Index f = 0; f < nf; ++f) ++size[uf.find(f)];
    for (Index f = 0; f < nf; ++f)
      if (size[f] > 0) info.component_sizes.push_back(size[f]);
    std::sort(info.component_sizes.rbegin(), info.component_sizes.rend());
    info.components = static_cast<Index>(info.component_sizes.size());
  }

  // Boundary, non-manifold edges, orientation.
  {
    UnionFind uf(nv);
    std::vector<Index> first(ne, -1);
    for (Index h = 0; h < 3 * nf; ++h) {
      const Index e = c.halfedge_edge[h];
      if (e < 0) continue;
      if (first[e] < 0) {
        first[e] = h;
      } else if (c.edge_face_count[e] == 2 &&
                 Connectivity::from(mesh, h) == Connectivity::from(mesh, first[e])) {
        info.consistently_oriented = false;
      }
    }
    std::vector<char> on_boundary(nv, 0);
    for (Index e = 0; e < ne; ++e) {
      const Index n = c.edge_face_count[e];
      if (n == 1) {
        ++info.boundary_edges;
        uf.unite(c.edges[e][0], c.edges[e][1]);
        on_boundary[c.edges[e][0]] = on_boundary[c.edges[e][1]] = 1;
      } else if (n > 2) {
        ++info.non_manifold_edges;
        if (info.non_manifold_edge_vertex_ids.size() < 10) {
          info.non_manifold_edge_vertex_ids.push_back(c.edges[e][0]);
          info.non_manifold_edge_vertex_ids.push_back(c.edges[e][1]);
        }
      }
    }
    std::vector<Index> loop_edges(nv, 0);
    for (Index e = 0; e < ne; ++e)
      if (c.edge_face_count[e] == 1) ++loop_edges[uf.find(c.edges[e][0])];
    for (Index v = 0; v < nv; ++v)
      if (on_boundary[v] && uf.find(v) == v) info.boundary_loop_lengths.push_back(loop_edges[v]);
    std::sort(info.boundary_loop_lengths.rbegin(), info.boundary_loop_lengths.rend());
    info.boundary_loops = static_cast<Index>(info.boundary_loop_lengths.size());
  }

  // Non-manifold vertices: the faces around v, linked when they share an edge (v, w), must form
  // one group.
  {
    std::vector<std::pair<Index, Index>> spokes;  // (w, local face)
    std::vector<Index> parent;
    for (Index v = 0; v < nv; ++v) {
      const Index b = c.vf_offsets[v], n = c.vf_offsets[v + 1] - b;
      if (n <= 1) continue;
      spokes.clear();
      for (Index i = 0; i < n; ++i) {
        const Face& t = mesh.faces[c.vf_faces[b + i]];
        for (Index w : t)
          if (w != v) spokes.emplace_back(w, i);
      }
      std::sort(spokes.begin(), spokes.end());
      parent.resize(static_cast<std::size_t>(n));
      std::iota(parent.begin(), parent.end(), 0);
      auto find = [&](Index x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
      };
      Index groups = n;
      for (std::size_t k = 1; k < spokes.size(); ++k) {
        if (spokes[k].first != spokes[k - 1].first) continue;
        Index x = find(spokes[k].second), y = find(spokes[k - 1].second);
        if (x != y) {
          parent[std::max(x, y)] = std::min(x, y);
          --groups;
        }
      }
      if (groups > 1) {
        ++info.non_manifold_vertices;
        if (info.non_manifold_vertex_ids.size() < 10) info.non_manifold_vertex_ids.push_back(v);
      }
    }
  }

  // Duplicate and degenerate faces, area, angles, volume.
  {
    std::vector<std::array<Index, 3>> keys(mesh.faces.begin(), mesh.faces.end());
    for (auto& k : keys) std::sort(k.begin(), k.end());
    std::sort(keys.begin(), keys.end());
    for (std::size_t i = 1; i < keys.size(); ++i)
      if (keys[i] == keys[i - 1]) ++info.duplicate_faces;
  }
  double min_angle = kPi;
  bool any_angle = false;
  for (Index f = 0; f < nf; ++f) {
    const Face& t = mesh.faces[f];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      ++info.repeated_index_faces;
      continue;
    }
    const Vec3 &a = mesh.positions[t[0]], &b = mesh.positions[t[1]], &p = mesh.positions[t[2]];
    const detail::FaceQuality q = detail::face_quality(a, b, p);
    info.area += q.area;
    if (q.zero_area) {
      ++info.zero_area_faces;
      continue;
    }
    any_angle = true;
    min_angle = std::min(min_angle, q.min_angle);
    if (q.min_angle < kPi / 180.0) ++info.faces_min_angle_below_1deg;
  }
  info.degenerate_faces = info.repeated_index_faces + info.zero_area_faces;
  info.min_angle_deg = any_angle ? min_angle * 180.0 / kPi : 0.0;
  info.bbox_diagonal = globe::bbox_diagonal(mesh);
  info.signed_volume = globe::signed_volume(mesh);

  {
    // Coincident positions among referenced vertices (bitwise, +0 == -0).
    struct Hash {
      std::size_t operator()(const Vec3& p) const noexcept {
        std::uint64_t h = 0;
        for (int k = 0; k < 3; ++k)
          h = h * 0x100000001b3ull ^ std::bit_cast<std::uint64_t>(p[k] == 0.0 ? 0.0 : p[k]);
        return static_cast<std::size_t>(h ^ (h >> 29));
      }
    };
    std::unordered_set<Vec3, Hash> seen;
    seen.reserve(static_cast<std::size_t>(info.referenced_vertices));
    for (Index v = 0; v < nv; ++v) {
      if (c.vf_offsets[v + 1] == c.vf_offsets[v]) continue;
      if (!seen.insert(mesh.positions[v]).second) ++info.coincident_vertices;
    }
  }

  if (info.components == 1 && info.non_manifold_edges == 0 && info.non_manifold_vertices == 0) {
    const int k = 2 - info.euler_characteristic - info.boundary_loops;
    if (k >= 0 && k % 2 == 0) info.genus = k / 2;
  }
  info.seconds = timer.seconds();
  return info;
}

}  // namespace globe
