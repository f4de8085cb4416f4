#include "globe/mesh/holes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <queue>
#include <string>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

#include "globe/core/error.h"
#include "globe/core/timer.h"
#include "globe/mesh/connectivity.h"

namespace globe {
namespace {

constexpr double kSqrt3 = 1.7320508075688772;

std::uint64_t edge_key(Index a, Index b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

std::uint64_t directed_key(Index a, Index b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

std::string mesh_label(const Mesh& mesh) {
  return mesh.name.empty() ? "mesh" : mesh.name;
}

// 4√3·area / Σ edge²: 1 for an equilateral triangle, → 0 for needles and caps.
double shape_quality(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double twice_area = (b - a).cross(c - a).norm();
  const double s = (b - a).squaredNorm() + (c - b).squaredNorm() + (a - c).squaredNorm();
  if (!(s > 0.0) || !std::isfinite(twice_area)) return 0.0;
  return 2.0 * kSqrt3 * twice_area / s;
}

Vec3 unit_normal(const Vec3& a, const Vec3& b, const Vec3& c) {
  Vec3 n = (b - a).cross(c - a);
  const double len = n.norm();
  return len > 0.0 && std::isfinite(len) ? Vec3(n / len) : Vec3::Zero();
}

double angle_at(const Vec3& apex, const Vec3& p, const Vec3& q) {
  const Vec3 u = p - apex, v = q - apex;
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

double min_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  return std::min({angle_at(a, b, c), angle_at(b, c, a), angle_at(c, a, b)});
}

// Everything one loop's triangulation touches: the growing output mesh, the set of undirected
// edges among boundary and added vertices (to refuse diagonals that already exist), and the
// normals of the real faces across each boundary edge.
struct FillContext {
  Mesh& mesh;
  const HoleFillOptions& options;
  std::unordered_set<std::uint64_t>& edges;
  const std::unordered_map<std::uint64_t, Vec3>& across_normal;  // hole halfedge -> real normal
  HoleFillResult& result;

  bool has_edge(Index a, Index b) const { return edges.count(edge_key(a, b)) != 0; }

  void add_face(Index a, Index b, Index c) {
    mesh.faces.push_back({a, b, c});
    mesh.hole_faces.push_back(1);
    edges.insert(edge_key(a, b));
    edges.insert(edge_key(b, c));
    edges.insert(edge_key(c, a));
  }

  // Appends a vertex whose attributes are the average of `sources`' (normals renormalized,
  // `fallback_normal` if they cancel).
  Index add_vertex(const Vec3& position, const std::vector<Index>& sources,
                   const Vec3& fallback_normal) {
    const Index v = mesh.n_vertices();
    mesh.positions.push_back(position);
    const double w = sources.empty() ? 0.0 : 1.0 / static_cast<double>(sources.size());
    if (mesh.has_normals()) {
      Vec3 n = Vec3::Zero();
      for (Index s : sources) n += mesh.normals[s];
      mesh.normals.push_back(n.norm() > 1e-12 ? Vec3(n.normalized()) : fallback_normal);
    }
    if (mesh.has_colors()) {
      Vec3f c = Vec3f::Zero();
      for (Index s : sources) c += mesh.colors[s];
      mesh.colors.push_back(c * static_cast<float>(w));
    }
    if (mesh.has_texcoords()) {
      Vec2 t = Vec2::Zero();
      for (Index s : sources) t += mesh.texcoords[s];
      mesh.texcoords.push_back(t * w);
    }
    ++result.added_vertices;
    return v;
  }

  Vec3 across(Index from, Index to) const {
    auto it = across_normal.find(directed_key(from, to));
    return it == across_normal.end() ? Vec3::Zero() : it->second;
  }
};

// Closes the polygon `poly` (consecutive pairs are the halfedges the cap traverses; `edge_normals`
// are the normals of the faces across them) by a fan to one new vertex lifted off the centroid
// along the polygon's normal. Works for any polygon, including collinear and self-touching ones.
void fan_fill(FillContext& ctx, const std::vector<Index>& poly,
              const std::vector<Vec3>& edge_normals) {
  const std::vector<Vec3>& P = ctx.mesh.positions;
  const std::size_t m = poly.size();
  Vec3 centroid = Vec3::Zero(), newell = Vec3::Zero(), across_sum = Vec3::Zero();
  double perimeter = 0.0;
  for (std::size_t k = 0; k < m; ++k) {
    const Vec3& a = P[poly[k]];
    const Vec3& b = P[poly[(k + 1) % m]];
    centroid += a;
    newell += a.cross(b);
    const double len = (b - a).norm();
    perimeter += len;
    across_sum += len * edge_normals[k];
  }
  centroid /= static_cast<double>(m);
  Vec3 dir;
  if (newell.norm() > 1e-6 * perimeter * perimeter) {
    dir = newell.normalized();
  } else if (across_sum.norm() > 1e-9 * perimeter) {
    dir = across_sum.normalized();
  } else {
    // Collinear loop between faces whose normals cancel: any direction across the loop's line.
    Vec3 axis = (P[poly[m / 2]] - P[poly[0]]);
    if (axis.norm() == 0.0) axis = Vec3::UnitX();
    dir = axis.cross(std::abs(axis.x()) < 0.9 * axis.norm() ? Vec3::UnitX() : Vec3::UnitY());
    dir.normalize();
  }
  const double mean_edge = perimeter / static_cast<double>(m);
  double lift = 0.5 * mean_edge;
  for (int attempt = 0; attempt < 8; ++attempt, lift *= 4.0) {
    const Vec3 apex = centroid + lift * dir;
    bool ok = std::isfinite(apex.sum());
    for (std::size_t k = 0; ok && k < m; ++k)
      ok = shape_quality(P[poly[k]], P[poly[(k + 1) % m]], apex) >= ctx.options.min_shape;
    if (!ok) continue;
    const Index c = ctx.add_vertex(apex, poly, dir);
    for (std::size_t k = 0; k < m; ++k) ctx.add_face(poly[k], poly[(k + 1) % m], c);
    ++ctx.result.fan_fallbacks;
    return;
  }
  throw_numerical_error(mesh_label(ctx.mesh) + ": could not close a boundary loop of " +
                        std::to_string(m) + " edges without degenerate faces (loop length " +
                        std::to_string(perimeter) + "); please report this mesh");
}

// Priority-queue ear clipping of one simple loop (see the header for the score).
void ear_clip(FillContext& ctx, const BoundaryLoop& loop) {
  const std::vector<Vec3>& P = ctx.mesh.positions;
  const int n = static_cast<int>(loop.size());
  std::vector<int> prv(n), nxt(n), version(n, 0);
  std::vector<char> alive(n, 1);
  std::vector<Vec3> across(n);  // normal of the face across edge k -> nxt[k]
  for (int k = 0; k < n; ++k) {
    prv[k] = (k + n - 1) % n;
    nxt[k] = (k + 1) % n;
    across[k] = ctx.across(loop[k], loop[nxt[k]]);
  }
  int remaining = n;

  // Score of the ear at loop position i, or a negative value if it must not be clipped.
  auto score = [&](int i, Vec3* normal) {
    const int p = prv[i], q = nxt[i];
    if (ctx.has_edge(loop[p], loop[q])) return -1.0;
    const Vec3 &a = P[loop[p]], &b = P[loop[i]], &c = P[loop[q]];
    const double shape = shape_quality(a, b, c);
    if (!(shape >= ctx.options.min_shape)) return -1.0;
    const Vec3 nh = unit_normal(a, b, c);
    if (normal) *normal = nh;
    const double fold = std::min(nh.dot(across[p]), nh.dot(across[i]));
    return shape * (1.0 + fold) * 0.5;
  };

  using Entry = std::tuple<double, int, int>;  // score, -position (ties: lowest position), version
  std::priority_queue<Entry> heap;
  auto push = [&](int i) {
    const double s = score(i, nullptr);
    if (s >= 0.0) heap.emplace(s, -i, version[i]);
  };
  if (n > 3)
    for (int k = 0; k < n; ++k) push(k);

  while (remaining > 3) {
    if (heap.empty()) break;
    auto [s, neg_i, ver] = heap.top();
    heap.pop();
    const int i = -neg_i;
    if (!alive[i] || ver != version[i]) continue;
    Vec3 nh;
    if (score(i, &nh) < 0.0) continue;  // its diagonal became an edge meanwhile
    const int p = prv[i], q = nxt[i];
    ctx.add_face(loop[p], loop[i], loop[q]);
    alive[i] = 0;
    nxt[p] = q;
    prv[q] = p;
    across[p] = nh;
    ++version[p];
    ++version[q];
    --remaining;
    if (remaining > 3) {
      push(p);
      push(q);
    }
  }

  int start = 0;
  while (!alive[start]) ++start;
  if (remaining == 3) {
    const int a = start, b = nxt[a], c = nxt[b];
    if (shape_quality(P[loop[a]], P[loop[b]], P[loop[c]]) >= ctx.options.min_shape) {
      ctx.add_face(loop[a], loop[b], loop[c]);
      return;
    }
  }
  // No valid ear left (or a degenerate last triangle): fan what remains to a new vertex.
  std::vector<Index> poly;
  std::vector<Vec3> normals;
  int k = start;
  do {
    poly.push_back(loop[k]);
    normals.push_back(across[k]);
    k = nxt[k];
  } while (k != start);
  fan_fill(ctx, poly, normals);
}

// Liepa-style refinement of the cap made of faces [first_face, #F): split large triangles at their
// centroid and flip interior cap edges to Delaunay, so long loops get interior vertices.
void refine_cap(FillContext& ctx, const BoundaryLoop& loop, Index first_face) {
  Mesh& mesh = ctx.mesh;
  std::vector<Face>& F = mesh.faces;
  const double alpha = ctx.options.refine_density;
  const Index max_added = static_cast<Index>(
      std::ceil(ctx.options.max_refine_vertices_per_edge * static_cast<double>(loop.size())));

  // σ: local edge length scale; boundary vertices take the mean of their two loop edges.
  std::unordered_map<Index, double> sigma;
  const std::size_t n = loop.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Index a = loop[k], b = loop[(k + 1) % n], z = loop[(k + n - 1) % n];
    sigma[a] = 0.5 * ((mesh.positions[b] - mesh.positions[a]).norm() +
                      (mesh.positions[z] - mesh.positions[a]).norm());
  }
  // Cap faces not yet in `sigma` (a fan apex): the mean of its neighbours' σ.
  for (Index f = first_face; f < mesh.n_faces(); ++f)
    for (int c = 0; c < 3; ++c)
      if (!sigma.count(F[f][c])) {
        double sum = 0.0;
        int count = 0;
        for (int d = 0; d < 3; ++d)
          if (auto it = sigma.find(F[f][d]); it != sigma.end()) sum += it->second, ++count;
        sigma[F[f][c]] = count ? sum / count : 0.0;
      }

  // Undirected cap edge -> its (up to two) cap faces.
  std::unordered_map<std::uint64_t, std::array<Index, 2>> edge_faces;
  auto attach = [&](Index a, Index b, Index f) {
    auto [it, inserted] = edge_faces.try_emplace(edge_key(a, b), std::array<Index, 2>{f, -1});
    if (!inserted) it->second[1] = f;
  };
  auto replace = [&](Index a, Index b, Index from, Index to) {
    auto& pair = edge_faces.at(edge_key(a, b));
    if (pair[0] == from)
      pair[0] = to;
    else if (pair[1] == from)
      pair[1] = to;
  };
  for (Index f = first_face; f < mesh.n_faces(); ++f)
    for (int c = 0; c < 3; ++c) attach(F[f][c], F[f][(c + 1) % 3], f);

  auto third = [&](Index f, Index u, Index v) {  // vertex of f opposite edge u->v (f has u->v)
    for (int c = 0; c < 3; ++c)
      if (F[f][c] == u && F[f][(c + 1) % 3] == v) return F[f][(c + 2) % 3];
    return Index{-1};
  };

  // Flips edge (u, v) if it is not Delaunay; returns true if flipped.
  auto try_flip = [&](std::uint64_t key) {
    auto it = edge_faces.find(key);
    if (it == edge_faces.end() || it->second[1] < 0) return false;
    Index f1 = it->second[0], f2 = it->second[1];
    Index u = static_cast<Index>(key >> 32), v = static_cast<Index>(key & 0xffffffffu);
    Index w = third(f1, u, v);
    if (w < 0) {
      std::swap(u, v);
      w = third(f1, u, v);
    }
    const Index z = third(f2, v, u);
    if (w < 0 || z < 0 || w == z || ctx.has_edge(w, z)) return false;
    const auto& P = mesh.positions;
    if (angle_at(P[w], P[u], P[v]) + angle_at(P[z], P[v], P[u]) <= kPi + 1e-9) return false;
    // New faces (u, z, w) and (z, v, w): keep them well shaped and not folded onto each other.
    const double q_new = std::min(shape_quality(P[u], P[z], P[w]), shape_quality(P[z], P[v], P[w]));
    const double q_old = std::min(shape_quality(P[u], P[v], P[w]), shape_quality(P[v], P[u], P[z]));
    if (q_new < ctx.options.min_shape || q_new <= q_old) return false;
    if (unit_normal(P[u], P[z], P[w]).dot(unit_normal(P[z], P[v], P[w])) <= 0.0) return false;
    F[f1] = {u, z, w};
    F[f2] = {z, v, w};
    edge_faces.erase(it);
    ctx.edges.erase(key);
    edge_faces[edge_key(w, z)] = {f1, f2};
    ctx.edges.insert(edge_key(w, z));
    replace(u, z, f2, f1);
    replace(v, w, f1, f2);
    return true;
  };

  // Flips non-Delaunay cap edges from a work list (the four edges around a flip are revisited),
  // deterministic because the list is seeded in sorted order. Bounded: a flip strictly improves
  // the smaller shape quality of the pair, and a safety cap stops pathological cycling.
  std::vector<std::uint64_t> work;
  auto relax = [&](std::vector<std::uint64_t> seed) {
    std::sort(seed.begin(), seed.end());
    seed.erase(std::unique(seed.begin(), seed.end()), seed.end());
    work = std::move(seed);
    std::size_t budget = 50 * (work.size() + 16);
    while (!work.empty() && budget-- > 0) {
      const std::uint64_t key = work.back();
      work.pop_back();
      auto it = edge_faces.find(key);
      if (it == edge_faces.end() || it->second[1] < 0) continue;
      const Face before1 = F[it->second[0]], before2 = F[it->second[1]];
      if (!try_flip(key)) continue;
      for (const Face& t : {before1, before2})
        for (int c = 0; c < 3; ++c) {
          const std::uint64_t k = edge_key(t[c], t[(c + 1) % 3]);
          if (k != key) work.push_back(k);
        }
    }
  };
  auto all_cap_edges = [&] {
    std::vector<std::uint64_t> keys;
    keys.reserve(edge_faces.size());
    for (const auto& [key, faces] : edge_faces)
      if (faces[1] >= 0) keys.push_back(key);
    return keys;
  };

  relax(all_cap_edges());
  Index added = 0;
  for (int round = 0; round < 64 && added < max_added; ++round) {
    bool split = false;
    std::vector<std::uint64_t> touched;
    const Index end = mesh.n_faces();
    for (Index f = first_face; f < end && added < max_added; ++f) {
      const auto [a, b, c] = F[f];
      const auto& P = mesh.positions;
      const Vec3 centroid = (P[a] + P[b] + P[c]) / 3.0;
      const double sc = (sigma[a] + sigma[b] + sigma[c]) / 3.0;
      bool large = true;
      for (Index v : {a, b, c}) {
        const double d = alpha * (centroid - P[v]).norm();
        large = large && d > sc && d > sigma[v];
      }
      if (!large) continue;
      const Index f2 = mesh.n_faces(), f3 = f2 + 1;
      const Vec3 normal = unit_normal(P[a], P[b], P[c]);
      // The three new faces must stay non-degenerate (they do for a non-degenerate f).
      if (std::min({shape_quality(P[a], P[b], centroid), shape_quality(P[b], P[c], centroid),
                    shape_quality(P[c], P[a], centroid)}) < ctx.options.min_shape)
        continue;
      const Index x = ctx.add_vertex(centroid, {a, b, c}, normal);
      sigma[x] = sc;
      F[f] = {a, b, x};
      ctx.add_face(b, c, x);
      ctx.add_face(c, a, x);
      replace(b, c, f, f2);
      replace(c, a, f, f3);
      edge_faces[edge_key(a, x)] = {f, f3};
      edge_faces[edge_key(b, x)] = {f, f2};
      edge_faces[edge_key(c, x)] = {f2, f3};
      for (Index v : {a, b, c}) touched.push_back(edge_key(v, x));
      touched.insert(touched.end(), {edge_key(a, b), edge_key(b, c), edge_key(c, a)});
      ++added;
      split = true;
    }
    relax(std::move(touched));
    if (!split) break;
  }
}

}  // namespace

std::vector<BoundaryLoop> find_boundary_loops(const Mesh& mesh) {
  const Index nv = mesh.n_vertices();
  const std::string label = mesh_label(mesh);
  for (Index f = 0; f < mesh.n_faces(); ++f) {
    const Face& t = mesh.faces[f];
    for (int c = 0; c < 3; ++c) {
      const Index a = t[c], b = t[(c + 1) % 3];
      if (a < 0 || a >= nv)
        throw_invalid_input(label + ": face " + std::to_string(f) + " has vertex index " +
                            std::to_string(a) + " outside [0, " + std::to_string(nv) + ")");
      if (a == b)
        throw_invalid_input(label + ": face " + std::to_string(f) + " repeats vertex " +
                            std::to_string(a) + "; remove degenerate faces before filling holes");
    }
  }
  // Edges in (lo, hi) order from the topology core, so the examples are the smallest edges.
  const Connectivity c =
      build_connectivity(mesh, {.vertex_neighbours = false, .boundary_loops = false});
  std::vector<std::pair<Index, Index>> hole_he;  // halfedges the caps traverse: (from, to)
  std::size_t nonmanifold = 0, misoriented = 0;
  std::uint64_t example_nm = 0, example_mo = 0;
  std::vector<Index> edge_halfedge(c.edges.size(), -1);  // one halfedge of each edge
  for (Index h = 0; h < 3 * mesh.n_faces(); ++h) edge_halfedge[c.halfedge_edge[h]] = h;
  for (std::size_t e = 0; e < c.edges.size(); ++e) {
    const Index count = c.edge_face_count[e];
    const Index h = edge_halfedge[e];
    if (count == 1) {
      // The cap traverses the face's edge the other way.
      hole_he.emplace_back(Connectivity::to(mesh, h), Connectivity::from(mesh, h));
    } else if (count == 2) {
      if (Connectivity::from(mesh, c.opposite[h]) == Connectivity::from(mesh, h) &&
          misoriented++ == 0)
        example_mo = edge_key(c.edges[e][0], c.edges[e][1]);
    } else if (nonmanifold++ == 0) {
      example_nm = edge_key(c.edges[e][0], c.edges[e][1]);
    }
  }
  auto edge_name = [](std::uint64_t key) {
    return std::to_string(key >> 32) + "-" + std::to_string(key & 0xffffffffu);
  };
  if (nonmanifold)
    throw_invalid_input(label + ": " + std::to_string(nonmanifold) +
                        " non-manifold edges (used by more than two faces, e.g. edge " +
                        edge_name(example_nm) + "); repair the mesh before filling holes");
  if (misoriented)
    throw_invalid_input(label + ": " + std::to_string(misoriented) +
                        " edges traversed twice in the same direction (e.g. edge " +
                        edge_name(example_mo) +
                        "): faces are not consistently oriented; orient the mesh first");

  std::sort(hole_he.begin(), hole_he.end());
  std::vector<char> used(hole_he.size(), 0);
  auto next_unused = [&](Index from) -> std::ptrdiff_t {
    auto it = std::lower_bound(hole_he.begin(), hole_he.end(), std::make_pair(from, Index{-1}));
    for (; it != hole_he.end() && it->first == from; ++it)
      if (!used[it - hole_he.begin()]) return it - hole_he.begin();
    return -1;
  };

  std::vector<BoundaryLoop> loops;
  std::unordered_map<Index, std::size_t> position;  // vertex -> index in the current path
  std::vector<Index> path;
  for (std::size_t h0 = 0; h0 < hole_he.size(); ++h0) {
    if (used[h0]) continue;
    path.assign(1, hole_he[h0].first);
    position.clear();
    position[path[0]] = 0;
    Index cur = path[0];
    for (;;) {
      const std::ptrdiff_t h = next_unused(cur);
      if (h < 0) {
        if (path.size() == 1) break;
        throw_invalid_input(label + ": boundary chain through vertex " + std::to_string(cur) +
                            " does not close; the mesh is not a manifold");
      }
      used[h] = 1;
      const Index w = hole_he[h].second;
      if (auto it = position.find(w); it != position.end()) {
        // The walk came back to a vertex of the path: cut out that simple cycle.
        const std::size_t k = it->second;
        loops.emplace_back(path.begin() + static_cast<std::ptrdiff_t>(k), path.end());
        for (std::size_t j = k + 1; j < path.size(); ++j) position.erase(path[j]);
        path.resize(k + 1);
      } else {
        position[w] = path.size();
        path.push_back(w);
      }
      cur = w;
    }
  }
  return loops;
}

HoleFillResult fill_holes(const Mesh& mesh, const HoleFillOptions& options,
                          const Progress& progress) {
  Stopwatch watch;
  const std::string label = mesh_label(mesh);
  const std::size_t nv = mesh.positions.size(), nf = mesh.faces.size();
  if ((!mesh.normals.empty() && mesh.normals.size() != nv) ||
      (!mesh.colors.empty() && mesh.colors.size() != nv) ||
      (!mesh.texcoords.empty() && mesh.texcoords.size() != nv))
    throw_invalid_input(label + ": a per-vertex attribute array does not have #V = " +
                        std::to_string(nv) + " entries");
  if (!mesh.hole_faces.empty() && mesh.hole_faces.size() != nf)
    throw_invalid_input(label + ": hole_faces has " + std::to_string(mesh.hole_faces.size()) +
                        " entries, expected #F = " + std::to_string(nf));
  if (!(options.refine_density > 1.0) || !(options.min_shape >= 0.0) ||
      !(options.max_refine_vertices_per_edge >= 0.0))
    throw_invalid_input(
        "fill_holes: refine_density must be > 1, min_shape and "
        "max_refine_vertices_per_edge >= 0");

  report_progress(progress, "fill holes", 0.0);
  const std::vector<BoundaryLoop> loops = find_boundary_loops(mesh);

  HoleFillResult result;
  result.mesh = mesh;
  Mesh& out = result.mesh;
  out.hole_faces.resize(nf, 0);
  result.boundary_loops = static_cast<Index>(loops.size());
  for (const auto& loop : loops) result.loop_lengths.push_back(static_cast<Index>(loop.size()));
  if (loops.empty()) {
    report_progress(progress, "fill holes", 1.0);
    result.seconds = watch.seconds();
    return result;
  }

  // Existing edges among boundary vertices (only those can collide with a cap diagonal) and the
  // normal of the real face across every boundary edge.
  std::vector<char> on_boundary(nv, 0);
  for (const auto& loop : loops)
    for (Index v : loop) on_boundary[v] = 1;
  std::unordered_set<std::uint64_t> edges;
  std::unordered_map<std::uint64_t, Vec3> across_normal;
  for (const Face& t : mesh.faces)
    for (int c = 0; c < 3; ++c) {
      const Index a = t[c], b = t[(c + 1) % 3];
      if (!on_boundary[a] || !on_boundary[b]) continue;
      edges.insert(edge_key(a, b));
      // The cap traverses b->a where this face traverses a->b.
      across_normal[directed_key(b, a)] =
          unit_normal(mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]]);
    }

  FillContext ctx{out, options, edges, across_normal, result};
  for (std::size_t l = 0; l < loops.size(); ++l) {
    const Index first_face = out.n_faces();
    ear_clip(ctx, loops[l]);
    if (options.refine) refine_cap(ctx, loops[l], first_face);
    report_progress(progress, "fill holes", static_cast<double>(l + 1) / loops.size());
  }

  result.hole_faces = out.n_faces() - static_cast<Index>(nf);
  double smallest = kPi;
  for (Index f = static_cast<Index>(nf); f < out.n_faces(); ++f) {
    const Face& t = out.faces[f];
    smallest = std::min(smallest,
                        min_angle(out.positions[t[0]], out.positions[t[1]], out.positions[t[2]]));
  }
  result.min_hole_angle_deg = result.hole_faces ? smallest * 180.0 / kPi : 0.0;
  result.seconds = watch.seconds();
  return result;
}

}  // namespace globe
