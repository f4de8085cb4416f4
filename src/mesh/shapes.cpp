#include "globe/mesh/shapes.h"

#include <cmath>
#include <map>
#include <utility>

namespace globe::shapes {

namespace {

void normalize_positions(Mesh& m) {
  for (Vec3& p : m.positions) p.normalize();
}

}  // namespace

Mesh tetrahedron() {
  Mesh m;
  m.name = "tetrahedron";
  m.positions = {Vec3(1, 1, 1), Vec3(1, -1, -1), Vec3(-1, 1, -1), Vec3(-1, -1, 1)};
  normalize_positions(m);
  m.faces = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  return m;
}

Mesh octahedron() {
  Mesh m;
  m.name = "octahedron";
  m.positions = {Vec3(1, 0, 0),  Vec3(-1, 0, 0), Vec3(0, 1, 0),
                 Vec3(0, -1, 0), Vec3(0, 0, 1),  Vec3(0, 0, -1)};
  m.faces = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
             {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  return m;
}

Mesh cube() {
  Mesh m;
  m.name = "cube";
  for (int i = 0; i < 8; ++i)
    m.positions.emplace_back((i & 1) ? 1 : -1, (i & 2) ? 1 : -1, (i & 4) ? 1 : -1);
  normalize_positions(m);
  // Quads CCW seen from outside, split along their 0-2 diagonal.
  const Quad quads[6] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                         {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const Quad& q : quads) {
    m.faces.push_back({q[0], q[1], q[2]});
    m.faces.push_back({q[0], q[2], q[3]});
  }
  return m;
}

Mesh icosahedron() {
  Mesh m;
  m.name = "icosahedron";
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  m.positions = {Vec3(-1, t, 0), Vec3(1, t, 0), Vec3(-1, -t, 0), Vec3(1, -t, 0),
                 Vec3(0, -1, t), Vec3(0, 1, t), Vec3(0, -1, -t), Vec3(0, 1, -t),
                 Vec3(t, 0, -1), Vec3(t, 0, 1), Vec3(-t, 0, -1), Vec3(-t, 0, 1)};
  normalize_positions(m);
  m.faces = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
             {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
             {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  return m;
}

Mesh icosphere(int levels) {
  Mesh m = icosahedron();
  m.name = "icosphere(" + std::to_string(levels) + ")";
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<Index, Index>, Index> midpoint;
    auto mid = [&](Index a, Index b) {
      auto key = std::minmax(a, b);
      auto [it, inserted] = midpoint.try_emplace(key, m.n_vertices());
      if (inserted) m.positions.push_back((m.positions[a] + m.positions[b]).normalized());
      return it->second;
    };
    std::vector<Face> faces;
    faces.reserve(m.faces.size() * 4);
    for (const Face& f : m.faces) {
      Index ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      faces.push_back({f[0], ab, ca});
      faces.push_back({f[1], bc, ab});
      faces.push_back({f[2], ca, bc});
      faces.push_back({ab, bc, ca});
    }
    m.faces = std::move(faces);
  }
  return m;
}

Mesh uv_sphere(int rings, int segments) {
  Mesh m;
  m.name = "uv_sphere";
  m.positions.emplace_back(0, 0, 1);
  for (int r = 1; r < rings; ++r) {
    double theta = kPi * r / rings;
    for (int s = 0; s < segments; ++s) {
      double phi = 2.0 * kPi * s / segments;
      m.positions.emplace_back(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                               std::cos(theta));
    }
  }
  m.positions.emplace_back(0, 0, -1);
  const Index south = m.n_vertices() - 1;
  auto ring_vertex = [&](int r, int s) { return 1 + (r - 1) * segments + (s % segments); };
  for (int s = 0; s < segments; ++s)
    m.faces.push_back({0, ring_vertex(1, s), ring_vertex(1, s + 1)});
  for (int r = 1; r + 1 < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      Index a = ring_vertex(r, s), b = ring_vertex(r + 1, s), c = ring_vertex(r + 1, s + 1),
            d = ring_vertex(r, s + 1);
      m.faces.push_back({a, b, c});
      m.faces.push_back({a, c, d});
    }
  }
  for (int s = 0; s < segments; ++s)
    m.faces.push_back({south, ring_vertex(rings - 1, s + 1), ring_vertex(rings - 1, s)});
  return m;
}

Mesh torus(int major_segments, int minor_segments, double R, double r) {
  Mesh m;
  m.name = "torus";
  for (int i = 0; i < major_segments; ++i) {
    double u = 2.0 * kPi * i / major_segments;
    for (int j = 0; j < minor_segments; ++j) {
      double v = 2.0 * kPi * j / minor_segments;
      m.positions.emplace_back((R + r * std::cos(v)) * std::cos(u),
                               (R + r * std::cos(v)) * std::sin(u), r * std::sin(v));
    }
  }
  auto id = [&](int i, int j) {
    return (i % major_segments) * minor_segments + (j % minor_segments);
  };
  for (int i = 0; i < major_segments; ++i) {
    for (int j = 0; j < minor_segments; ++j) {
      Index a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      m.faces.push_back({a, b, c});
      m.faces.push_back({a, c, d});
    }
  }
  return m;
}

Mesh open_cone(int segments) {
  Mesh m;
  m.name = "open_cone";
  m.positions.emplace_back(0, 0, 1);
  for (int s = 0; s < segments; ++s) {
    double phi = 2.0 * kPi * s / segments;
    m.positions.emplace_back(std::cos(phi), std::sin(phi), 0);
  }
  for (int s = 0; s < segments; ++s) m.faces.push_back({0, 1 + s, 1 + (s + 1) % segments});
  return m;
}

}  // namespace globe::shapes
