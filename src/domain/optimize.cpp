// Stretch-optimized D → S maps (§4.2). A focused version of the §3.5 optimizer for the D → S
// direction integrated over the sphere: per triangle E_t = ½|J_t|²_F A_S(t), with J_t the
// planar-approximation Jacobian from the domain layout to the chord triangle. Vertices move one at
// a time by the shared embedding-preserving vertex optimizer (sphere/detail/relax_moves.h; its
// gradient move: along the projected negative gradient with an adaptive step per vertex), which
// accepts a move only if it lowers the star's energy and keeps every incident spherical triangle
// positively oriented, so the map stays an embedding.
// Coarse to fine: optimize at n0, evaluate that map on the 2·n0-tessellation, optimize, ...
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "globe/core/error.h"
#include "globe/core/spherical.h"
#include "globe/core/timer.h"
#include "globe/domain/domain_map.h"
#include "sphere/detail/relax_moves.h"

namespace globe {

namespace {

struct TriMetric {
  double w00, w01, w11;  // (Q^-1)(Q^-1)^T: |J|² = w00|f1|² + 2 w01 f1·f2 + w11|f2|²
};

struct Level {
  const DomainTessellation* tess;
  std::vector<TriMetric> metric;
  std::vector<Index> vt_offset, vt;  // vertex → incident triangles (CSR)
  std::vector<std::uint8_t> fixed;
};

// The energy uses the spherical rather than the chord area (spherical_triangle_area = 2 atan2(N,
// D), N = a·(b×c), D = 1 + a·b + b·c + c·a; its gradient below): with the chord area, large "cap"
// triangles look cheap and the optimizer runs into them (§3.4).
double tri_energy(const TriMetric& m, const Vec3& s0, const Vec3& s1, const Vec3& s2) {
  Vec3 f1 = s1 - s0, f2 = s2 - s0;
  double S = m.w00 * f1.squaredNorm() + 2 * m.w01 * f1.dot(f2) + m.w11 * f2.squaredNorm();
  return 0.5 * S * spherical_triangle_area(s0, s1, s2);
}

// Gradient of tri_energy with respect to corner `k` (0, 1, 2).
Vec3 tri_gradient(const TriMetric& m, const Vec3& s0, const Vec3& s1, const Vec3& s2, int k) {
  Vec3 f1 = s1 - s0, f2 = s2 - s0;
  double S = m.w00 * f1.squaredNorm() + 2 * m.w01 * f1.dot(f2) + m.w11 * f2.squaredNorm();
  double A = spherical_triangle_area(s0, s1, s2);
  Vec3 dS1 = 2 * (m.w00 * f1 + m.w01 * f2), dS2 = 2 * (m.w01 * f1 + m.w11 * f2);
  double N = s0.dot(s1.cross(s2)), D = 1.0 + s0.dot(s1) + s1.dot(s2) + s2.dot(s0);
  double k2 = 2.0 / (N * N + D * D);
  const Vec3& a = k == 0 ? s0 : k == 1 ? s1 : s2;
  const Vec3& b = k == 0 ? s1 : k == 1 ? s2 : s0;
  const Vec3& c = k == 0 ? s2 : k == 1 ? s0 : s1;
  (void)a;
  Vec3 dA = k2 * (D * b.cross(c) - N * (b + c));
  Vec3 dS = k == 1 ? dS1 : k == 2 ? dS2 : Vec3(-(dS1 + dS2));
  return 0.5 * (A * dS + S * dA);
}

Level make_level(const DomainTessellation& tess) {
  Level L;
  L.tess = &tess;
  for (const auto& q : tess.layout) {
    Eigen::Matrix2d Q;
    Q.col(0) = q[1] - q[0], Q.col(1) = q[2] - q[0];
    Eigen::Matrix2d M = Q.inverse();
    Eigen::Matrix2d W = M * M.transpose();
    L.metric.push_back({W(0, 0), W(0, 1), W(1, 1)});
  }
  Index nv = tess.n_vertices();
  L.vt_offset.assign(nv + 1, 0);
  for (const Face& f : tess.triangles)
    for (Index v : f) ++L.vt_offset[v + 1];
  for (Index v = 0; v < nv; ++v) L.vt_offset[v + 1] += L.vt_offset[v];
  L.vt.resize(L.vt_offset[nv]);
  std::vector<Index> fill(L.vt_offset.begin(), L.vt_offset.end() - 1);
  for (Index t = 0; t < static_cast<Index>(tess.triangles.size()); ++t)
    for (Index v : tess.triangles[t]) L.vt[fill[v]++] = t;
  // Domain vertices (the polyhedron corners) stay where the gnomonic map puts them.
  DomainPolyhedron poly = domain_polyhedron(tess.type, 4);
  L.fixed.assign(nv, 0);
  int corners = tess.type == DomainType::Tetrahedron ? 4 : tess.type == DomainType::Cube ? 8 : 6;
  for (Index v = 0; v < nv; ++v)
    for (int c = 0; c < corners && c < static_cast<int>(poly.vertices.size()); ++c)
      if ((tess.points[v] - poly.vertices[c]).norm() < 1e-12) L.fixed[v] = 1;
  return L;
}

// The star of one domain vertex for the shared vertex optimizer (sphere/detail/relax_moves.h):
// its incident triangles, corners in the triangle's own order (the layout metric depends on it).
class DomainStar {
 public:
  DomainStar(const Level& L, const std::vector<Vec3>& S, Index v) : L_(L), S_(S), v_(v) {}

