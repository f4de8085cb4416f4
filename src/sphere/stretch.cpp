#include "globe/sphere/stretch.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "globe/core/error.h"
#include "globe/core/timer.h"
#include "sphere/detail/exact_stretch_derivatives.h"
#include "sphere/detail/stretch_plan.h"

namespace globe {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A vertex of an integration piece: its unit sphere point, the barycentric coordinates (in the
// mesh triangle's own corner order) of its gnomonic preimage, and n·q (n the normal of the plane
// through the spherical triangle's corners), which weighs midpoints' preimages.
struct PieceVertex {
  Vec3 q;
  Vec3 bary;
  double w;
};

using MeshTriangle = detail::MeshTriangleData;

struct Accumulator {
  double energy = 0.0;
  double plain = 0.0;
  double mesh_area = 0.0;
  double sphere_area = 0.0;
  double linf = 0.0;
  double linf_squared = 0.0;  // SphereToSurface: max σ1² (one square root per face, not per piece)
  bool plan_only = false;     // record the subdivision depth only (plan_face_stretch)
};

// |Σ d_j P_j|² for a barycentric difference d (Σ d_j = 0), from squared edge lengths only.
inline double squared_length(const Vec3& d, const MeshTriangle& m) {
  return -(d[0] * d[1] * m.l01 + d[1] * d[2] * m.l12 + d[2] * d[0] * m.l20);
}

inline double det3(const Vec3& a, const Vec3& b, const Vec3& c) {
  return a.dot(b.cross(c));
}

// One nearly planar piece: the affine map between the planar triangle through its sphere points
// and the mesh sub-triangle of its preimages. σ1, σ2 are the singular values of J_φ (sphere plane
// to mesh); S = σ1² + σ2² by the cotangent formula, σ1σ2 = A_M / A_S.
void evaluate_piece(const PieceVertex& v0, const PieceVertex& v1, const PieceVertex& v2,
                    const MeshTriangle& m, const StretchOptions& o, const FaceMetric* metric,
                    Accumulator& acc) {
  const Vec3 e01 = v1.q - v0.q;
  const Vec3 e02 = v2.q - v0.q;
  const Vec3 e12 = v2.q - v1.q;
  const double four_as2 = e01.cross(e02).squaredNorm();
  const double as = 0.5 * std::sqrt(four_as2);
  const double am = m.area * std::abs(det3(v0.bary, v1.bary, v2.bary));
  if (!(as > 0.0) || !(am > 0.0)) {
    acc.energy = acc.plain = kInf;
    acc.linf = kInf;
    return;
  }
  const double l0 = squared_length(v2.bary - v1.bary, m);
  const double l1 = squared_length(v0.bary - v2.bary, m);
  const double l2 = squared_length(v1.bary - v0.bary, m);
  double s, d;
  if (!metric) {
    const double dot0 = e01.dot(e02);
    const double dot1 = -e12.dot(e01);
    const double dot2 = e02.dot(e12);
    s = (dot0 * l0 + dot1 * l1 + dot2 * l2) / four_as2;
    d = am / as;
  } else {
    // J maps the piece's edges e01, e02 to the mesh edges; with Gs = QᵀQ (Q = [e01 e02]),
    // B = QᵀTQ and Gm the mesh edges' Gram matrix, tr(J T Jᵀ) = tr(Gm Gs⁻¹ B Gs⁻¹) and the
    // singular values' product of J T^½ is (A_M / A_S) · sqrt(det B / det Gs).
    const double g11 = e01.squaredNorm(), g12 = e01.dot(e02), g22 = e02.squaredNorm();
    // Rotate the chords from the piece's plane (normal np) into the tangent plane at the
    // metric's evaluation point a (Rodrigues, the rotation taking np to a): T is defined there.
    const Vec3 cr = e01.cross(e02);
    const Vec3 np = cr / std::sqrt(four_as2);
    const Vec3& a = metric->at;
    const Vec3 w = np.cross(a);
    const double c = np.dot(a);
    auto rotate = [&](const Vec3& v) -> Vec3 {
      return c > -0.999 ? Vec3(c * v + w.cross(v) + (w.dot(v) / (1.0 + c)) * w) : v;
    };
    const Vec3 r1 = rotate(e01), r2 = rotate(e02);
    const Vec3 te1 = metric->tensor * r1, te2 = metric->tensor * r2;
    const double b11 = r1.dot(te1), b12 = r1.dot(te2), b22 = r2.dot(te2);
    // K = adj(Gs) B adj(Gs) / det(Gs)², adj(Gs) = [[g22, -g12], [-g12, g11]].
    const double a11 = g22 * b11 - g12 * b12, a12 = g22 * b12 - g12 * b22;
    const double a21 = -g12 * b11 + g11 * b12, a22 = -g12 * b12 + g11 * b22;
    const double k11 = a11 * g22 - a12 * g12, k12 = -a11 * g12 + a12 * g11;
    const double k22 = -a21 * g12 + a22 * g11;
    const double m11 = l2, m22 = l1, m12 = 0.5 * (l1 + l2 - l0);
    s = (m11 * k11 + 2.0 * m12 * k12 + m22 * k22) / (four_as2 * four_as2);
    const double det_b = std::max(b11 * b22 - b12 * b12, 0.0);
    d = am / as * std::sqrt(det_b / four_as2);
  }
  const double disc = std::sqrt(std::max(s * s - 4.0 * d * d, 0.0));
  const double smax2 = 0.5 * (s + disc);
  const double smin2 = 2.0 * d * d / (s + disc);
  double plain, reg;
  const double half_p = 0.5 * o.regularizer_power;
  // x^(p/2) by multiplication for the usual integer exponents (pow dominated the profile).
  auto power = [&](double x) {
    if (half_p == 3.0) return x * x * x;
    if (half_p == 2.0) return x * x;
    if (half_p == 1.0) return x;
    return std::pow(x, half_p);
  };
  if (o.direction == StretchDirection::SphereToSurface) {
    plain = am * 0.5 * s;
    reg = o.regularizer_epsilon > 0.0 ? 0.5 * o.regularizer_epsilon * am / power(smin2) : 0.0;
    acc.linf_squared = std::max(acc.linf_squared, smax2);
  } else {
    plain = as * 0.5 * s / (d * d);
    reg = o.regularizer_epsilon > 0.0 ? 0.5 * o.regularizer_epsilon * as * power(smax2) : 0.0;
    acc.linf = std::max(acc.linf, 1.0 / std::sqrt(smin2));
  }
  acc.plain += plain;
  acc.energy += plain + reg;
  acc.mesh_area += am;
  acc.sphere_area += as;
}

PieceVertex midpoint(const PieceVertex& a, const PieceVertex& b, const Vec3& n) {
  PieceVertex m;
  m.q = (a.q + b.q).normalized();
  m.bary = (a.w * a.bary + b.w * b.bary) / (a.w + b.w);
  m.w = n.dot(m.q);
  return m;
}

// forced_depth >= 0: subdivide uniformly to that depth (a fixed quadrature, see
// detail::FaceStretchPlan); otherwise adaptively. *deepest records the deepest level used.
void integrate_piece(const PieceVertex& v0, const PieceVertex& v1, const PieceVertex& v2,
                     const Vec3& n, const MeshTriangle& m, const StretchOptions& o,
                     const FaceMetric* metric, int level, int forced_depth, int* deepest,
                     Accumulator& acc) {
  bool leaf;
  if (forced_depth >= 0) {
    leaf = level >= forced_depth;
  } else {
    const double c2 = std::max(
        {(v1.q - v0.q).squaredNorm(), (v2.q - v1.q).squaredNorm(), (v0.q - v2.q).squaredNorm()});
    leaf = level >= o.max_subdivision_levels || c2 <= o.max_piece_chord * o.max_piece_chord;
  }
  if (leaf) {
    *deepest = std::max(*deepest, level);
    if (!acc.plan_only) evaluate_piece(v0, v1, v2, m, o, metric, acc);
    return;
  }
  const PieceVertex m01 = midpoint(v0, v1, n);
  const PieceVertex m12 = midpoint(v1, v2, n);
  const PieceVertex m20 = midpoint(v2, v0, n);
  integrate_piece(v0, m01, m20, n, m, o, metric, level + 1, forced_depth, deepest, acc);
  integrate_piece(m01, v1, m12, n, m, o, metric, level + 1, forced_depth, deepest, acc);
  integrate_piece(m20, m12, v2, n, m, o, metric, level + 1, forced_depth, deepest, acc);
  integrate_piece(m01, m12, m20, n, m, o, metric, level + 1, forced_depth, deepest, acc);
}

// The 6-point degree-4 rule on a triangle (Dunavant 1985): barycentric points, weights summing
// to 1. Exact for the Exact integrand's polynomial (|p|² times a quadratic in p).
constexpr double kRuleA = 0.445948490915965, kRuleB = 0.091576213509771;
constexpr double kRuleWeightA = 0.223381589678011, kRuleWeightB = 0.109951743655322;
constexpr double kRule[6][4] = {
    {1.0 - 2.0 * kRuleA, kRuleA, kRuleA, kRuleWeightA},
    {kRuleA, 1.0 - 2.0 * kRuleA, kRuleA, kRuleWeightA},
    {kRuleA, kRuleA, 1.0 - 2.0 * kRuleA, kRuleWeightA},
    {1.0 - 2.0 * kRuleB, kRuleB, kRuleB, kRuleWeightB},
    {kRuleB, 1.0 - 2.0 * kRuleB, kRuleB, kRuleWeightB},
    {kRuleB, kRuleB, 1.0 - 2.0 * kRuleB, kRuleWeightB},
};

// StretchIntegration::Exact for SphereToSurface without a metric. The gnomonic map sends the
// point p of the planar triangle through a, b, c to p/|p| on the sphere and affinely (A) to the
// mesh triangle. With d the plane's distance from the centre, f = d·n its foot and q = p − f,
// the projection's Jacobian has singular values 1/|p| (across q) and d/|p|² (along q), so
// ‖J_{S→M}‖² = |p|²‖A‖² + |p|²|Aq|²/d² and det J_{S→M} = det A · |p|³/d.
FaceStretch exact_face_stretch(const MeshTriangle& m, const Vec3& a, const Vec3& b, const Vec3& c,
                               const StretchOptions& o) {
  FaceStretch r;
  r.mesh_area = m.area;
  const Vec3 e01 = b - a, e02 = c - a, e12 = c - b;
  const Vec3 normal = e01.cross(e02);
  const double four_as2 = normal.squaredNorm();
  const double as = 0.5 * std::sqrt(four_as2);
  const double det = a.dot(normal);  // det[a, b, c] = d · |normal|
  r.sphere_area = as;
  if (!(as > 0.0) || !(m.area > 0.0) || !(det * det > 0.0)) {
    r.energy = r.energy_plain = r.linf = kInf;
    return r;
  }
  // One division for the face; everything below multiplies by these.
  const double inv_s = 1.0 / four_as2;
  const double inv_det2 = 1.0 / (det * det);
  const double dot0 = e01.dot(e02), dot1 = -e12.dot(e01), dot2 = e02.dot(e12);
  const double c01 = e01.squaredNorm(), c12 = e12.squaredNorm(), c20 = e02.squaredNorm();
  // ‖A‖² by the cotangent formula; det A = A_M / A_P.
  const double a2 = (dot0 * m.l12 + dot1 * m.l20 + dot2 * m.l01) * inv_s;
  // The foot f = d·n is the planar triangle's circumcentre (a, b, c are unit vectors), with
  // barycentric coordinates C_opp · dot_i / (2 · four_as2).
  const double foot0 = b.cross(c).dot(normal) * inv_s, foot1 = c.cross(a).dot(normal) * inv_s;
  const double foot2 = a.cross(b).dot(normal) * inv_s;
  const double inv_d2 = four_as2 * inv_det2;
  // (σ1 σ2)² = det A² |p|⁶ / d² = 4 A_M² |p|⁶ / det[a, b, c]².
  const double k_det2 = 4.0 * m.area * m.area * inv_det2;
  const double half_p = 0.5 * o.regularizer_power;
  double plain = 0.0, reg = 0.0, smax2 = 0.0;
  for (const auto& k : kRule) {
    // |p|² = 1 − Σ k_i k_j C_ij for unit corners.
    const double p2 = 1.0 - (k[0] * k[1] * c01 + k[1] * k[2] * c12 + k[2] * k[0] * c20);
    const double q0 = k[0] - foot0, q1 = k[1] - foot1, q2 = k[2] - foot2;
    const double aq2 = -(q0 * q1 * m.l01 + q1 * q2 * m.l12 + q2 * q0 * m.l20);
    const double t = p2 * (a2 + aq2 * inv_d2);  // σ1² + σ2²
    plain += k[3] * t;
    const double det2 = k_det2 * p2 * p2 * p2;  // (σ1 σ2)²
    const double disc = std::sqrt(std::max(t * t - 4.0 * det2, 0.0));
    smax2 = std::max(smax2, 0.5 * (t + disc));
    if (o.regularizer_epsilon > 0.0) {
      const double inv_smin2 = (t + disc) / (2.0 * det2);  // Γ² = 1/σ2²
      reg +=
          k[3] * (half_p == 3.0 ? inv_smin2 * inv_smin2 * inv_smin2 : std::pow(inv_smin2, half_p));
    }
  }
  r.energy_plain = 0.5 * m.area * plain;
  r.energy = r.energy_plain + 0.5 * o.regularizer_epsilon * m.area * reg;
  r.linf = std::sqrt(smax2);
  if (!std::isfinite(r.energy)) r.energy = r.energy_plain = kInf;
  return r;
}

// A value with its gradient and Hessian in three variables (second-order forward mode): h holds
// the Hessian's entries (0,0), (1,1), (2,2), (0,1), (1,2), (2,0).
struct Jet {
  double v = 0.0;
  double g[3] = {0.0, 0.0, 0.0};
  double h[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
};
// Where (σ1² − σ2²)² < kKinkBand · (σ1² + σ2²)², the regularizer's √ is treated as flat: its
// jet's two large terms cancel to ~1e-16 / kKinkBand relative error, and the kink has no
// derivative (a quadrature point that is conformal to 1e-4 is rare).
constexpr double kKinkBand = 1e-8;
constexpr int kPairI[6] = {0, 1, 2, 0, 1, 2};
constexpr int kPairJ[6] = {0, 1, 2, 1, 2, 0};

inline Jet variable(double v, int i) {
  Jet r;
  r.v = v;
  r.g[i] = 1.0;
  return r;
}
inline Jet operator+(const Jet& a, const Jet& b) {
  Jet r;
  r.v = a.v + b.v;
  for (int i = 0; i < 3; ++i) r.g[i] = a.g[i] + b.g[i];
  for (int i = 0; i < 6; ++i) r.h[i] = a.h[i] + b.h[i];
  return r;
}
// x·a + y·b
inline Jet combine(double x, const Jet& a, double y, const Jet& b) {
  Jet r;
  r.v = x * a.v + y * b.v;
  for (int i = 0; i < 3; ++i) r.g[i] = x * a.g[i] + y * b.g[i];
  for (int i = 0; i < 6; ++i) r.h[i] = x * a.h[i] + y * b.h[i];
  return r;
}
inline Jet scaled(double x, const Jet& a) {
  Jet r;
  r.v = x * a.v;
  for (int i = 0; i < 3; ++i) r.g[i] = x * a.g[i];
  for (int i = 0; i < 6; ++i) r.h[i] = x * a.h[i];
  return r;
}
inline Jet operator*(const Jet& a, const Jet& b) {
  Jet r;
  r.v = a.v * b.v;
  for (int i = 0; i < 3; ++i) r.g[i] = a.v * b.g[i] + b.v * a.g[i];
  for (int i = 0; i < 6; ++i)
    r.h[i] = a.v * b.h[i] + b.v * a.h[i] + a.g[kPairI[i]] * b.g[kPairJ[i]] +
             a.g[kPairJ[i]] * b.g[kPairI[i]];
  return r;
}
// f(a) from f, f′ and f″ at a.v.
inline Jet chain(const Jet& a, double f, double f1, double f2) {
  Jet r;
  r.v = f;
  for (int i = 0; i < 3; ++i) r.g[i] = f1 * a.g[i];
  for (int i = 0; i < 6; ++i) r.h[i] = f1 * a.h[i] + f2 * a.g[kPairI[i]] * a.g[kPairJ[i]];
  return r;
}
inline Jet reciprocal(const Jet& a) {
  const double f = 1.0 / a.v;
  return chain(a, f, -f * f, 2.0 * f * f * f);
}
// φ = (1/σ2²)^q and its first and second partial derivatives in t = σ1² + σ2² and
// δ = (σ1σ2)²: 1/σ2² = m(t, δ) = (t + r)/(2δ) with r = √(t² − 4δ), differentiated by hand.
struct Partials {
  double f, ft, fd, ftt, ftd, fdd;
};

Partials inverse_smallest_power(double t, double d, double q) {
  const double r2 = t * t - 4.0 * d;
  double m, mt, md, mtt, mtd, mdd;
  if (r2 > kKinkBand * t * t) {
    const double r = std::sqrt(r2);
    m = (t + r) / (2.0 * d);
    mt = m / r;
    md = -(1.0 + m * r) / (d * r);
    mtt = m * (r - t) / (r2 * r);
    mtd = md / r + 2.0 * m / (r2 * r);
    const double n = 1.0 + m * r, nd = md * r - 2.0 * m / r;
    const double den = d * r, dend = r - 2.0 * d / r;
    mdd = -(nd * den - n * dend) / (den * den);
  } else {  // the kink σ1 = σ2: r held at its value (the mean of the one-sided derivatives)
    const double r = std::sqrt(std::max(r2, 0.0));
    m = (t + r) / (2.0 * d);
    mt = 0.5 / d;
    md = -m / d;
    mtt = 0.0;
    mtd = -0.5 / (d * d);
    mdd = 2.0 * m / (d * d);
  }
  const double f = q == 3.0 ? m * m * m : std::pow(m, q);
  const double f1 = q * f / m, f2 = q * (q - 1.0) * f / (m * m);
  return {f,
          f1 * mt,
          f1 * md,
          f1 * mtt + f2 * mt * mt,
          f1 * mtd + f2 * mt * md,
          f1 * mdd + f2 * md * md};
}

// h += c (x yᵀ + y xᵀ) and h += c x xᵀ on the Jet's packed symmetric Hessian.
inline void add_symmetric(double* h, double c, const double* x, const double* y) {
  for (int i = 0; i < 6; ++i)
    h[i] += c * (x[kPairI[i]] * y[kPairJ[i]] + x[kPairJ[i]] * y[kPairI[i]]);
}
inline void add_square(double* h, double c, const double* x) {
  for (int i = 0; i < 6; ++i) h[i] += c * x[kPairI[i]] * x[kPairJ[i]];
}

}  // namespace

namespace detail {

// exact_face_stretch's energy as a function of the squared chords C01, C12, C20 (Jet variables
// 0, 1, 2). In chords: twice the planar angles' dot products are sums of chords, the squared
// planar area S = |e01 × e02|² = C01·C20 − dot0², det[a, b, c]² = S − C01·C12·C20/4 (d² = 1 − R²,
// R the circumradius), the foot f is the planar triangle's circumcentre with barycentric
// coordinates C_opp·dot_i / (2S), and |p|² = 1 − Σ k_i k_j C_ij. Values come from the vectors (as
// face_stretch computes them), the derivatives from these polynomials.
bool exact_chord_derivatives(const MeshTriangleData& m, const Vec3& a, const Vec3& b, const Vec3& c,
                             const StretchOptions& o, ChordEnergyDerivatives& out) {
  const Vec3 e01 = b - a, e02 = c - a, e12 = c - b;
  const Vec3 normal = e01.cross(e02);
  const double four_as2 = normal.squaredNorm();
  const double det = a.dot(normal);
  if (!(four_as2 > 0.0) || !(m.area > 0.0) || !(det * det > 0.0)) return false;
  const Jet c01 = variable(e01.squaredNorm(), 0);
  const Jet c12 = variable(e12.squaredNorm(), 1);
  const Jet c20 = variable(e02.squaredNorm(), 2);
  // dot_i at corner i, as linear jets with the vectors' values.
  Jet dot[3];
  const double half = 0.5;
  for (int i = 0; i < 3; ++i) {
    // dot0 = (C01 + C20 − C12)/2, dot1 = (C01 + C12 − C20)/2, dot2 = (C12 + C20 − C01)/2
    const int opposite = (i + 1) % 3;  // chord index opposite corner i
    for (int k = 0; k < 3; ++k) dot[i].g[k] = k == opposite ? -half : half;
  }
  dot[0].v = e01.dot(e02);
  dot[1].v = -e12.dot(e01);
  dot[2].v = e02.dot(e12);
  Jet S = c01 * c20 + chain(dot[0], -dot[0].v * dot[0].v, -2.0 * dot[0].v, -2.0);
  S.v = four_as2;
  Jet D = combine(1.0, S, -0.25, c01 * c12 * c20);
  D.v = det * det;
  Jet L = combine(m.l12, dot[0], m.l20, dot[1]);
  L = combine(1.0, L, m.l01, dot[2]);
  const Jet inv_s = reciprocal(S);
  const Jet inv_d = reciprocal(D);
  const Jet inv_sd = inv_s * inv_d;
  // Twice the foot's numerators: F_i = 2S · foot_i = C_opp · dot_i, valued from the vectors.
  Jet F[3] = {c12 * dot[0], c20 * dot[1], c01 * dot[2]};
  F[0].v = 2.0 * b.cross(c).dot(normal);
  F[1].v = 2.0 * c.cross(a).dot(normal);
  F[2].v = 2.0 * a.cross(b).dot(normal);
  // σ1² + σ2² = |p|² (‖A‖² + |Aq|²/d²) with |Aq|²/d² = −Σ l_ij (k_i S − F_i/2)(k_j S − F_j/2)/(SD)
  // expanded in the point's k: Z = Z0 − α(k)·S/D + Σ_i β_i(k)·F_i/(2D), so that a point costs
  // four scaled additions of these face jets instead of four products.
  const Jet s_over_d = S * inv_d;
  Jet f_over_d[3];
  for (int i = 0; i < 3; ++i) f_over_d[i] = scaled(0.5, F[i] * inv_d);
  Jet ff = combine(m.l01, F[0] * F[1], m.l12, F[1] * F[2]);
  ff = combine(1.0, ff, m.l20, F[2] * F[0]);
  const Jet z0 = combine(1.0, L * inv_s, -0.25, ff * inv_sd);
  const Jet K = scaled(4.0 * m.area * m.area, inv_d);  // (σ1 σ2)² = K |p|⁶
  const double q = 0.5 * o.regularizer_power;
  const bool regularize = o.regularizer_epsilon > 0.0;
  // Per point only values and gradients; the face jets' own Hessians enter through scalar
  // coefficients summed over the points (t's Hessian holds z's, δ's holds K's), added once.
  Jet e;
  double cz0 = 0.0, csd = 0.0, cfd[3] = {0.0, 0.0, 0.0}, cK = 0.0;
  for (const auto& k : kRule) {
    const double pi[3] = {-k[0] * k[1], -k[1] * k[2], -k[2] * k[0]};  // ∇|p|², constant
    const double p = (k[0] * a + k[1] * b + k[2] * c).squaredNorm();
    const double alpha = m.l01 * k[0] * k[1] + m.l12 * k[1] * k[2] + m.l20 * k[2] * k[0];
    const double beta[3] = {m.l01 * k[1] + m.l20 * k[2], m.l01 * k[0] + m.l12 * k[2],
                            m.l12 * k[1] + m.l20 * k[0]};
    double zv = z0.v - alpha * s_over_d.v, zg[3];
    for (int i = 0; i < 3; ++i) zv += beta[i] * f_over_d[i].v;
    for (int j = 0; j < 3; ++j) {
      zg[j] = z0.g[j] - alpha * s_over_d.g[j];
      for (int i = 0; i < 3; ++i) zg[j] += beta[i] * f_over_d[i].g[j];
    }
    // t = |p|² z = σ1² + σ2²
    const double tv = p * zv;
    double tg[3];
    for (int j = 0; j < 3; ++j) tg[j] = p * zg[j] + zv * pi[j];
    const double cp = 0.5 * m.area * k[3];
    e.v += cp * tv;
    for (int j = 0; j < 3; ++j) e.g[j] += cp * tg[j];
    double c_zh = cp * p;  // coefficient of z's Hessian
    double c_tz = cp;      // coefficient of π zgᵀ + zg πᵀ (t's Hessian besides p·zh)
    if (regularize) {
      // δ = K |p|⁶ = (σ1σ2)²
      const double uv = p * p * p, u1 = 3.0 * p * p;
      const double dv = K.v * uv;
      double dg[3];
      for (int j = 0; j < 3; ++j) dg[j] = K.v * u1 * pi[j] + uv * K.g[j];
      const Partials f = inverse_smallest_power(tv, dv, q);
      const double cr = 0.5 * o.regularizer_epsilon * m.area * k[3];
      e.v += cr * f.f;
      for (int j = 0; j < 3; ++j) e.g[j] += cr * (f.ft * tg[j] + f.fd * dg[j]);
      c_zh += cr * f.ft * p;
      c_tz += cr * f.ft;
      // δ's Hessian: K·6|p|² ππᵀ + |p|⁶ K.h + 3|p|⁴ (K.g πᵀ + π K.gᵀ)
      add_square(e.h, cr * f.fd * K.v * 6.0 * p, pi);
      cK += cr * f.fd * uv;
      add_symmetric(e.h, cr * f.fd * u1, K.g, pi);
      add_square(e.h, cr * f.ftt, tg);
      add_symmetric(e.h, cr * f.ftd, tg, dg);
      add_square(e.h, cr * f.fdd, dg);
    }
    add_symmetric(e.h, c_tz, pi, zg);
    cz0 += c_zh;
    csd -= c_zh * alpha;
    for (int i = 0; i < 3; ++i) cfd[i] += c_zh * beta[i];
  }
  for (int i = 0; i < 6; ++i) {
    double h = cz0 * z0.h[i] + csd * s_over_d.h[i] + cK * K.h[i];
    for (int j = 0; j < 3; ++j) h += cfd[j] * f_over_d[j].h[i];
    e.h[i] += h;
  }
  if (!std::isfinite(e.v)) return false;
  out.energy = e.v;
  for (int i = 0; i < 3; ++i) out.gradient[i] = e.g[i];
  for (int i = 0; i < 6; ++i)
    out.hessian(kPairI[i], kPairJ[i]) = out.hessian(kPairJ[i], kPairI[i]) = e.h[i];
  return out.gradient.allFinite() && out.hessian.allFinite();
}

}  // namespace detail

namespace {

FaceStretch face_stretch_impl(const MeshTriangle& m, const Vec3& a, const Vec3& b, const Vec3& c,
                              const StretchOptions& options, const FaceMetric* metric,
                              const detail::FaceStretchPlan* plan_in,
                              detail::FaceStretchPlan* plan_out) {
  if (options.integration == StretchIntegration::Exact && !metric &&
      options.direction == StretchDirection::SphereToSurface) {
    // No discrete choices to plan: the closed form is smooth in the corners.
    if (plan_out) *plan_out = detail::FaceStretchPlan{0, false, {0, 0}, false};
    return exact_face_stretch(m, a, b, c, options);
  }
  const Vec3 n = (b - a).cross(c - a);
  PieceVertex v[3] = {
      {a, Vec3(1, 0, 0), n.dot(a)}, {b, Vec3(0, 1, 0), n.dot(b)}, {c, Vec3(0, 0, 1), n.dot(c)}};
  // Longest edge (i, j), opposite corner k (or the plan's edge).
  int e = 0;
  if (plan_in) {
    e = plan_in->split_edge;
  } else {
    const double d01 = (b - a).squaredNorm(), d12 = (c - b).squaredNorm(),
                 d20 = (a - c).squaredNorm();
    if (d12 >= d01 && d12 >= d20)
      e = 1;
    else if (d20 >= d01 && d20 >= d12)
      e = 2;
  }
  const int i = e, j = (e + 1) % 3, k = (e + 2) % 3;
  Accumulator acc;
  // A plan needs the split and the depths only, which depend on chord lengths, not on the
  // pieces' values (it was 1 of the 11 evaluations per face Hessian).
  acc.plan_only = plan_out != nullptr;
  const Vec3& A = v[i].q;
  const Vec3& B = v[j].q;
  const Vec3& C = v[k].q;
  const double ab = A.dot(B), ac = A.dot(C), bc = B.dot(C);
  // Foot of the perpendicular from C onto the great circle AB: proportional to xA + yB.
  const double x = ac - ab * bc;
  const double y = bc - ab * ac;
  const bool split = plan_in ? plan_in->split : (x > 0.0 && y > 0.0);
  int deep0 = 0, deep1 = 0;
  const int force0 = plan_in ? plan_in->depth[0] : -1;
  const int force1 = plan_in ? plan_in->depth[1] : -1;
  if (split && x > 0.0 && y > 0.0) {
    PieceVertex f;
    const Vec3 fx = x * A + y * B;
    f.q = fx.normalized();
    f.bary = (x * v[i].bary + y * v[j].bary) / (x + y);
    f.w = n.dot(f.q);
    integrate_piece(v[i], f, v[k], n, m, options, metric, 0, force0, &deep0, acc);
    integrate_piece(f, v[j], v[k], n, m, options, metric, 0, force1, &deep1, acc);
  } else if (split && plan_in && plan_in->continuous && (x > 0.0 || y > 0.0)) {
    // The planned foot left the edge AB (an angle at A or B became obtuse): its limit, the
    // foot at B (x -> 0) or at A (y -> 0), where one half is the whole triangle and the other
    // vanishes, so the planned quadrature stays continuous across the edge's end.
    integrate_piece(v[i], v[j], v[k], n, m, options, metric, 0, y > 0.0 ? force0 : force1, &deep0,
                    acc);
  } else if (split) {
    acc.energy = acc.plain = acc.linf = kInf;  // the planned split no longer exists
  } else {
    integrate_piece(v[0], v[1], v[2], n, m, options, metric, 0, force0, &deep0, acc);
  }
  if (plan_out) {
    plan_out->split_edge = e;
    plan_out->split = split;
    plan_out->depth[0] = deep0;
    plan_out->depth[1] = deep1;
  }
  FaceStretch r;
  r.energy = acc.energy;
  r.energy_plain = acc.plain;
  r.mesh_area = m.area;
  r.sphere_area = acc.sphere_area;
  r.linf = std::max(acc.linf, std::sqrt(acc.linf_squared));
  if (!std::isfinite(r.energy)) r.energy = r.energy_plain = kInf;
  return r;
}

}  // namespace

FaceStretch face_stretch(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& a,
                         const Vec3& b, const Vec3& c, const StretchOptions& options,
                         const FaceMetric* metric) {
  return face_stretch_impl(detail::mesh_triangle(p0, p1, p2), a, b, c, options, metric, nullptr,
                           nullptr);
}

namespace detail {

MeshTriangleData mesh_triangle(const Vec3& p0, const Vec3& p1, const Vec3& p2) {
  MeshTriangleData m;
  m.l01 = (p1 - p0).squaredNorm();
  m.l12 = (p2 - p1).squaredNorm();
  m.l20 = (p0 - p2).squaredNorm();
  m.area = 0.5 * (p1 - p0).cross(p2 - p0).norm();
  return m;
}

FaceStretch face_stretch(const MeshTriangleData& m, const Vec3& a, const Vec3& b, const Vec3& c,
                         const StretchOptions& options, const FaceMetric* metric) {
  return face_stretch_impl(m, a, b, c, options, metric, nullptr, nullptr);
}

FaceStretch face_stretch_planned(const MeshTriangleData& m, const Vec3& a, const Vec3& b,
                                 const Vec3& c, const StretchOptions& options,
                                 const FaceMetric* metric, const FaceStretchPlan& plan) {
  return face_stretch_impl(m, a, b, c, options, metric, &plan, nullptr);
}

FaceStretchPlan plan_face_stretch(const MeshTriangleData& m, const Vec3& a, const Vec3& b,
                                  const Vec3& c, const StretchOptions& options,
                                  const FaceMetric* metric) {
  FaceStretchPlan plan;
  face_stretch_impl(m, a, b, c, options, metric, nullptr, &plan);
  return plan;
}

}  // namespace detail

std::vector<double> stretch_face_weights(const Mesh& mesh, const StretchOptions& options) {
  std::vector<double> w(mesh.faces.size(), 1.0);
  if (!mesh.hole_faces.empty()) {
    for (std::size_t f = 0; f < w.size(); ++f)
      if (mesh.hole_faces[f]) w[f] = options.hole_face_weight;
  }
  return w;
}

StretchResult measure_stretch(const Mesh& mesh, std::span<const Vec3> sphere_points,
                              const StretchOptions& options) {
  Stopwatch watch;
  const std::string name = mesh.name.empty() ? std::string("mesh") : mesh.name;
  if (sphere_points.size() != mesh.positions.size())
    throw_invalid_input(name + ": " + std::to_string(sphere_points.size()) + " sphere points for " +
                        std::to_string(mesh.positions.size()) +
                        " vertices; pass one sphere point per vertex");
  if (!mesh.hole_faces.empty() && mesh.hole_faces.size() != mesh.faces.size())
    throw_invalid_input(name + ": hole_faces has " + std::to_string(mesh.hole_faces.size()) +
                        " entries for " + std::to_string(mesh.faces.size()) + " faces");
  for (std::size_t v = 0; v < sphere_points.size(); ++v)
    if (!sphere_points[v].allFinite())
      throw_invalid_input(name + ": sphere point " + std::to_string(v) + " is not finite");
  const double area = surface_area(mesh);
  if (!(area > 0.0) || !std::isfinite(area))
    throw_invalid_input(name + ": the surface has no area; nothing to measure");
  const double scale = std::sqrt(kFourPi / area);
  const std::vector<double> weight = stretch_face_weights(mesh, options);

  StretchResult r;
  r.min_spherical_area = mesh.faces.empty() ? 0.0 : kInf;
  if (options.per_face) r.face_stretch.assign(mesh.faces.size(), 0.0);
  // S→M divides by the spherical area (4π); M→S by the planar pieces' area it integrates over,
  // which keeps its efficiency ≤ 1 by Cauchy-Schwarz.
  double e_plain = 0.0, e_all = 0.0, am_w = 0.0, as_w = 0.0, ap_w = 0.0;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const Face& t = mesh.faces[f];
    const Vec3& a = sphere_points[t[0]];
    const Vec3& b = sphere_points[t[1]];
    const Vec3& c = sphere_points[t[2]];
    const double sa = spherical_triangle_area(a, b, c);
    r.spherical_area += sa;
    r.min_spherical_area = std::min(r.min_spherical_area, sa);
    if (!(det3(a, b, c) > 0.0)) ++r.flipped_triangles;
    const FaceStretch fs = face_stretch(scale * mesh.positions[t[0]], scale * mesh.positions[t[1]],
                                        scale * mesh.positions[t[2]], a, b, c, options);
    e_plain += weight[f] * fs.energy_plain;
    e_all += weight[f] * fs.energy;
    am_w += weight[f] * fs.mesh_area;
    as_w += weight[f] * std::max(sa, 0.0);
    ap_w += weight[f] * fs.sphere_area;
    if (weight[f] >= 1.0) r.linf_stretch = std::max(r.linf_stretch, fs.linf);
    if (options.per_face) {
      const double denom =
          options.direction == StretchDirection::SphereToSurface ? fs.mesh_area : fs.sphere_area;
      r.face_stretch[f] = denom > 0.0 ? std::sqrt(fs.energy_plain / denom) : kInf;
    }
  }
  r.energy = e_all;
  if (std::isfinite(e_plain) && e_plain > 0.0 && as_w > 0.0) {
    if (options.direction == StretchDirection::SphereToSurface)
      r.stretch_efficiency = am_w * am_w / (as_w * e_plain);
    else
      r.stretch_efficiency = ap_w * ap_w / (am_w * e_plain);
    r.rms_stretch = 1.0 / std::sqrt(r.stretch_efficiency);
  } else {
    r.stretch_efficiency = 0.0;
    r.rms_stretch = kInf;
  }
  r.seconds = watch.seconds();
  return r;
}

}  // namespace globe
