#include "globe/mesh/validate.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <queue>
#include <string>

#include "globe/core/error.h"
#include "globe/core/timer.h"
#include "globe/mesh/connectivity.h"
#include "mesh/detail/face_quality.h"

namespace globe {

namespace {

std::string list(const std::vector<Index>& v, std::size_t max_items = 6) {
  std::string s;
  for (std::size_t i = 0; i < v.size() && i < max_items; ++i)
    s += (i ? ", " : "") + std::to_string(v[i]);
  if (v.size() > max_items) s += ", ...";
  return s;
}

std::string plural(Index n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

/// Working copy: faces with their input face ids and an alive flag.
struct Work {
  Mesh mesh;                  // positions/attributes as input; faces being edited
  std::vector<Index> origin;  // #F: input face of each face
  std::vector<char> alive;    // #F
};

/// Mesh of the alive faces only (same vertex ids), and the map back to Work face ids.
Mesh alive_mesh(const Work& w, std::vector<Index>& ids) {
  Mesh m;
  m.name = w.mesh.name;
  m.positions = w.mesh.positions;
  ids.clear();
  for (std::size_t f = 0; f < w.mesh.faces.size(); ++f) {
    if (!w.alive[f]) continue;
    m.faces.push_back(w.mesh.faces[f]);
    ids.push_back(static_cast<Index>(f));
  }
  return m;
}

/// Per-face edge-connected component labels (0 = the component of the lowest face, ...).
std::vector<Index> face_components(const Mesh& m, const Connectivity& c) {
  const Index nf = m.n_faces();
  std::vector<Index> label(nf, -1);
  std::vector<Index> first(c.n_edges(), -1);
  // Faces through each edge: group halfedges by edge.
  std::vector<Index> offsets(c.n_edges() + 1, 0);
  for (Index h = 0; h < 3 * nf; ++h)
    if (c.halfedge_edge[h] >= 0) ++offsets[c.halfedge_edge[h] + 1];
  for (Index e = 0; e < c.n_edges(); ++e) offsets[e + 1] += offsets[e];
  std::vector<Index> edge_faces(offsets.back());
  std::vector<Index> fill(offsets.begin(), offsets.end() - 1);
  for (Index h = 0; h < 3 * nf; ++h)
    if (c.halfedge_edge[h] >= 0) edge_faces[fill[c.halfedge_edge[h]]++] = h / 3;
  Index next = 0;
  std::vector<Index> stack;
  for (Index f0 = 0; f0 < nf; ++f0) {
    if (label[f0] >= 0) continue;
    label[f0] = next;
    stack.push_back(f0);
    while (!stack.empty()) {
      Index f = stack.back();
      stack.pop_back();
      for (int k = 0; k < 3; ++k) {
        Index e = c.halfedge_edge[3 * f + k];
        if (e < 0) continue;
        for (Index i = offsets[e]; i < offsets[e + 1]; ++i) {
          Index g = edge_faces[i];
          if (label[g] < 0) {
            label[g] = next;
            stack.push_back(g);
          }
        }
      }
    }
    ++next;
  }
  return label;
}

bool sorted_contains(const std::vector<Index>& v, Index b, Index e, Index x) {
  return std::binary_search(v.begin() + b, v.begin() + e, x);
}

/// One pass of the degenerate repair; returns the number of operations done.
Index repair_pass(Work& w, Index& changed_faces) {
  Index ops = 0;
  const Index nf_all = static_cast<Index>(w.mesh.faces.size());
  // 1. faces with a repeated index and exact duplicates (same vertex set: keep the first).
  {
    std::vector<std::pair<std::array<Index, 3>, Index>> keys;
    for (Index f = 0; f < nf_all; ++f) {
      if (!w.alive[f]) continue;
      const Face& t = w.mesh.faces[f];
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
        w.alive[f] = 0;
        ++changed_faces;
        ++ops;
        continue;
      }
      std::array<Index, 3> k = t;
      std::sort(k.begin(), k.end());
      keys.emplace_back(k, f);
    }
    std::sort(keys.begin(), keys.end());
    for (std::size_t i = 1; i < keys.size(); ++i) {
      if (keys[i].first == keys[i - 1].first) {
        w.alive[keys[i].second] = 0;
        ++changed_faces;
        ++ops;
      }
    }
  }
  // 2. collapse near-zero-length edges of zero-area needles, flip the longest edge of caps.
  std::vector<Index> ids;
  Mesh m = alive_mesh(w, ids);
  if (m.faces.empty()) return ops;
  const Connectivity c = build_connectivity(m);
  std::vector<char> touched(m.positions.size(), 0);
  Index n_referenced = 0;
  for (Index v = 0; v < m.n_vertices(); ++v)
    if (c.vf_offsets[v + 1] > c.vf_offsets[v]) ++n_referenced;
  for (Index f = 0; f < m.n_faces(); ++f) {
    const Face t = m.faces[f];
    if (touched[t[0]] || touched[t[1]] || touched[t[2]]) continue;
    const auto q = detail::face_quality(m.positions[t[0]], m.positions[t[1]], m.positions[t[2]]);
    if (!q.zero_area) continue;
    double len[3];
    for (int k = 0; k < 3; ++k) len[k] = (m.positions[t[(k + 1) % 3]] - m.positions[t[k]]).norm();
    const int shortest = static_cast<int>(std::min_element(len, len + 3) - len);
    const int longest = static_cast<int>(std::max_element(len, len + 3) - len);
    const Index hs = 3 * f + shortest, hl = 3 * f + longest;
    if (len[shortest] <= 1e-6 * len[longest] && c.opposite[hs] >= 0 && n_referenced > 4) {
      // Needle: collapse v into u if the link condition holds (the only common neighbours of u
      // and v are the two vertices opposite the edge), which keeps the mesh a 2-manifold.
      const Index u = Connectivity::from(m, hs), v = Connectivity::to(m, hs);
      const Index o1 = Connectivity::to(m, Connectivity::next(hs));
      const Index o2 = Connectivity::to(m, Connectivity::next(c.opposite[hs]));
      Index common = 0;
      for (Index i = c.vv_offsets[u]; i < c.vv_offsets[u + 1]; ++i) {
        if (sorted_contains(c.vv_vertices, c.vv_offsets[v], c.vv_offsets[v + 1], c.vv_vertices[i]))
          ++common;
      }
      bool ok = common == 2 && o1 != o2;
      // Neither may be on a boundary while the edge is interior (would pinch the boundary).
      ok = ok && !c.is_boundary_halfedge(c.vertex_halfedge[u]) &&
           !c.is_boundary_halfedge(c.vertex_halfedge[v]);
      bool ring_touched = false;
      for (Index x : {u, v})
        for (Index i = c.vv_offsets[x]; i < c.vv_offsets[x + 1]; ++i)
          if (touched[c.vv_vertices[i]]) ring_touched = true;
      if (ok && !ring_touched) {
        for (Index i = c.vf_offsets[v]; i < c.vf_offsets[v + 1]; ++i) {
          Face& g = w.mesh.faces[ids[c.vf_faces[i]]];
          for (Index& x : g)
            if (x == v) x = u;
          ++changed_faces;
        }
        for (Index x : {u, v}) {
          touched[x] = 1;
          for (Index i = c.vv_offsets[x]; i < c.vv_offsets[x + 1]; ++i)
            touched[c.vv_vertices[i]] = 1;
        }
        ++ops;
      }
      continue;
    }
    // Cap (a vertex on the opposite edge): flip the longest edge (a, b) with the face across.
    const Index ho = c.opposite[hl];
    if (ho < 0) continue;
    const Index a = Connectivity::from(m, hl), b = Connectivity::to(m, hl);
    const Index cc = Connectivity::to(m, Connectivity::next(hl));
    const Index d = Connectivity::to(m, Connectivity::next(ho));
    if (cc == d || touched[d]) continue;
    if (sorted_contains(c.vv_vertices, c.vv_offsets[cc], c.vv_offsets[cc + 1], d)) continue;
    const Face f1{cc, a, d}, f2{cc, d, b};
    bool good = true;
    for (const Face& g : {f1, f2}) {
      if (detail::face_quality(m.positions[g[0]], m.positions[g[1]], m.positions[g[2]]).zero_area)
        good = false;
    }
    if (!good) continue;
    w.mesh.faces[ids[f]] = f1;
    w.mesh.faces[ids[Connectivity::face(ho)]] = f2;
    changed_faces += 2;
    for (Index x : {a, b, cc, d}) touched[x] = 1;
    ++ops;
  }
  return ops;
}

}  // namespace

PreparedMesh prepare_pipeline_input(const Mesh& input, const PipelineInputOptions& options) {
  Stopwatch timer;
  const std::string name = input.name.empty() ? std::string("mesh") : input.name;
  PreparedMesh out;
  if (input.faces.empty()) throw_invalid_input(name + ": no faces");
  for (Index v = 0; v < input.n_vertices(); ++v) {
    if (!input.positions[v].allFinite())
      throw_invalid_input(name + ": vertex " + std::to_string(v) +
                          " has a NaN or infinite coordinate");
  }
  Work w;
  w.mesh = input;
  w.mesh.name = name;
  w.origin.resize(input.faces.size());
  std::iota(w.origin.begin(), w.origin.end(), 0);
  w.alive.assign(input.faces.size(), 1);

  // Built once (it also range-checks the indices): the analysis and, when the entry changes
  // nothing, the orientation pass below read it.
  std::optional<Connectivity> input_connectivity = build_connectivity(w.mesh);
  MeshInfo info = analyze_mesh(w.mesh, *input_connectivity);

  auto current_info = [&]() {
    std::vector<Index> ids;
    return analyze_mesh(alive_mesh(w, ids));
  };

  // Degenerate / duplicate faces.
  if (options.repair_degenerate && (info.degenerate_faces > 0 || info.duplicate_faces > 0)) {
    const Index before = info.degenerate_faces + info.duplicate_faces;
    for (int pass = 0; pass < 20; ++pass) {
      if (repair_pass(w, out.repaired_faces) == 0) break;
    }
    info = current_info();
    const Index left = info.degenerate_faces + info.duplicate_faces;
    if (left > 0) {
      throw_invalid_input(name + ": " + plural(left, "degenerate face", "degenerate faces") +
                          " could not be repaired without breaking the manifold (of " +
                          std::to_string(before) + "); fix the mesh in a mesh editor");
    }
    out.notes.push_back("repaired " +
                        plural(before, "degenerate/duplicate face", "degenerate/duplicate faces") +
                        " (" + std::to_string(out.repaired_faces) + " faces removed or changed)");
  }

  // Several components.
  if (info.components > 1) {
    if (!options.largest_component) {
      throw_invalid_input(name + ": " + std::to_string(info.components) + " components (" +
                          list(info.component_sizes) +
                          " faces); spherical parametrization needs one connected surface: pass "
                          "--largest-component to keep the largest");
    }
    std::vector<Index> ids;
    const Mesh am = alive_mesh(w, ids);
    const std::vector<Index> label = face_components(am, build_connectivity(am));
    std::vector<Index> size(info.components, 0);
    for (Index l : label) ++size[l];
    const Index keep =
        static_cast<Index>(std::max_element(size.begin(), size.end()) - size.begin());
    for (std::size_t i = 0; i < label.size(); ++i) w.alive[ids[i]] = label[i] == keep;
    out.notes.push_back("kept the largest of " + std::to_string(info.components) + " components (" +
                        std::to_string(size[keep]) + " of " + std::to_string(am.n_faces()) +
                        " faces)");
    info = current_info();
  }

  if (info.degenerate_faces > 0 || info.duplicate_faces > 0) {
    std::string what;
    if (info.degenerate_faces > 0)
      what = plural(info.degenerate_faces, "degenerate face", "degenerate faces") +
             " (zero area or repeated vertex)";
    if (info.duplicate_faces > 0) {
      if (!what.empty()) what += " and ";
      what += plural(info.duplicate_faces, "duplicate face", "duplicate faces");
    }
    throw_invalid_input(name + ": " + what +
                        "; pass --repair-degenerate to remove or collapse them");
  }
  if (info.non_manifold_edges > 0 || info.non_manifold_vertices > 0) {
    std::string what;
    if (info.non_manifold_edges > 0) {
      what = plural(info.non_manifold_edges, "non-manifold edge", "non-manifold edges") +
             " (first between vertices " + std::to_string(info.non_manifold_edge_vertex_ids[0]) +
             " and " + std::to_string(info.non_manifold_edge_vertex_ids[1]) + ")";
    }
    if (info.non_manifold_vertices > 0) {
      if (!what.empty()) what += " and ";
      what += plural(info.non_manifold_vertices, "non-manifold vertex", "non-manifold vertices") +
              " (ids " + list(info.non_manifold_vertex_ids) + ")";
    }
    throw_invalid_input(name + ": not a 2-manifold: " + what +
                        "; split pinched vertices and remove extra faces on shared edges first");
  }
  if (info.boundary_loops > 0 && !options.allow_boundaries) {
    throw_invalid_input(name + ": " +
                        plural(info.boundary_loops, "boundary loop", "boundary loops") + " (" +
                        list(info.boundary_loop_lengths) +
                        " edges); spherical parametrization needs a closed surface: fill the "
                        "holes first (the holes support will accept such meshes)");
  }
  if (!info.genus.has_value()) {
    throw_invalid_input(
        name + ": Euler characteristic " + std::to_string(info.euler_characteristic) + " with " +
        std::to_string(info.boundary_loops) + " boundary loops is not a genus-0 surface");
  }
  if (*info.genus != 0) {
    throw_invalid_input(name + ": genus " + std::to_string(*info.genus) +
                        ": spherical parametrization needs genus 0 (cut the handles first)");
  }

  // Compact: alive faces, referenced vertices in input order.
  std::vector<Index> ids;
  Mesh m = alive_mesh(w, ids);
  const Index nv = input.n_vertices();
  std::vector<Index> new_id(nv, -1);
  for (const Face& t : m.faces)
    for (Index v : t) new_id[v] = 0;
  Mesh& r = out.mesh;
  r.name = input.name;
  for (Index v = 0; v < nv; ++v) {
    if (new_id[v] < 0) continue;
    new_id[v] = static_cast<Index>(out.vertex_map.size());
    out.vertex_map.push_back(v);
    r.positions.push_back(input.positions[v]);
    if (input.has_normals() && input.normals.size() == input.positions.size())
      r.normals.push_back(input.normals[v]);
    if (input.has_colors() && input.colors.size() == input.positions.size())
      r.colors.push_back(input.colors[v]);
    if (input.has_texcoords() && input.texcoords.size() == input.positions.size())
      r.texcoords.push_back(input.texcoords[v]);
  }
  const bool holes = input.hole_faces.size() == input.faces.size();
  for (std::size_t i = 0; i < m.faces.size(); ++i) {
    const Face& t = m.faces[i];
    r.faces.push_back({new_id[t[0]], new_id[t[1]], new_id[t[2]]});
    out.face_map.push_back(w.origin[ids[i]]);
    if (holes) r.hole_faces.push_back(input.hole_faces[w.origin[ids[i]]]);
  }
  const Index dropped = nv - static_cast<Index>(out.vertex_map.size());
  if (dropped > 0) {
    out.notes.push_back("dropped " +
                        plural(dropped, "unreferenced vertex", "unreferenced vertices"));
  }

  // Orientation: make it consistent (BFS over 2-face edges), then outward for closed meshes.
  {
    const bool as_input = r.faces == input.faces && r.positions == input.positions;
    const Connectivity c = as_input ? std::move(*input_connectivity) : build_connectivity(r);
    input_connectivity.reset();
    const Index nf = r.n_faces();
    std::vector<signed char> flip(nf, -1);
    std::queue<Index> queue;
    for (Index f0 = 0; f0 < nf; ++f0) {
      if (flip[f0] >= 0) continue;
      flip[f0] = 0;
      queue.push(f0);
      while (!queue.empty()) {
        const Index f = queue.front();
        queue.pop();
        for (int k = 0; k < 3; ++k) {
          const Index h = 3 * f + k, o = c.opposite[h];
          if (o < 0) continue;
          const bool same_direction = Connectivity::from(r, h) == Connectivity::from(r, o);
          const signed char want = static_cast<signed char>(flip[f] ^ (same_direction ? 1 : 0));
          const Index g = Connectivity::face(o);
          if (flip[g] < 0) {
            flip[g] = want;
            queue.push(g);
          } else if (flip[g] != want) {
            throw_invalid_input(name +
                                ": the surface is not orientable (e.g. a Moebius strip); "
                                "spherical parametrization needs an orientable surface");
          }
        }
      }
    }
    for (Index f = 0; f < nf; ++f) {
      if (flip[f]) {
        std::swap(r.faces[f][1], r.faces[f][2]);
        ++out.flipped_faces;
      }
    }
    if (info.boundary_loops == 0 && signed_volume(r) < 0.0) {
      for (Face& t : r.faces) std::swap(t[1], t[2]);
      out.notes.push_back("faces were oriented inward: flipped all faces to face outward");
      out.flipped_faces = nf - out.flipped_faces;
    } else if (out.flipped_faces > 0) {
      out.notes.push_back("re-oriented " + plural(out.flipped_faces, "face", "faces") +
                          " for a consistent orientation");
    }
  }
  // A mesh the entry left as it was (the common case: a valid file) was analysed at the start;
  // its topology is not built a second time.
  out.info = r.faces == input.faces && r.positions == input.positions ? info : analyze_mesh(r);
  out.seconds = timer.seconds();
  return out;
}

Mesh load_pipeline_input(const std::filesystem::path& path, const PipelineInputOptions& options,
                         std::vector<std::string>* notes) {
  ReadReport report;
  Mesh mesh = read_mesh(path, {}, &report);
  PreparedMesh prepared = prepare_pipeline_input(mesh, options);
  if (notes) {
    notes->insert(notes->end(), report.notes.begin(), report.notes.end());
    notes->insert(notes->end(), prepared.notes.begin(), prepared.notes.end());
  }
  return std::move(prepared.mesh);
}

}  // namespace globe
