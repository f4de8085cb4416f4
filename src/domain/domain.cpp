// Domain polyhedra, the D → I unfolding formulas and the regular n-tessellations (§4.1).
#include "globe/domain/domain.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

#include "globe/core/error.h"

namespace globe {

namespace {

// Regular tetrahedron on the unit sphere; faces (0,1,2), (1,3,2), (1,0,3), (0,2,3) are CCW seen
// from outside and match the grid layout below.
const Vec3 kTetra[4] = {Vec3(1, 1, 1) / std::sqrt(3.0), Vec3(1, -1, -1) / std::sqrt(3.0),
                        Vec3(-1, 1, -1) / std::sqrt(3.0), Vec3(-1, -1, 1) / std::sqrt(3.0)};
// Tetra grid layout: a=(0,0) b=(n,0) c=(2n,0) d=(0,n) e=(n,n) f=(2n,n), with c ≡ a, f ≡ d.
// Face k has tetra vertices kTetraFace[k] at grid corners kTetraCorner[k] (in units of n).
const int kTetraFace[4][3] = {{0, 1, 2}, {1, 3, 2}, {1, 0, 3}, {0, 2, 3}};
const int kTetraCorner[4][3][2] = {{{0, 0}, {1, 0}, {0, 1}},
                                   {{1, 0}, {1, 1}, {0, 1}},
                                   {{1, 0}, {2, 0}, {1, 1}},
                                   {{2, 0}, {2, 1}, {1, 1}}};

void require_n(int n) {
  if (n < 1 || n > kMaxTessellation)
    throw_invalid_input("domain tessellation n = " + std::to_string(n) +
                        " is out of range; use 1 <= n <= " + std::to_string(kMaxTessellation));
}

int sgn(double v) {
  return v < 0 ? -1 : 1;
}

std::array<Vec2, 3> isometric_layout(const Vec3& a, const Vec3& b, const Vec3& c) {
  Vec3 e1 = b - a, e2 = c - a;
  double l1 = e1.norm();
  Vec3 x = e1 / l1;
  double px = e2.dot(x);
  double py = (e2 - px * x).norm();
  return {Vec2(0, 0), Vec2(l1, 0), Vec2(px, py)};
}

// Integer key of a lattice domain point: tetra = 4 vertex weights · n, octa = p · n, cube = p · n.
using Key = std::array<long long, 4>;
struct KeyHash {
  size_t operator()(const Key& k) const {
    size_t h = 1469598103934665603ull;
    for (long long v : k) h = (h ^ static_cast<size_t>(v + 100000)) * 1099511628211ull;
    return h;
  }
};

// The integer key and domain point of grid sample (chart, i, j).
Key sample_key(DomainType type, int n, int chart, int i, int j, Vec3* point) {
  Key key{0, 0, 0, 0};
  switch (type) {
    case DomainType::Tetrahedron: {
      int face;
      long long w[3];
      if (i <= n) {
        if (i + j <= n) {
          face = 0, w[0] = n - i - j, w[1] = i, w[2] = j;
        } else {
          face = 1, w[0] = n - j, w[1] = i + j - n, w[2] = n - i;
        }
      } else {
        int k = i - n;
        if (k + j <= n) {
          face = 2, w[0] = n - k - j, w[1] = k, w[2] = j;
        } else {
          face = 3, w[0] = n - j, w[1] = k + j - n, w[2] = n - k;
        }
      }
      Vec3 p = Vec3::Zero();
      for (int c = 0; c < 3; ++c) {
        key[kTetraFace[face][c]] += w[c];
        p += static_cast<double>(w[c]) * kTetra[kTetraFace[face][c]];
      }
      if (point) *point = p / n;
      break;
    }
    case DomainType::Octahedron:
    case DomainType::FlatOctahedron: {
      long long x = i - n, y = j - n;
      long long ax = std::llabs(x), ay = std::llabs(y);
      long long px, py, pz;
      if (ax + ay <= n) {
        px = x, py = y, pz = n - ax - ay;
      } else {
        px = (x < 0 ? -1 : 1) * (n - ay);
        py = (y < 0 ? -1 : 1) * (n - ax);
        pz = -(ax + ay - n);
      }
      key = {px, py, pz, 0};
      if (point) *point = Vec3(double(px), double(py), double(pz)) / n;
      break;
    }
    case DomainType::Cube: {
      Vec3 N, R, U;
      cube_chart_frame(chart, N, R, U);
      Vec3 p = double(n) * N + double(2 * i - n) * R + double(2 * j - n) * U;
      key = {std::llround(p.x()), std::llround(p.y()), std::llround(p.z()), 0};
      if (point) *point = p / n;
      break;
    }
  }
  return key;
}

}  // namespace

DomainType parse_domain_type(std::string_view name) {
  if (name == "tetra" || name == "tetrahedron") return DomainType::Tetrahedron;
  if (name == "octa" || name == "octahedron") return DomainType::Octahedron;
  if (name == "cube") return DomainType::Cube;
  if (name == "flat-octa" || name == "flat-octahedron") return DomainType::FlatOctahedron;
  throw_invalid_input("unknown domain '" + std::string(name) +
                      "'; use one of tetra, octa, cube, flat-octa");
}

std::string domain_name(DomainType type) {
  switch (type) {
    case DomainType::Tetrahedron:
      return "tetra";
    case DomainType::Octahedron:
      return "octa";
    case DomainType::Cube:
      return "cube";
    case DomainType::FlatOctahedron:
      return "flat-octa";
  }
  return "?";
}

void cube_chart_frame(int chart, Vec3& N, Vec3& R, Vec3& U) {
  if (chart < 0 || chart >= 6)
    throw_invalid_input("cube chart " + std::to_string(chart) + " out of range [0, 6)");
  int axis = chart / 2;
  double s = chart % 2 == 0 ? 1.0 : -1.0;
  N = Vec3::Zero();
  N[axis] = s;
  Vec3 e1 = Vec3::Unit((axis + 1) % 3), e2 = Vec3::Unit((axis + 2) % 3);
  if (s > 0) {
    R = e1, U = e2;
  } else {
    R = e2, U = e1;
  }
}

DomainPolyhedron domain_polyhedron(DomainType type, int cube_split) {
  DomainPolyhedron poly;
  poly.type = type;
  switch (type) {
    case DomainType::Tetrahedron:
      poly.vertices.assign(kTetra, kTetra + 4);
      for (auto& f : kTetraFace) poly.faces.push_back({f[0], f[1], f[2]});
      break;
    case DomainType::Octahedron:
    case DomainType::FlatOctahedron: {
      poly.vertices = {Vec3(1, 0, 0),  Vec3(-1, 0, 0), Vec3(0, 1, 0),
                       Vec3(0, -1, 0), Vec3(0, 0, 1),  Vec3(0, 0, -1)};
      for (int sz = 0; sz < 2; ++sz)
        for (int sy = 0; sy < 2; ++sy)
          for (int sx = 0; sx < 2; ++sx) {
            Index X = sx, Y = 2 + sy, Z = 4 + sz;
            int parity = (sx + sy + sz) % 2;  // odd number of negative signs → swap
            if (parity == 0)
              poly.faces.push_back({X, Y, Z});
            else
              poly.faces.push_back({Y, X, Z});
          }
      break;
    }
    case DomainType::Cube: {
      if (cube_split != 2 && cube_split != 4 && cube_split != 8)
        throw_invalid_input("cube_split = " + std::to_string(cube_split) + "; use 2, 4 or 8");
      std::map<std::array<int, 3>, Index> ids;
      auto vid = [&](const Vec3& p) {
        std::array<int, 3> k{int(std::lround(p.x())), int(std::lround(p.y())),
                             int(std::lround(p.z()))};
        auto it = ids.find(k);
        if (it != ids.end()) return it->second;
        Index id = static_cast<Index>(poly.vertices.size());
        poly.vertices.push_back(p);
        ids.emplace(k, id);
        return id;
      };
      for (int c = 0; c < 6; ++c) {
        Vec3 N, R, U;
        cube_chart_frame(c, N, R, U);
        Vec3 q[4] = {N - R - U, N + R - U, N + R + U, N - R + U};
        Index v[4];
        for (int k = 0; k < 4; ++k) v[k] = vid(q[k]);
        if (cube_split == 2) {
          poly.faces.push_back({v[0], v[1], v[2]});
          poly.faces.push_back({v[0], v[2], v[3]});
        } else {
          Index m = vid(N);
          for (int k = 0; k < 4; ++k) {
            Index a = v[k], b = v[(k + 1) % 4];
            if (cube_split == 4) {
              poly.faces.push_back({a, b, m});
            } else {
              Index e = vid((q[k] + q[(k + 1) % 4]) / 2);
              poly.faces.push_back({a, e, m});
              poly.faces.push_back({e, b, m});
            }
          }
        }
      }
      break;
    }
  }
  for (const Vec3& v : poly.vertices) poly.sphere_corners.push_back(v.normalized());
  for (const Face& f : poly.faces) {
    if (type == DomainType::FlatOctahedron) {
      // Place of the face in the unfolded square [-1, 1]^2 (isometric for the flat octahedron).
      std::array<Vec2, 3> l;
      for (int k = 0; k < 3; ++k) {
        const Vec3& p = poly.vertices[f[k]];
        Vec3 s = poly.vertices[f[0]] + poly.vertices[f[1]] + poly.vertices[f[2]];
        if (s.z() >= 0)
          l[k] = Vec2(p.x(), p.y());
        else if (p.z() < 0)
          l[k] = Vec2(sgn(s.x()), sgn(s.y()));
        else
          l[k] = Vec2(p.x(), p.y());
      }
      poly.layout.push_back(l);
    } else {
      poly.layout.push_back(
          isometric_layout(poly.vertices[f[0]], poly.vertices[f[1]], poly.vertices[f[2]]));
    }
  }
  return poly;
}

Index locate_on_polyhedron(const DomainPolyhedron& poly, const Vec3& p, Vec3& bary) {
  Index best = 0;
  double best_min = -1e300;
  Vec3 best_w = Vec3(1, 0, 0);
  for (Index f = 0; f < poly.n_faces(); ++f) {
    Mat3 M;
    M.col(0) = poly.vertices[poly.faces[f][0]];
    M.col(1) = poly.vertices[poly.faces[f][1]];
    M.col(2) = poly.vertices[poly.faces[f][2]];
    Vec3 w = M.inverse() * p;  // central projection of p onto the face plane, unnormalized
    double s = w.sum();
    if (s <= 0) continue;
    w /= s;
    double mn = w.minCoeff();
    if (mn > best_min) best_min = mn, best = f, best_w = w;
  }
  bary = best_w.cwiseMax(0.0);
  bary /= bary.sum();
  return best;
}

GridShape unfolded_grid_shape(DomainType type, int n) {
  require_n(n);
  switch (type) {
    case DomainType::Tetrahedron:
      return {2 * n, n + 1, 1};
    case DomainType::Octahedron:
    case DomainType::FlatOctahedron:
      return {2 * n + 1, 2 * n + 1, 1};
    case DomainType::Cube:
      return {n + 1, n + 1, 6};
  }
  return {};
}

Vec3 unfold_domain_point(DomainType type, int n, int chart, int i, int j) {
  GridShape g = unfolded_grid_shape(type, n);
  // The tetra accepts column 2n (the redundant copy of column 0).
  int wmax = type == DomainType::Tetrahedron ? g.width + 1 : g.width;
  if (chart < 0 || chart >= g.charts || i < 0 || i >= wmax || j < 0 || j >= g.height)
    throw_invalid_input("grid position (" + std::to_string(chart) + ", " + std::to_string(i) +
                        ", " + std::to_string(j) + ") is outside the " + domain_name(type) +
                        " grid for n = " + std::to_string(n));
  Vec3 p;
  sample_key(type, n, chart, i, j, &p);
  return p;
}

GridCoord domain_point_to_grid(DomainType type, int n, const Vec3& p) {
  GridCoord g;
  switch (type) {
    case DomainType::Tetrahedron: {
      double lambda[4];
      int zero = 0;
      for (int k = 0; k < 4; ++k) {
        lambda[k] = (1.0 + 3.0 * kTetra[k].dot(p)) / 4.0;
        if (lambda[k] < lambda[zero]) zero = k;
      }
      // The face not containing vertex `zero`.
      const int missing_vertex[4] = {3, 0, 2, 1};  // face f contains all vertices but this one
      int face = 0;
      for (int f = 0; f < 4; ++f)
        if (missing_vertex[f] == zero) face = f;
      double sum = 0, w[3];
      for (int c = 0; c < 3; ++c) sum += (w[c] = std::max(0.0, lambda[kTetraFace[face][c]]));
      for (int c = 0; c < 3; ++c) {
        g.x += w[c] / sum * kTetraCorner[face][c][0] * n;
        g.y += w[c] / sum * kTetraCorner[face][c][1] * n;
      }
      break;
    }
    case DomainType::Octahedron:
    case DomainType::FlatOctahedron: {
      Vec3 q = p / p.lpNorm<1>();
      double x, y;
      if (q.z() >= 0) {
        x = q.x(), y = q.y();
      } else {
        x = sgn(q.x()) * (1 - std::abs(q.y()));
        y = sgn(q.y()) * (1 - std::abs(q.x()));
      }
      g.x = (x + 1) * n, g.y = (y + 1) * n;
      break;
    }
    case DomainType::Cube: {
      int axis;
      p.cwiseAbs().maxCoeff(&axis);
      g.chart = 2 * axis + (p[axis] < 0 ? 1 : 0);
      Vec3 N, R, U;
      cube_chart_frame(g.chart, N, R, U);
      Vec3 q = p / std::abs(p[axis]);
      g.x = (q.dot(R) + 1) * 0.5 * n;
      g.y = (q.dot(U) + 1) * 0.5 * n;
      break;
    }
  }
  return g;
}

std::vector<Face> unfolded_grid_triangles(DomainType type, int n) {
  GridShape g = unfolded_grid_shape(type, n);
  std::vector<Face> tris;
  auto idx = [&](int c, int i, int j) {
    if (type == DomainType::Tetrahedron) i %= g.width;
    return static_cast<Index>((c * g.height + j) * g.width + i);
  };
  int cells_x = type == DomainType::Tetrahedron ? g.width : g.width - 1;
  for (int c = 0; c < g.charts; ++c)
    for (int j = 0; j + 1 < g.height; ++j)
      for (int i = 0; i < cells_x; ++i) {
        Index a = idx(c, i, j), b = idx(c, i + 1, j), d = idx(c, i + 1, j + 1),
              e = idx(c, i, j + 1);
        bool main_diagonal = false;  // a–d; otherwise b–e
        if (type == DomainType::Octahedron || type == DomainType::FlatOctahedron) {
          double cx = i + 0.5 - n, cy = j + 0.5 - n;
          main_diagonal = cx * cy < 0;
        } else if (type == DomainType::Cube) {
          double cx = i + 0.5 - 0.5 * n, cy = j + 0.5 - 0.5 * n;
          main_diagonal = cx * cy > 0;
        }
        if (main_diagonal) {
          tris.push_back({a, b, d});
          tris.push_back({a, d, e});
        } else {
          tris.push_back({a, b, e});
          tris.push_back({b, d, e});
        }
      }
  return tris;
}

DomainTessellation tessellate_domain(DomainType type, int n) {
  GridShape g = unfolded_grid_shape(type, n);
  DomainTessellation t;
  t.type = type;
  t.n = n;
  std::unordered_map<Key, Index, KeyHash> ids;
  std::vector<Vec2> grid_pos;
  t.grid_to_vertex.reserve(static_cast<size_t>(g.width) * g.height * g.charts);
  for (int c = 0; c < g.charts; ++c)
    for (int j = 0; j < g.height; ++j)
      for (int i = 0; i < g.width; ++i) {
        Vec3 p;
        Key k = sample_key(type, n, c, i, j, &p);
        auto [it, inserted] = ids.emplace(k, t.n_vertices());
        if (inserted) t.points.push_back(p);
        t.grid_to_vertex.push_back(it->second);
        grid_pos.push_back(Vec2(i, j));
      }
  std::vector<Face> st = unfolded_grid_triangles(type, n);
  t.triangles.reserve(st.size());
  t.layout.reserve(st.size());
  for (const Face& f : st) {
    Face v{t.grid_to_vertex[f[0]], t.grid_to_vertex[f[1]], t.grid_to_vertex[f[2]]};
    t.triangles.push_back(v);
    if (type == DomainType::FlatOctahedron) {
      // Isometric to the square: grid positions (with the wrap-free octa layout) scaled by 1/n.
      t.layout.push_back({grid_pos[f[0]] / n, grid_pos[f[1]] / n, grid_pos[f[2]] / n});
    } else {
      t.layout.push_back(isometric_layout(t.points[v[0]], t.points[v[1]], t.points[v[2]]));
    }
  }
  return t;
}

}  // namespace globe
