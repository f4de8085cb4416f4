// Spherical triangle maps of §3.2 (Table 1): forward and inverse.
#include "globe/domain/triangle_maps.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>

#include "globe/core/error.h"

namespace globe {

namespace {

Vec3 gnomonic_forward(const Vec3& A, const Vec3& B, const Vec3& C, const Vec3& w) {
  return (w[0] * A + w[1] * B + w[2] * C).normalized();
}

Vec3 gnomonic_inverse(const Vec3& A, const Vec3& B, const Vec3& C, const Vec3& P) {
  Mat3 M;
  M.col(0) = A, M.col(1) = B, M.col(2) = C;
  Vec3 w = M.partialPivLu().solve(P);
  return w / w.sum();
}

Vec3 two_slerp(const Vec3& A, const Vec3& B, const Vec3& C, double a, double b, double c) {
  double ab = a + b;
  if (ab < 1e-300) return C;
  return slerp(slerp(A, B, b / ab), C, c);
}

// Arvo 1995: area-uniform map of (ξ1, ξ2) ∈ [0,1]^2 into the spherical triangle (A, B, C): ξ1
// picks C' on arc AC with area(A, B, C') = ξ1 · area(A, B, C), ξ2 the z-uniform point on B → C'.
Vec3 arvo(const Vec3& A, const Vec3& B, const Vec3& C, double xi1, double xi2) {
  double area = std::abs(spherical_triangle_area(A, B, C));
  Vec3 tb = B - B.dot(A) * A, tc = C - C.dot(A) * A;
  double alpha = std::atan2(tb.cross(tc).norm(), tb.dot(tc));  // angle at A
  double cos_c = std::clamp(A.dot(B), -1.0, 1.0);              // side AB
  double ah = xi1 * area;
  double s = std::sin(ah - alpha), t = std::cos(ah - alpha);
  double u = t - std::cos(alpha);
  double v = s + std::sin(alpha) * cos_c;
  double q = ((v * t - u * s) * std::cos(alpha) - v) / ((v * s + u * t) * std::sin(alpha));
  q = std::clamp(q, -1.0, 1.0);
  // Exact end points: sqrt(1 - q²) would turn the rounding of q into a 1e-8 error on the edges.
  Vec3 ch = xi1 <= 0   ? A
            : xi1 >= 1 ? C
                       : Vec3(q * A + std::sqrt(std::max(0.0, 1 - q * q)) * tc.normalized());
  double one_minus_z = xi2 * (1 - ch.dot(B));
  double z = std::clamp(1 - one_minus_z, -1.0, 1.0);
  Vec3 d = ch - ch.dot(B) * B;
  double dn = d.norm();
  if (dn < 1e-300) return B;
  if (xi2 >= 1) return ch;
  return z * B + std::sqrt(std::max(0.0, one_minus_z * (1 + z))) * (d / dn);
}

// Arvo ∘ Turk⁻¹ with pole P0: Turk's (s, t) = ((1 - a0)^2, a2 / (1 - a0)).
Vec3 arvo_turk(const Vec3& P0, const Vec3& P1, const Vec3& P2, double a0, double, double a2) {
  double r = 1 - a0;
  if (r < 1e-300) return P0;
  return arvo(P1, P0, P2, a2 / r, r * r);
}

Vec3 subdivision_forward(Vec3 A, Vec3 B, Vec3 C, Vec3 w) {
  w = w.cwiseMax(0.0);
  w /= w.sum();
  for (int depth = 0; depth < 64 && (A - B).squaredNorm() > 1e-20; ++depth) {
    Vec3 mab = (A + B).normalized(), mbc = (B + C).normalized(), mca = (C + A).normalized();
    if (w[0] >= 0.5) {
      B = mab, C = mca, w = Vec3(2 * w[0] - 1, 2 * w[1], 2 * w[2]);
    } else if (w[1] >= 0.5) {
      A = mab, C = mbc, w = Vec3(2 * w[0], 2 * w[1] - 1, 2 * w[2]);
    } else if (w[2] >= 0.5) {
      A = mca, B = mbc, w = Vec3(2 * w[0], 2 * w[1], 2 * w[2] - 1);
    } else {
      Vec3 a = mbc, b = mca, c = mab;
      A = a, B = b, C = c, w = Vec3(1 - 2 * w[0], 1 - 2 * w[1], 1 - 2 * w[2]);
    }
  }
  return gnomonic_forward(A, B, C, w);
}

double orient(const Vec3& a, const Vec3& b, const Vec3& c) {
  return a.dot(b.cross(c));
}

Vec3 subdivision_inverse(Vec3 A, Vec3 B, Vec3 C, const Vec3& P) {
  // Planar corners of the current child, as barycentric triples of the original triangle.
  Vec3 pa(1, 0, 0), pb(0, 1, 0), pc(0, 0, 1);
  for (int depth = 0; depth < 64 && (A - B).squaredNorm() > 1e-20; ++depth) {
    Vec3 mab = (A + B).normalized(), mbc = (B + C).normalized(), mca = (C + A).normalized();
    Vec3 qab = (pa + pb) / 2, qbc = (pb + pc) / 2, qca = (pc + pa) / 2;
    if (orient(mab, mca, P) * orient(mab, mca, A) > 0) {
      B = mab, C = mca, pb = qab, pc = qca;
    } else if (orient(mbc, mab, P) * orient(mbc, mab, B) > 0) {
      A = mab, C = mbc, pa = qab, pc = qbc;
    } else if (orient(mca, mbc, P) * orient(mca, mbc, C) > 0) {
      A = mca, B = mbc, pa = qca, pb = qbc;
    } else {
      A = mbc, B = mca, C = mab, pa = qbc, pb = qca, pc = qab;
    }
  }
  Vec3 w = gnomonic_inverse(A, B, C, P);
  return w[0] * pa + w[1] * pb + w[2] * pc;
}

// Evaluates f at barycentrics (1 - b - c, b, c).
using BaryFn = std::function<Vec3(const Vec3&)>;
Vec3 bary_of(double b, double c) {
  return Vec3(1 - b - c, b, c);
}

// Solves forward(w) = P for w (Gauss–Newton in (β, γ), finite-difference Jacobian that stays on
// the triangle side where the map is defined).
Vec3 newton_inverse(const BaryFn& forward, const Vec3& P, Vec3 w0) {
  double b = w0[1], c = w0[2];
  const double h = 1e-7;
  for (int it = 0; it < 40; ++it) {
    Vec3 F = forward(bary_of(b, c));
    Vec3 r = P - F;
    Eigen::Matrix<double, 3, 2> J;
    for (int k = 0; k < 2; ++k) {
      double db = k == 0 ? h : 0, dc = k == 1 ? h : 0;
      Vec3 wp = bary_of(b + db, c + dc), wm = bary_of(b - db, c - dc);
      bool plus_ok = wp.minCoeff() >= -1e-9, minus_ok = wm.minCoeff() >= -1e-9;
      if (plus_ok && minus_ok)
        J.col(k) = (forward(wp) - forward(wm)) / (2 * h);
      else if (plus_ok)
        J.col(k) = (forward(wp) - F) / h;
      else
        J.col(k) = (F - forward(wm)) / h;
    }
    Eigen::Vector2d d = (J.transpose() * J).ldlt().solve(J.transpose() * r);
    b += d[0], c += d[1];
    if (d.norm() < 1e-15) break;
  }
  return bary_of(b, c);
}

Vec3 area_inverse(const Vec3& A, const Vec3& B, const Vec3& C, const Vec3& P) {
  Vec3 w(spherical_triangle_area(P, B, C), spherical_triangle_area(A, P, C),
         spherical_triangle_area(A, B, P));
  return w / w.sum();
}

// Area map forward: solve area_inverse(P) = w for P (Newton in the tangent plane).
Vec3 area_forward(const Vec3& A, const Vec3& B, const Vec3& C, const Vec3& w) {
  Vec3 P = gnomonic_forward(A, B, C, w);
  const double h = 1e-7;
  for (int it = 0; it < 40; ++it) {
    Vec3 e1 = (std::abs(P.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(P).normalized();
    Vec3 e2 = P.cross(e1);
    Vec3 r = w - area_inverse(A, B, C, P);
    Eigen::Matrix<double, 2, 2> J;
    Vec3 dirs[2] = {e1, e2};
    for (int k = 0; k < 2; ++k) {
      Vec3 g = (area_inverse(A, B, C, (P + h * dirs[k]).normalized()) -
                area_inverse(A, B, C, (P - h * dirs[k]).normalized())) /
               (2 * h);
      J(0, k) = g[1], J(1, k) = g[2];
    }
    Eigen::Vector2d d = J.partialPivLu().solve(Eigen::Vector2d(r[1], r[2]));
    P = (P + d[0] * e1 + d[1] * e2).normalized();
    if (d.norm() < 1e-15) break;
  }
  return P;
}

Vec3 log_map(const Vec3& q, const Vec3& a) {
  Vec3 t = a - a.dot(q) * q;
  double tn = t.norm();
  if (tn < 1e-300) return Vec3::Zero();
  return std::atan2(tn, a.dot(q)) * (t / tn);
}

Vec3 buss_fillmore_forward(const Vec3& A, const Vec3& B, const Vec3& C, const Vec3& w) {
  Vec3 q = gnomonic_forward(A, B, C, w);
  for (int it = 0; it < 100; ++it) {
    Vec3 u = w[0] * log_map(q, A) + w[1] * log_map(q, B) + w[2] * log_map(q, C);
    double un = u.norm();
    if (un < 1e-300) break;
    q = (std::cos(un) * q + std::sin(un) * (u / un)).normalized();
    if (un < 1e-16) break;
  }
  return q;
}

Vec3 buss_fillmore_inverse(const Vec3& A, const Vec3& B, const Vec3& C, const Vec3& P) {
  Vec3 b0 = log_map(P, A), b1 = log_map(P, B), b2 = log_map(P, C);
  // Barycentric coordinates of the origin in the tangent-plane triangle (b0, b1, b2).
  Vec3 w(P.dot(b1.cross(b2)), P.dot(b2.cross(b0)), P.dot(b0.cross(b1)));
  return w / w.sum();
}

}  // namespace

TriangleMap parse_triangle_map(std::string_view name) {
  if (name == "gnomonic") return TriangleMap::Gnomonic;
  if (name == "2-slerp" || name == "two-slerp") return TriangleMap::TwoSlerp;
  if (name == "arvo-turk") return TriangleMap::ArvoTurk;
  if (name == "buss-fillmore") return TriangleMap::BussFillmore;
  if (name == "area") return TriangleMap::Area;
  if (name == "subdivision") return TriangleMap::Subdivision;
  throw_invalid_input(
      "unknown triangle map '" + std::string(name) +
      "'; use one of gnomonic, 2-slerp, arvo-turk, buss-fillmore, area, subdivision");
}

std::string triangle_map_name(TriangleMap map) {
  switch (map) {
    case TriangleMap::Gnomonic:
      return "gnomonic";
    case TriangleMap::TwoSlerp:
      return "2-slerp";
    case TriangleMap::ArvoTurk:
      return "arvo-turk";
    case TriangleMap::BussFillmore:
      return "buss-fillmore";
    case TriangleMap::Area:
      return "area";
    case TriangleMap::Subdivision:
      return "subdivision";
  }
  return "?";
}

Vec3 slerp(const Vec3& A, const Vec3& B, double t) {
  double theta = arc_length(A, B);
  if (theta < 1e-12) return ((1 - t) * A + t * B).normalized();
  double s = std::sin(theta);
  return (std::sin((1 - t) * theta) / s) * A + (std::sin(t * theta) / s) * B;
}

Vec3 triangle_map_forward(TriangleMap map, const Vec3& A, const Vec3& B, const Vec3& C,
                          const Vec3& w) {
  switch (map) {
    case TriangleMap::Gnomonic:
      return gnomonic_forward(A, B, C, w);
    case TriangleMap::TwoSlerp:
      // Equal-weight average of the three cyclic 2-slerps. The paper's text weights them by
      // α, β, γ, but its Table 2 is reproduced by the equal weights (measured at m = 128: tetra
      // 0.8715 vs 0.8619 weighted, paper 0.871; cube2 0.9448 vs 0.9513, paper 0.945). On an edge
      // all three terms are the same slerp, so C⁰ and arc-length hold either way.
      return (two_slerp(A, B, C, w[0], w[1], w[2]) + two_slerp(B, C, A, w[1], w[2], w[0]) +
              two_slerp(C, A, B, w[2], w[0], w[1]))
          .normalized();
    case TriangleMap::ArvoTurk:
      return (w[0] * arvo_turk(A, B, C, w[0], w[1], w[2]) +
              w[1] * arvo_turk(B, C, A, w[1], w[2], w[0]) +
              w[2] * arvo_turk(C, A, B, w[2], w[0], w[1]))
          .normalized();
    case TriangleMap::BussFillmore:
      return buss_fillmore_forward(A, B, C, w);
    case TriangleMap::Area:
      return area_forward(A, B, C, w);
    case TriangleMap::Subdivision:
      return subdivision_forward(A, B, C, w);
  }
  return gnomonic_forward(A, B, C, w);
}

Vec3 triangle_map_inverse(TriangleMap map, const Vec3& A, const Vec3& B, const Vec3& C,
                          const Vec3& P) {
  switch (map) {
    case TriangleMap::Gnomonic:
      return gnomonic_inverse(A, B, C, P);
    case TriangleMap::BussFillmore:
      return buss_fillmore_inverse(A, B, C, P);
    case TriangleMap::Area:
      return area_inverse(A, B, C, P);
    case TriangleMap::Subdivision:
      return subdivision_inverse(A, B, C, P);
    case TriangleMap::TwoSlerp:
    case TriangleMap::ArvoTurk: {
      auto f = [&](const Vec3& w) { return triangle_map_forward(map, A, B, C, w); };
      return newton_inverse(f, P, gnomonic_inverse(A, B, C, P));
    }
  }
  return gnomonic_inverse(A, B, C, P);
}

}  // namespace globe
