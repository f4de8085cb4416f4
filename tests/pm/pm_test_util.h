// Helpers of the progressive-mesh tests: an independent closed-genus-0 2-manifold checker (written
// separately from the library's own input check so that one cannot hide a bug of the other), a
// local check after one vsplit, the full property check of a ProgressiveMesh against its input,
// and a minimal OBJ reader for the shared models (v/f lines only, which is all they contain).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "globe/pm/progressive_mesh.h"

namespace globe::test {

/// "" if faces (over vertices 0..nv-1) form a closed, connected, oriented 2-manifold with
/// V - E + F = 2 and valence >= 3 everywhere; otherwise the first problem found.
inline std::string closed_genus0_problem(const std::vector<Face>& faces, Index nf, Index nv) {
  if (nv < 4 || nf != 2 * nv - 4) return "F != 2V - 4 or V < 4";
  // fan of v: the (b, c) of every face (v, b, c), in CSR form.
  std::vector<Index> start(nv + 1, 0);
  for (Index f = 0; f < nf; ++f)
    for (Index v : faces[f]) {
      if (v < 0 || v >= nv) return "index out of range in face " + std::to_string(f);
      ++start[v + 1];
    }
  for (Index v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<std::pair<Index, Index>> fan(start[nv]);
  std::vector<Index> fill(start.begin(), start.end() - 1);
  for (Index f = 0; f < nf; ++f) {
    const Face& t = faces[f];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return "degenerate face " + std::to_string(f);
    for (int k = 0; k < 3; ++k) fan[fill[t[k]]++] = {t[(k + 1) % 3], t[(k + 2) % 3]};
  }
  auto out_count = [&](Index a, Index b) {  // faces with the directed edge a -> b
    int n = 0;
    for (Index i = start[a]; i < start[a + 1]; ++i) n += fan[i].first == b;
    return n;
  };
  for (Index v = 0; v < nv; ++v) {
    const Index deg = start[v + 1] - start[v];
    if (deg < 3) return "vertex " + std::to_string(v) + " has valence < 3";
    for (Index i = start[v]; i < start[v + 1]; ++i) {
      if (out_count(v, fan[i].first) != 1)
        return "a directed edge is used twice (non-manifold or flipped face)";
      if (out_count(fan[i].first, v) != 1) return "boundary or non-manifold edge";
    }
    // Single fan: following b -> c from the first pair returns after exactly deg steps.
    const Index first = fan[start[v]].first;
    Index x = first, steps = 0;
    do {
      Index next = -1;
      for (Index i = start[v]; i < start[v + 1]; ++i)
        if (fan[i].first == x) next = fan[i].second;
      if (next < 0) return "open fan at vertex " + std::to_string(v);
      x = next;
      ++steps;
    } while (x != first && steps <= deg);
    if (steps != deg) return "vertex " + std::to_string(v) + " is non-manifold";
  }
  std::vector<Index> parent(nv);
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](Index x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (Index f = 0; f < nf; ++f)
    for (int k = 1; k < 3; ++k) parent[root(faces[f][k])] = root(faces[f][0]);
  for (Index v = 1; v < nv; ++v)
    if (root(v) != root(0)) return "several components";
  const long long euler = static_cast<long long>(nv) - 3LL * nf / 2 + nf;
  if (euler != 2) return "Euler characteristic " + std::to_string(euler);
  return "";
}

/// After refine(): the new vertex vt and the split vertex have closed, simple CCW rings of size
/// >= 3 that contain each other, and vl, vr are in both.
inline std::string local_split_problem(const PmRefiner& r, const Vsplit& s) {
  const Index vt = r.n_vertices() - 1;
  for (Index v : {s.vs, vt, s.vl, s.vr}) {
    std::vector<Index> ring = r.ring(v);
    if (ring.size() < 3 || ring.size() != r.vertex_faces(v).size())
      return "ring of " + std::to_string(v) + " is not a closed fan of >= 3";
    std::vector<Index> sorted = ring;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
      return "ring of " + std::to_string(v) + " repeats a vertex";
  }
  auto has = [&](Index v, Index w) {
    auto ring = r.ring(v);
    return std::find(ring.begin(), ring.end(), w) != ring.end();
  };
  if (!has(vt, s.vs) || !has(vt, s.vl) || !has(vt, s.vr) || !has(s.vs, vt))
    return "vt is not connected to vs, vl, vr";
  return "";
}

/// Checks every property of a PM built from `input`: base is a tetrahedron (or the requested base
/// size), full expansion equals the input exactly, and the intermediate meshes are closed genus-0
/// manifolds (full check at `full_checks` evenly spaced steps, or every step when <= 0; the local
/// check after every step).
inline void expect_valid_pm(const Mesh& input, const ProgressiveMesh& pm, Index base_vertices = 4,
                            int full_checks = 0) {
  ASSERT_EQ(pm.n_base_vertices(), base_vertices);
  ASSERT_EQ(pm.base.n_faces(), 2 * base_vertices - 4);
  ASSERT_EQ(pm.n_vertices(), input.n_vertices());
  ASSERT_EQ(pm.n_faces(), input.n_faces());
  ASSERT_EQ(closed_genus0_problem(pm.base.faces, pm.base.n_faces(), base_vertices), "");
  if (base_vertices == 4) {
    // A proper tetrahedron: positive volume with the stored orientation.
    const auto& P = pm.base.positions;
    double vol = 0.0;
    for (const Face& t : pm.base.faces) vol += P[t[0]].dot(P[t[1]].cross(P[t[2]]));
    EXPECT_GT(vol, 0.0) << "base tetrahedron is flat or inside out";
  }
  PmRefiner r(pm);
  const Index n = pm.n_vsplits();
  const Index every = full_checks <= 0 ? 1 : std::max<Index>(1, n / full_checks);
  for (Index i = 0; i < n; ++i) {
    ASSERT_TRUE(r.refine());
    ASSERT_EQ(local_split_problem(r, pm.vsplits[i]), "") << "after vsplit " << i;
    if ((i + 1) % every == 0 || i + 1 == n) {
      ASSERT_EQ(closed_genus0_problem(r.faces(), r.n_faces(), r.n_vertices()), "")
          << "after vsplit " << i;
    }
  }
  EXPECT_FALSE(r.refine());
  Mesh full = expand_progressive_mesh(pm);
  ASSERT_EQ(full.faces.size(), input.faces.size());
  for (Index f = 0; f < input.n_faces(); ++f)
    ASSERT_EQ(full.faces[f], input.faces[f]) << "face " << f;
  ASSERT_EQ(full.positions.size(), input.positions.size());
  for (Index v = 0; v < input.n_vertices(); ++v)
    ASSERT_EQ(full.positions[v], input.positions[v]) << "vertex " << v;
  // Coarsening all the way gives the base back.
  while (r.coarsen()) {
  }
  ASSERT_EQ(r.n_vertices(), base_vertices);
  for (Index f = 0; f < pm.base.n_faces(); ++f) ASSERT_EQ(r.faces()[f], pm.base.faces[f]);
}

/// Minimal OBJ reader (v and f lines, 1-based or negative indices, polygons fan-split).
inline Mesh read_obj_for_test(const std::filesystem::path& path) {
  std::ifstream in(path);
  Mesh m;
  m.name = path.filename().string();
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    std::string tag;
    ss >> tag;
    if (tag == "v") {
      Vec3 p;
      ss >> p.x() >> p.y() >> p.z();
      m.positions.push_back(p);
    } else if (tag == "f") {
      std::vector<Index> poly;
      std::string tok;
      while (ss >> tok) {
        long idx = std::stol(tok.substr(0, tok.find('/')));
        poly.push_back(static_cast<Index>(idx < 0 ? m.n_vertices() + idx : idx - 1));
      }
      for (std::size_t k = 2; k < poly.size(); ++k)
        m.faces.push_back({poly[0], poly[k - 1], poly[k]});
    }
  }
  return m;
}

}  // namespace globe::test
