#include "support/procedural_bad_meshes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "globe/mesh/shapes.h"

namespace globe::test {
namespace {

double angle_at(const Vec3& apex, const Vec3& p, const Vec3& q) {
  const Vec3 u = p - apex, v = q - apex;
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

double degrees(double radians) {
  return radians * 180.0 / kPi;
}

// Index of the face containing the directed edge a->b, or -1.
Index face_with(const Mesh& mesh, Index a, Index b, int* corner) {
  for (Index f = 0; f < mesh.n_faces(); ++f)
    for (int c = 0; c < 3; ++c)
      if (mesh.faces[f][c] == a && mesh.faces[f][(c + 1) % 3] == b) {
        *corner = c;
        return f;
      }
  return -1;
}

Index add_vertex(Mesh& mesh, const Vec3& p) {
  mesh.positions.push_back(p);
  return mesh.n_vertices() - 1;
}

// Distinct edges (first corner edge of evenly spaced faces), deterministic.
std::vector<std::pair<Index, Index>> spread_edges(const Mesh& mesh, int count) {
  std::vector<std::pair<Index, Index>> edges;
  const Index step = std::max<Index>(1, mesh.n_faces() / std::max(1, count));
  for (Index f = 0; f < mesh.n_faces() && static_cast<int>(edges.size()) < count; f += step)
    edges.emplace_back(mesh.faces[f][0], mesh.faces[f][1]);
  return edges;
}

}  // namespace

Index split_edge(Mesh& mesh, Index a, Index b, double t) {
  int ca = 0, cb = 0;
  const Index f1 = face_with(mesh, a, b, &ca), f2 = face_with(mesh, b, a, &cb);
  if (f1 < 0 || f2 < 0) throw std::invalid_argument("split_edge: not an interior edge");
  const Index c = mesh.faces[f1][(ca + 2) % 3], d = mesh.faces[f2][(cb + 2) % 3];
  const Index m = add_vertex(mesh, mesh.positions[a] + t * (mesh.positions[b] - mesh.positions[a]));
  mesh.faces[f1] = {a, m, c};
  mesh.faces.push_back({m, b, c});
  mesh.faces[f2] = {b, m, d};
  mesh.faces.push_back({m, a, d});
  return m;
}

Index split_face(Mesh& mesh, Index f, double wa, double wb, double wc) {
  const auto [a, b, c] = mesh.faces[f];
  const Vec3& P0 = mesh.positions[a];
  const Vec3& P1 = mesh.positions[b];
  const Vec3& P2 = mesh.positions[c];
  const Index x = add_vertex(mesh, wa * P0 + wb * P1 + wc * P2);
  mesh.faces[f] = {a, b, x};
  mesh.faces.push_back({b, c, x});
  mesh.faces.push_back({c, a, x});
  return x;
}

double smallest_angle_deg(const Mesh& mesh) {
  double smallest = kPi;
  for (const Face& t : mesh.faces) {
    const Vec3 &a = mesh.positions[t[0]], &b = mesh.positions[t[1]], &c = mesh.positions[t[2]];
    smallest = std::min({smallest, angle_at(a, b, c), angle_at(b, c, a), angle_at(c, a, b)});
  }
  return degrees(smallest);
}

namespace {

void apply_needles(Mesh& mesh, double min_angle_deg, int count) {
  for (auto [a, b] : spread_edges(mesh, count)) {
    int ca = 0;
    const Index f = face_with(mesh, a, b, &ca);
    if (f < 0) continue;  // an earlier split replaced this edge
    const Vec3 pa = mesh.positions[a], pb = mesh.positions[b];
    const Vec3 pc = mesh.positions[mesh.faces[f][(ca + 2) % 3]];
    // Bisect t so that the angle at c of (a, a + t(b - a), c) equals the target.
    double lo = 0.0, hi = 0.5;
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (degrees(angle_at(pc, pa, pa + mid * (pb - pa))) < min_angle_deg)
        lo = mid;
      else
        hi = mid;
    }
    split_edge(mesh, a, b, 0.5 * (lo + hi));
  }
}

// Barycentric coordinates of p (in the plane of the triangle) with respect to (a, b, c).
std::array<double, 3> barycentric(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 v0 = b - a, v1 = c - a, v2 = p - a;
  const double d00 = v0.dot(v0), d01 = v0.dot(v1), d11 = v1.dot(v1);
  const double d20 = v2.dot(v0), d21 = v2.dot(v1);
  const double denom = d00 * d11 - d01 * d01;
  const double v = (d11 * d20 - d01 * d21) / denom, w = (d00 * d21 - d01 * d20) / denom;
  return {1.0 - v - w, v, w};
}

void apply_caps(Mesh& mesh, double min_angle_deg, int count) {
  const Index n = mesh.n_faces();
  const Index step = std::max<Index>(1, n / std::max(1, count));
  for (Index f = step / 2, made = 0; f < n && made < count; f += step, ++made) {
    const auto [a, b, c] = mesh.faces[f];
    const Vec3 pa = mesh.positions[a], pb = mesh.positions[b], pc = mesh.positions[c];
    // x sits above the midpoint of (a, b) at height h toward c: the angles of (a, b, x) at a and
    // b are atan(2h / |ab|), the one at x is close to 180 degrees.
    const Vec3 mid = 0.5 * (pa + pb);
    const Vec3 ab = (pb - pa).normalized();
    const Vec3 up = ((pc - mid) - (pc - mid).dot(ab) * ab).normalized();
    const double h = std::tan(min_angle_deg * kPi / 180.0) * 0.5 * (pb - pa).norm();
    const auto w = barycentric(mid + h * up, pa, pb, pc);
    split_face(mesh, f, w[0], w[1], w[2]);
  }
}

void apply_face_splits(Mesh& mesh, int count, double wa, double wb, double wc, Index offset) {
  const Index n = mesh.n_faces();
  const Index step = std::max<Index>(1, n / std::max(1, count));
  for (Index f = offset % step, made = 0; f < n && made < count; f += step, ++made)
    split_face(mesh, f, wa, wb, wc);
}

}  // namespace

Mesh needle_mesh(double min_angle_deg, int count, int levels) {
  Mesh mesh = shapes::icosphere(levels);
  mesh.name = "needles";
  apply_needles(mesh, min_angle_deg, count);
  return mesh;
}

Mesh cap_mesh(double min_angle_deg, int count, int levels) {
  Mesh mesh = shapes::icosphere(levels);
  mesh.name = "caps";
  apply_caps(mesh, min_angle_deg, count);
  return mesh;
}

Mesh near_duplicate_mesh(double relative_distance, int count, int levels) {
  Mesh mesh = shapes::icosphere(levels);
  mesh.name = "near-duplicates";
  apply_face_splits(mesh, count, 1.0 - 2.0 * relative_distance, relative_distance,
                    relative_distance, 0);
  return mesh;
}

Mesh valence3_mesh(int count, int levels) {
  Mesh mesh = shapes::icosphere(levels);
  mesh.name = "valence-3";
  apply_face_splits(mesh, count, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0, 0);
  return mesh;
}

Mesh high_valence_mesh(int valence, int rings) {
  Mesh mesh = shapes::uv_sphere(rings, valence);
  mesh.name = "valence-" + std::to_string(valence);
  return mesh;
}

Mesh sliver_soup_mesh(double min_angle_deg, int valence) {
  Mesh mesh = shapes::icosphere(3);
  apply_needles(mesh, min_angle_deg, 12);
  apply_caps(mesh, min_angle_deg, 12);
  apply_face_splits(mesh, 10, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0, 5);
  apply_face_splits(mesh, 10, 1.0 - 2e-9, 1e-9, 1e-9, 11);
  const Index n = mesh.n_faces();
  // A vertex of valence `valence`: split a face at its centroid, then keep splitting the longest
  // edge opposite the new vertex (each split adds one neighbour).
  const Index x = split_face(mesh, n / 2, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0);
  for (int v = 3; v < valence; ++v) {
    Index best_a = -1, best_b = -1;
    double best = -1.0;
    for (const Face& t : mesh.faces)
      for (int c = 0; c < 3; ++c)
        if (t[c] == x) {
          const Index a = t[(c + 1) % 3], b = t[(c + 2) % 3];
          const double len = (mesh.positions[a] - mesh.positions[b]).squaredNorm();
          if (len > best) best = len, best_a = a, best_b = b;
        }
    split_edge(mesh, best_a, best_b, 0.5);
  }
  mesh.name = "sliver-soup";
  return mesh;
}

Mesh remove_faces(const Mesh& in, const std::function<bool(const Vec3&, const Face&)>& drop) {
  Mesh out;
  out.name = in.name + "-open";
  std::vector<Index> remap(in.n_vertices(), -1);
  for (const Face& t : in.faces) {
    const Vec3 c = (in.positions[t[0]] + in.positions[t[1]] + in.positions[t[2]]) / 3.0;
    if (drop(c, t)) continue;
    Face g;
    for (int k = 0; k < 3; ++k) {
      if (remap[t[k]] < 0) {
        remap[t[k]] = out.n_vertices();
        out.positions.push_back(in.positions[t[k]]);
      }
      g[k] = remap[t[k]];
    }
    out.faces.push_back(g);
  }
  return out;
}

Mesh icosphere_with_holes(int levels, const std::function<bool(const Vec3&)>& cut) {
  return remove_faces(shapes::icosphere(levels), [&](const Vec3& centroid, const Face&) {
    return cut(centroid.normalized());
  });
}

}  // namespace globe::test
