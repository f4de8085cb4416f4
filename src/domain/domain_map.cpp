// D → S maps (§4.2): procedural triangle maps per domain face and stored optimized maps.
#include "globe/domain/domain_map.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>

#include "domain/embedded_domain_maps.h"
#include "globe/core/atomic_file.h"
#include "globe/core/error.h"

namespace globe {

struct DomainMap::Stored {
  int n = 0;
  DomainTessellation tess;
  std::vector<Vec3> sphere;               // #V
  std::vector<Face> grid_tris;            // sample-index triangles, same order as tess.triangles
  std::vector<std::array<Index, 3>> adj;  // neighbor across the edge opposite corner k
  int cells_x = 0;
  GridShape shape;

  // The tessellation triangle containing domain point p and its barycentrics.
  Index locate(DomainType type, const Vec3& p, Vec3& w) const {
    GridCoord g = domain_point_to_grid(type, n, p);
    int i = std::clamp(static_cast<int>(std::floor(g.x)), 0, cells_x - 1);
    int j = std::clamp(static_cast<int>(std::floor(g.y)), 0, shape.height - 2);
    double fx = g.x - i, fy = g.y - j;
    Index cell = (g.chart * (shape.height - 1) + j) * cells_x + i;
    int i1 = i + 1 == shape.width ? 0 : i + 1;  // tetra: the last cell wraps to column 0
    Index row0 = (g.chart * shape.height + j) * shape.width;
    Index a = row0 + i, b = row0 + i1, d = row0 + shape.width + i1, e = row0 + shape.width + i;
    Index best = 2 * cell;
    double best_min = -1e300;
    Vec3 best_w(1, 0, 0);
    for (int k = 0; k < 2; ++k) {
      const Face& f = grid_tris[2 * cell + k];
      Vec2 c[3];
      for (int m = 0; m < 3; ++m) {
        Index s = f[m];
        c[m] = s == a ? Vec2(0, 0) : s == b ? Vec2(1, 0) : s == d ? Vec2(1, 1) : Vec2(0, 1);
        (void)e;
      }
      Eigen::Matrix2d M;
      M.col(0) = c[1] - c[0], M.col(1) = c[2] - c[0];
      Eigen::Vector2d bc = M.inverse() * (Vec2(fx, fy) - c[0]);
      Vec3 wk(1 - bc[0] - bc[1], bc[0], bc[1]);
      if (wk.minCoeff() > best_min) best_min = wk.minCoeff(), best = 2 * cell + k, best_w = wk;
    }
    w = best_w;
    return best;
  }
};

namespace {

void check_cube_split(int s) {
  if (s != 2 && s != 4 && s != 8)
    throw_invalid_input("cube_split = " + std::to_string(s) + "; use 2, 4 or 8");
}

std::array<char, 4> kMagic = {'G', 'D', 'M', '1'};

// One parser for the .gdm bytes of a file and of the maps compiled into the library (the same
// numbers either way). `where` names the source in messages, `fix` says what to do.
std::vector<Vec3> parse_domain_map(std::string_view bytes, DomainType type,
                                   const std::string& where, const std::string& fix, int& n) {
  auto get32 = [&](size_t at) {
    std::int32_t v;
    std::memcpy(&v, bytes.data() + at, 4);
    return v;
  };
  const size_t header = 16;
  std::int32_t t = -1, nn = 0, nv = 0;
  if (bytes.size() >= header) t = get32(4), nn = get32(8), nv = get32(12);
  if (bytes.size() < header || std::memcmp(bytes.data(), kMagic.data(), 4) != 0 ||
      t != static_cast<int>(type) || nn < 1 || nn > 4096 || nv < 0)
    throw_io_error(where + ": not a stored " + domain_name(type) + " domain map (bad header); " +
                   fix);
  if (bytes.size() != header + 24 * static_cast<size_t>(nv))
    throw_io_error(where + ": " + std::to_string(bytes.size()) + " bytes where " +
                   std::to_string(nv) + " points take " +
                   std::to_string(header + 24 * static_cast<size_t>(nv)) + "; " + fix);
  std::vector<Vec3> pts(nv);
  for (size_t k = 0; k < pts.size(); ++k) {
    double d[3];
    std::memcpy(d, bytes.data() + header + 24 * k, 24);
    pts[k] = Vec3(d[0], d[1], d[2]);
  }
  n = nn;
  return pts;
}

std::shared_ptr<DomainMap::Stored> make_stored(const DomainTessellation& tess,
                                               std::vector<Vec3> sphere) {
  if (sphere.size() != tess.points.size())
    throw_invalid_input("stored domain map has " + std::to_string(sphere.size()) +
                        " sphere points for a tessellation of " +
                        std::to_string(tess.points.size()) + " vertices");
  auto s = std::make_shared<DomainMap::Stored>();
  s->n = tess.n;
  s->tess = tess;
  s->sphere = std::move(sphere);
  for (Vec3& v : s->sphere) v.normalize();
  s->grid_tris = unfolded_grid_triangles(tess.type, tess.n);
  s->shape = unfolded_grid_shape(tess.type, tess.n);
  s->cells_x = tess.type == DomainType::Tetrahedron ? s->shape.width : s->shape.width - 1;
  std::map<std::pair<Index, Index>, std::pair<Index, int>> edges;
  s->adj.assign(tess.triangles.size(), {-1, -1, -1});
  for (Index t = 0; t < static_cast<Index>(tess.triangles.size()); ++t)
    for (int k = 0; k < 3; ++k) {
      Index a = tess.triangles[t][(k + 1) % 3], b = tess.triangles[t][(k + 2) % 3];
      auto key = std::minmax(a, b);
      auto it = edges.find(key);
      if (it == edges.end()) {
        edges.emplace(key, std::make_pair(t, k));
      } else {
        s->adj[t][k] = it->second.first;
        s->adj[it->second.first][it->second.second] = t;
      }
    }
  return s;
}

}  // namespace

DomainMapKind parse_domain_map_kind(std::string_view name) {
  if (name == "optimized") return DomainMapKind::Optimized;
  try {
    return static_cast<DomainMapKind>(static_cast<int>(parse_triangle_map(name)) + 1);
  } catch (const Error&) {
    throw_invalid_input("unknown domain map '" + std::string(name) +
                        "'; use one of optimized, gnomonic, 2-slerp, arvo-turk, buss-fillmore, "
                        "area, subdivision");
  }
}

std::string domain_map_kind_name(DomainMapKind kind) {
  if (kind == DomainMapKind::Optimized) return "optimized";
  return triangle_map_name(static_cast<TriangleMap>(static_cast<int>(kind) - 1));
}

std::string_view embedded_domain_map(DomainType type) {
  return detail::embedded_domain_map(domain_name(type));
}

Vec3 project_to_domain(DomainType type, const Vec3& q) {
  switch (type) {
    case DomainType::Octahedron:
    case DomainType::FlatOctahedron:
      return q / q.lpNorm<1>();
    case DomainType::Cube:
      return q / q.lpNorm<Eigen::Infinity>();
    case DomainType::Tetrahedron: {
      DomainPolyhedron p = domain_polyhedron(type);
      double m = 0;
      for (const Vec3& v : p.vertices) m = std::max(m, -v.dot(q));
      return q / (3 * m);
    }
  }
  return q;
}

DomainMap::DomainMap(DomainType type, const DomainMapOptions& options)
    : type_(type), kind_(options.kind) {
  if (type == DomainType::Cube) check_cube_split(options.cube_split);
  if (kind_ == DomainMapKind::Optimized) {
    int n = 0;
    std::vector<Vec3> pts;
    if (!options.data_dir.empty()) {
      pts = read_domain_map_file(options.data_dir / (domain_name(type) + ".gdm"), type, n);
    } else {
      std::string_view bytes = embedded_domain_map(type);
      if (bytes.empty())
        throw_io_error("this globe was built without data/domain_maps/" + domain_name(type) +
                       ".gdm; run scripts/make-domain-maps (it rebuilds globe) or set "
                       "DomainMapOptions::data_dir");
      pts = parse_domain_map(bytes, type, "the embedded " + domain_name(type) + " domain map",
                             "rebuild globe from a checkout whose data/domain_maps is intact", n);
    }
    stored_ = make_stored(tessellate_domain(type, n), std::move(pts));
    return;
  }
  tmap_ = static_cast<TriangleMap>(static_cast<int>(kind_) - 1);
  poly_ = domain_polyhedron(type, options.cube_split);
  for (const Face& f : poly_.faces) {
    Mat3 M, S;
    for (int k = 0; k < 3; ++k)
      M.col(k) = poly_.vertices[f[k]], S.col(k) = poly_.sphere_corners[f[k]];
    inv_domain_.push_back(M.inverse());
    inv_sphere_.push_back(S.inverse());
  }
}

DomainMap::DomainMap(const DomainTessellation& tess, std::vector<Vec3> sphere_points)
    : type_(tess.type), kind_(DomainMapKind::Optimized) {
  stored_ = make_stored(tess, std::move(sphere_points));
}

int DomainMap::stored_n() const {
  return stored_ ? stored_->n : 0;
}

Vec3 DomainMap::to_sphere(const Vec3& p) const {
  if (stored_) {
    Vec3 w;
    Index t = stored_->locate(type_, p, w);
    const Face& f = stored_->tess.triangles[t];
    return (w[0] * stored_->sphere[f[0]] + w[1] * stored_->sphere[f[1]] +
            w[2] * stored_->sphere[f[2]])
        .normalized();
  }
  Index f = face_of(p);
  return to_sphere_on_face(f, p);
}

Index DomainMap::face_of(const Vec3& p) const {
  Index best = 0;
  double best_min = -1e300;
  for (Index f = 0; f < poly_.n_faces(); ++f) {
    Vec3 w = inv_domain_[f] * p;
    double s = w.sum();
    if (s <= 0) continue;
    w /= s;
    if (w.minCoeff() > best_min) best_min = w.minCoeff(), best = f;
  }
  return best;
}

Vec3 DomainMap::to_sphere_on_face(Index face, const Vec3& p) const {
  if (stored_) return to_sphere(p);
  Vec3 w = inv_domain_[face] * p;
  w = (w / w.sum()).cwiseMax(0.0);
  w /= w.sum();
  const Face& f = poly_.faces[face];
  return triangle_map_forward(tmap_, poly_.sphere_corners[f[0]], poly_.sphere_corners[f[1]],
                              poly_.sphere_corners[f[2]], w);
}

Vec3 DomainMap::to_domain(const Vec3& q_in) const {
  Vec3 q = q_in.normalized();
  if (stored_) {
    Vec3 w;
    Index t = stored_->locate(type_, project_to_domain(type_, q), w);
    const auto& tris = stored_->tess.triangles;
    const auto& S = stored_->sphere;
    for (size_t step = 0; step < 4 * tris.size() + 16; ++step) {
      const Face& f = tris[t];
      Mat3 M;
      M.col(0) = S[f[0]], M.col(1) = S[f[1]], M.col(2) = S[f[2]];
      w = M.partialPivLu().solve(q);
      w /= w.sum();
      int k;
      double mn = w.minCoeff(&k);
      if (mn >= -1e-12 || stored_->adj[t][k] < 0) break;
      t = stored_->adj[t][k];
    }
    const Face& f = tris[t];
    const auto& P = stored_->tess.points;
    return w[0] * P[f[0]] + w[1] * P[f[1]] + w[2] * P[f[2]];
  }
  Index best = 0;
  double best_min = -1e300;
  for (Index f = 0; f < poly_.n_faces(); ++f) {
    Vec3 w = inv_sphere_[f] * q;
    double s = w.sum();
    if (s <= 0) continue;
    w /= s;
    if (w.minCoeff() > best_min) best_min = w.minCoeff(), best = f;
  }
  const Face& f = poly_.faces[best];
  Vec3 w = triangle_map_inverse(tmap_, poly_.sphere_corners[f[0]], poly_.sphere_corners[f[1]],
                                poly_.sphere_corners[f[2]], q);
  return w[0] * poly_.vertices[f[0]] + w[1] * poly_.vertices[f[1]] + w[2] * poly_.vertices[f[2]];
}

std::vector<Vec3> map_tessellation(const DomainTessellation& tess, const DomainMap& map) {
  std::vector<Vec3> out(tess.points.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, out.size(), 256),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t v = r.begin(); v != r.end(); ++v)
                        out[v] = map.to_sphere(tess.points[v]);
                    });
  return out;
}