  bool empty() const { return L_.vt_offset[v_] == L_.vt_offset[v_ + 1]; }
  double energy(const Vec3& p) const {
    double e = 0;
    for (Index k = L_.vt_offset[v_]; k < L_.vt_offset[v_ + 1]; ++k) {
      const Index t = L_.vt[k];
      const Face& f = L_.tess->triangles[t];
      e += tri_energy(L_.metric[t], corner(f[0], p), corner(f[1], p), corner(f[2], p));
    }
    return e;
  }
  bool feasible(const Vec3& p) const {
    for (Index k = L_.vt_offset[v_]; k < L_.vt_offset[v_ + 1]; ++k) {
      const Face& f = L_.tess->triangles[L_.vt[k]];
      if (!is_positive_spherical_triangle(corner(f[0], p), corner(f[1], p), corner(f[2], p)))
        return false;
    }
    return true;
  }
  /// The energy's gradient at the vertex's current point.
  Vec3 gradient() const {
    Vec3 g = Vec3::Zero();
    for (Index k = L_.vt_offset[v_]; k < L_.vt_offset[v_ + 1]; ++k) {
      const Index t = L_.vt[k];
      const Face& f = L_.tess->triangles[t];
      const int c = f[0] == v_ ? 0 : f[1] == v_ ? 1 : 2;
      g += tri_gradient(L_.metric[t], S_[f[0]], S_[f[1]], S_[f[2]], c);
    }
    return g;
  }

 private:
  const Vec3& corner(Index u, const Vec3& p) const { return u == v_ ? p : S_[u]; }

  const Level& L_;
  const std::vector<Vec3>& S_;
  Index v_;
};

double total_energy(const Level& L, const std::vector<Vec3>& S) {
  double e = 0;
  for (size_t t = 0; t < L.tess->triangles.size(); ++t) {
    const Face& f = L.tess->triangles[t];
    e += tri_energy(L.metric[t], S[f[0]], S[f[1]], S[f[2]]);
  }
  return e;
}

int optimize_level(const Level& L, std::vector<Vec3>& S, int max_sweeps, double tol,
                   const Progress& progress, double p0, double p1) {
  Index nv = L.tess->n_vertices();
  std::vector<double> step(nv, 0.2 / L.tess->n);
  double e = total_energy(L, S);
  int sweeps = 0;
  for (; sweeps < max_sweeps; ++sweeps) {
    double decrease = 0;
    for (Index v = 0; v < nv; ++v) {
      if (L.fixed[v]) continue;
      const DomainStar star(L, S, v);
      const detail::MoveOutcome o = detail::gradient_move(star, S[v], star.gradient(), step[v]);
      if (!o.moved) continue;
      S[v] = o.point;
      decrease += o.energy_before - o.energy_after;
    }
    e -= decrease;
    if (progress && sweeps % 10 == 0)
      report_progress(progress, "optimize domain map",
                      p0 + (p1 - p0) * double(sweeps) / max_sweeps);
    if (decrease < tol * e) {
      ++sweeps;
      break;
    }
  }
  return sweeps;
}

}  // namespace

OptimizeDomainMapResult optimize_domain_map(DomainType type,
                                            const OptimizeDomainMapOptions& options,
                                            const Progress& progress) {
  Stopwatch watch;
  if (options.n < 2 || options.n > 1024)
    throw_invalid_input("optimize_domain_map: n = " + std::to_string(options.n) +
                        " out of range; use 2 <= n <= 1024");
  if (options.sweeps < 1) throw_invalid_input("optimize_domain_map: sweeps must be >= 1");
  std::vector<int> levels{options.n};
  while (levels.back() > 8 && levels.back() % 2 == 0) levels.push_back(levels.back() / 2);
  std::reverse(levels.begin(), levels.end());

  OptimizeDomainMapResult result;
  DomainTessellation prev_tess;
  std::vector<Vec3> prev_S;
  for (size_t li = 0; li < levels.size(); ++li) {
    DomainTessellation tess = tessellate_domain(type, levels[li]);
    std::vector<Vec3> S;
    if (li == 0) {
      for (const Vec3& p : tess.points) S.push_back(p.normalized());
    } else {
      S = map_tessellation(tess, DomainMap(prev_tess, prev_S));
    }
    Level L = make_level(tess);
    double p0 = double(li) / levels.size(), p1 = double(li + 1) / levels.size();
    if (li + 1 == levels.size()) {
      std::vector<Vec3> gn;
      for (const Vec3& p : tess.points) gn.push_back(p.normalized());
      result.start_efficiency = stretch_efficiency_d2s(tess, gn);
    }
    result.total_sweeps +=
        optimize_level(L, S, options.sweeps, options.tolerance, progress, p0, p1);
    prev_tess = std::move(tess);
    prev_S = std::move(S);
  }
  result.efficiency = stretch_efficiency_d2s(prev_tess, prev_S);
  result.tessellation = std::move(prev_tess);
  result.sphere_points = std::move(prev_S);
  result.seconds = watch.seconds();
  return result;
}

}  // namespace globe