double stretch_efficiency_d2s(const DomainTessellation& tess,
                              const std::vector<Vec3>& sphere_points) {
  if (sphere_points.size() != tess.points.size())
    throw_invalid_input("stretch_efficiency_d2s: " + std::to_string(sphere_points.size()) +
                        " sphere points for " + std::to_string(tess.points.size()) + " vertices");
  double e = 0, as = 0, ad = 0;
  for (size_t t = 0; t < tess.triangles.size(); ++t) {
    const auto& L = tess.layout[t];
    const Face& f = tess.triangles[t];
    Eigen::Matrix2d Q;
    Q.col(0) = L[1] - L[0], Q.col(1) = L[2] - L[0];
    Eigen::Matrix<double, 3, 2> F;
    F.col(0) = sphere_points[f[1]] - sphere_points[f[0]];
    F.col(1) = sphere_points[f[2]] - sphere_points[f[0]];
    Eigen::Matrix<double, 3, 2> J = F * Q.inverse();
    double a_s = 0.5 * F.col(0).cross(F.col(1)).norm();
    e += 0.5 * J.squaredNorm() * a_s;
    as += a_s;
    ad += 0.5 * std::abs(Q.determinant());
  }
  return (as / ad) / (e / as);
}

double domain_map_efficiency(const DomainMap& map, int m) {
  DomainTessellation tess = tessellate_domain(map.type(), m);
  if (map.kind() == DomainMapKind::Optimized)
    return stretch_efficiency_d2s(tess, map_tessellation(tess, map));
  // Per polyhedron face: split vertices shared by triangles of different faces, so each triangle
  // is measured with its own face's map.
  std::vector<std::pair<Index, Index>> keys;  // (vertex, face)
  std::vector<Index> tri_face(tess.triangles.size());
  for (size_t t = 0; t < tess.triangles.size(); ++t) {
    const Face& f = tess.triangles[t];
    Vec3 c = (tess.points[f[0]] + tess.points[f[1]] + tess.points[f[2]]) / 3;
    tri_face[t] = map.face_of(c);
    for (Index v : f) keys.push_back({v, tri_face[t]});
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  std::vector<Vec3> values(keys.size());
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, keys.size(), 256), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t k = r.begin(); k != r.end(); ++k)
          values[k] = map.to_sphere_on_face(keys[k].second, tess.points[keys[k].first]);
      });
  DomainTessellation split = tess;
  split.points.clear();
  for (const auto& k : keys) split.points.push_back(tess.points[k.first]);
  for (size_t t = 0; t < tess.triangles.size(); ++t)
    for (Index& v : split.triangles[t])
      v = static_cast<Index>(
          std::lower_bound(keys.begin(), keys.end(), std::make_pair(v, tri_face[t])) -
          keys.begin());
  return stretch_efficiency_d2s(split, values);
}

void write_domain_map_file(const std::filesystem::path& path, DomainType type, int n,
                           const std::vector<Vec3>& sphere_points) {
  std::string buf(kMagic.begin(), kMagic.end());
  auto put32 = [&](std::int32_t v) { buf.append(reinterpret_cast<const char*>(&v), 4); };
  put32(static_cast<std::int32_t>(type));
  put32(n);
  put32(static_cast<std::int32_t>(sphere_points.size()));
  for (const Vec3& p : sphere_points)
    for (int k = 0; k < 3; ++k) {
      double d = p[k];
      buf.append(reinterpret_cast<const char*>(&d), 8);
    }
  write_string_atomically(path, buf);
}

std::vector<Vec3> read_domain_map_file(const std::filesystem::path& path, DomainType type, int& n) {
  const std::string fix =
      "regenerate it with `globe domains --make-maps DIR` (scripts/make-domain-maps for the "
      "shipped data/domain_maps)";
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw_io_error(path.string() + ": cannot open the stored " + domain_name(type) +
                   " domain map; " + fix);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw_io_error(path.string() + ": read error; " + fix);
  return parse_domain_map(bytes, type, path.string(), fix, n);
}

}  // namespace globe
