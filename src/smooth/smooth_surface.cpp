// Evaluation of the single bicubic B-spline patch over the flat-octa lattice, and the fit of its
// control points to a geometry image (interpolation or least squares, both solved on the lattice
// modulo the extension rules so the control points keep the image's symmetry).
#include "globe/smooth/smooth_surface.h"

#include <tbb/parallel_for.h>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <string>

#include "globe/core/error.h"
#include "globe/core/timer.h"
#include "globe/gim/domain_grid.h"
#include "globe/gim/geometry_image.h"

namespace globe {

namespace {

// Uniform cubic B-spline segment weights for t ∈ [0, 1] over control points k−1 … k+2.
inline void basis(double t, double* b, double* d) {
  const double s = 1.0 - t, t2 = t * t, t3 = t2 * t;
  b[0] = s * s * s / 6.0;
  b[1] = (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0;
  b[2] = (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0;
  b[3] = t3 / 6.0;
  d[0] = -0.5 * s * s;
  d[1] = 1.5 * t2 - 2.0 * t;
  d[2] = -1.5 * t2 + t + 0.5;
  d[3] = 0.5 * t2;
}
inline void second_basis(double t, double* dd) {
  dd[0] = 1.0 - t;
  dd[1] = 3.0 * t - 2.0;
  dd[2] = 1.0 - 3.0 * t;
  dd[3] = t;
}

// Lattice cell and local parameter of u ∈ [0, 1] on a lattice of N = 2n cells.
inline void locate(double u, int N, int& k, double& t) {
  const double x = std::clamp(u, 0.0, 1.0) * N;
  k = std::min(static_cast<int>(x), N - 1);
  t = x - k;
}

bool finite(const Vec3& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z());
}

}  // namespace

SmoothFit parse_smooth_fit(std::string_view name) {
  if (name == "interpolate") return SmoothFit::Interpolate;
  if (name == "least-squares" || name == "lsq") return SmoothFit::LeastSquares;
  throw_invalid_input("unknown fit '" + std::string(name) +
                      "'; use 'interpolate' or 'least-squares'");
}

std::string smooth_fit_name(SmoothFit fit) {
  return fit == SmoothFit::Interpolate ? "interpolate" : "least-squares";
}

std::array<Vec2, 4> SmoothSurface::cone_points() {
  return {Vec2(0.0, 0.5), Vec2(1.0, 0.5), Vec2(0.5, 0.0), Vec2(0.5, 1.0)};
}

SmoothSurface SmoothSurface::from_control_points(int n, std::vector<Vec3> control) {
  if (n < 1 || n > 4096)
    throw_invalid_input("smooth surface: n = " + std::to_string(n) + " is outside 1 … 4096");
  const int W = 2 * n + 1;
  if (control.size() != static_cast<std::size_t>(W) * W)
    throw_invalid_input("smooth surface: " + std::to_string(control.size()) +
                        " control points, but n = " + std::to_string(n) + " needs " +
                        std::to_string(W) + " x " + std::to_string(W));
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (std::size_t k = 0; k < control.size(); ++k) {
    if (!finite(control[k]))
      throw_invalid_input("smooth surface: control point (" + std::to_string(k % W) + ", " +
                          std::to_string(k / W) + ") is not finite");
    lo = lo.cwiseMin(control[k]);
    hi = hi.cwiseMax(control[k]);
  }
  SmoothSurface s;
  s.n_ = n;
  s.scale_ = std::max((hi - lo).norm(), 1e-300);
  // Points the extension rules identify must be one point, or the patch would tear at the cuts.
  const DomainGrid grid = make_domain_grid(DomainType::FlatOctahedron, n);
  std::vector<Index> first(grid.n_unique(), -1);
  for (Index g = 0; g < grid.n_samples(); ++g) {
    Index& f = first[grid.unique_id[g]];
    if (f < 0) {
      f = g;
      continue;
    }
    const double gap = (control[g] - control[f]).norm();
    if (gap > 1e-12 * s.scale_)
      throw_invalid_input("smooth surface: control points (" + std::to_string(g % W) + ", " +
                          std::to_string(g / W) + ") and (" + std::to_string(f % W) + ", " +
                          std::to_string(f / W) + ") are one point across the cut but differ by " +
                          std::to_string(gap) + "; the grid is not a flat-octa control grid");
    control[g] = control[f];
  }
  s.control_ = std::move(control);
  const int P = W + 2;
  s.padded_.resize(static_cast<std::size_t>(P) * P);
  for (int y = -1; y <= W; ++y)
    for (int x = -1; x <= W; ++x)
      s.padded_[static_cast<std::size_t>(y + 1) * P + (x + 1)] =
          s.control_[extended_index(DomainType::FlatOctahedron, n, 0, x, y)];
  return s;
}

SurfacePoint SmoothSurface::evaluate(double u, double v) const {
  const int N = 2 * n_;
  int kx, ky;
  double tx, ty;
  locate(u, N, kx, tx);
  locate(v, N, ky, ty);
  double bx[4], dx[4], by[4], dy[4];
  basis(tx, bx, dx);
  basis(ty, by, dy);
  Vec3 p = Vec3::Zero(), pu = Vec3::Zero(), pv = Vec3::Zero();
  for (int b = 0; b < 4; ++b) {
    const Vec3* row = &padded(kx - 1, ky - 1 + b);
    Vec3 r = Vec3::Zero(), ru = Vec3::Zero();
    for (int a = 0; a < 4; ++a) {
      r += bx[a] * row[a];
      ru += dx[a] * row[a];
    }
    p += by[b] * r;
    pu += by[b] * ru;
    pv += dy[b] * r;
  }
  SurfacePoint out;
  out.position = p;
  out.du = pu * N;
  out.dv = pv * N;
  const Vec3 c = out.du.cross(out.dv);
  // At a cone point both derivatives vanish (up to rounding): |c| carries no direction there and
  // the normal comes from the second derivatives. The points are recognised by their exact
  // parameters (as the GLSL evaluator does), and any other point where c vanishes falls back too.
  const double x = kx + tx, y = ky + ty;
  const bool cone = ((x == 0 || x == N) && y == n_) || ((y == 0 || y == N) && x == n_);
  const double tiny = 1e-20 * scale_ * scale_;
  out.normal = !cone && c.norm() > tiny ? Vec3(c.normalized()) : cone_normal(u, v, out);
  return out;
}

Vec3 SmoothSurface::cone_normal(double u, double v, const SurfacePoint& p) const {
  // S_u ≈ A a + B b, S_v ≈ B a + C b around the point: S_u × S_v = a² A×B + ab A×C + b² B×C,
  // whose mean over a circle is (A×B + B×C) / 2.
  const SurfaceSecondDerivatives d = second_derivatives(u, v);
  const Vec3 m = d.duu.cross(d.duv) + d.duv.cross(d.dvv);
  if (m.norm() > 1e-300) return m.normalized();
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& q : control_) centroid += q;
  centroid /= static_cast<double>(control_.size());
  const Vec3 r = p.position - centroid;
  return r.norm() > 0 ? Vec3(r.normalized()) : Vec3(0, 0, 1);
}

SurfaceSecondDerivatives SmoothSurface::second_derivatives(double u, double v) const {
  const int N = 2 * n_;
  int kx, ky;
  double tx, ty;
  locate(u, N, kx, tx);
  locate(v, N, ky, ty);
  double bx[4], dx[4], ddx[4], by[4], dy[4], ddy[4];
  basis(tx, bx, dx);
  basis(ty, by, dy);
  second_basis(tx, ddx);
  second_basis(ty, ddy);
  Vec3 puu = Vec3::Zero(), puv = Vec3::Zero(), pvv = Vec3::Zero();
  for (int b = 0; b < 4; ++b) {
    const Vec3* row = &padded(kx - 1, ky - 1 + b);
    Vec3 r = Vec3::Zero(), ru = Vec3::Zero(), ruu = Vec3::Zero();
    for (int a = 0; a < 4; ++a) {
      r += bx[a] * row[a];
      ru += dx[a] * row[a];
      ruu += ddx[a] * row[a];
    }
    puu += by[b] * ruu;
    puv += dy[b] * ru;
    pvv += ddy[b] * r;
  }
  const double N2 = static_cast<double>(N) * N;
  return {puu * N2, puv * N2, pvv * N2};
}

void SmoothSurface::evaluate(std::span<const Vec2> uv, std::span<SurfacePoint> out) const {
  if (uv.size() != out.size())
    throw_invalid_input("SmoothSurface::evaluate: " + std::to_string(uv.size()) +
                        " parameters but room for " + std::to_string(out.size()) + " points");
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, uv.size(), 4096),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t k = r.begin(); k < r.end(); ++k)
                        out[k] = evaluate(uv[k].x(), uv[k].y());
                    });
}

// ---- fitting

namespace {

using SpMat = Eigen::SparseMatrix<double, Eigen::RowMajor>;

// The lattice modulo the extension rules: one unknown per distinct domain point of the flat-octa
// grid at n, its representative grid position, and its share of the torus measure (½ at the four
// cone points, whose stabilizer under the rotations has order 2; 1 elsewhere).
struct Quotient {
  int n = 0;
  DomainGrid grid;
  std::vector<Index> rep;  // unique id → grid index of its first occurrence
  std::vector<double> weight;
};

Quotient make_quotient(int n) {
  Quotient q;
  q.n = n;
  q.grid = make_domain_grid(DomainType::FlatOctahedron, n);
  q.rep.assign(q.grid.n_unique(), -1);
  for (Index s = 0; s < q.grid.n_samples(); ++s)
    if (q.rep[q.grid.unique_id[s]] < 0) q.rep[q.grid.unique_id[s]] = s;
  q.weight.assign(q.grid.n_unique(), 1.0);
  const int W = 2 * n + 1;
  for (auto [i, j] : {std::pair{0, n}, std::pair{2 * n, n}, std::pair{n, 0}, std::pair{n, 2 * n}})
    q.weight[q.grid.unique_id[j * W + i]] = 0.5;
  return q;
}

Index lattice_uid(const Quotient& q, int i, int j) {
  return q.grid.unique_id[extended_index(DomainType::FlatOctahedron, q.n, 0, i, j)];
}

// 1D B-spline weights of a fine lattice position f on the coarse lattice (fine spacing ½ coarse,
// or equal when ratio = 1): first coarse index and weights.
int fine_weights(int f, int ratio, double* w) {
  if (ratio == 1 || f % 2 == 0) {
    w[0] = 1.0 / 6, w[1] = 4.0 / 6, w[2] = 1.0 / 6, w[3] = 0.0;
    return f / ratio - 1;
  }
  w[0] = 1.0 / 48, w[1] = 23.0 / 48, w[2] = 23.0 / 48, w[3] = 1.0 / 48;
  return (f - 1) / 2 - 1;
}

// E: coarse control unknowns → the surface at the fine samples (rows: fine unique samples).
SpMat evaluation_matrix(const Quotient& fine, const Quotient& coarse, int ratio) {
  const int W = 2 * fine.n + 1;
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(fine.rep.size() * 16);
  for (Index s = 0; s < static_cast<Index>(fine.rep.size()); ++s) {
    const int i = fine.rep[s] % W, j = fine.rep[s] / W;
    double wx[4], wy[4];
    const int kx = fine_weights(i, ratio, wx), ky = fine_weights(j, ratio, wy);
    for (int b = 0; b < 4; ++b)
      for (int a = 0; a < 4; ++a)
        if (wx[a] * wy[b] != 0.0)
          t.emplace_back(s, lattice_uid(coarse, kx + a, ky + b), wx[a] * wy[b]);
  }
  SpMat E(static_cast<Index>(fine.rep.size()), static_cast<Index>(coarse.rep.size()));
  E.setFromTriplets(t.begin(), t.end());
  return E;
}

}  // namespace

SmoothFitResult fit_smooth_surface(int n, std::span<const Vec3> samples,
                                   const SmoothFitOptions& options, const Progress& progress) {
  Stopwatch timer;
  if (n < 1 || n > 4096)
    throw_invalid_input("smooth fit: n = " + std::to_string(n) + " is outside 1 … 4096");
  const int W = 2 * n + 1;
  if (samples.size() != static_cast<std::size_t>(W) * W)
    throw_invalid_input("smooth fit: " + std::to_string(samples.size()) +
                        " samples, but a flat-octa image at n = " + std::to_string(n) + " has " +
                        std::to_string(W) + " x " + std::to_string(W));
  const bool lsq = options.fit == SmoothFit::LeastSquares;
  if (lsq && (n < 2 || n % 2 != 0))
    throw_invalid_input(
        "smooth fit: least squares fits a control grid at n / 2, so the image's n "
        "must be even and at least 2 (it is " +
        std::to_string(n) + "); use --fit interpolate");
  report_progress(progress, "smooth fit", 0.0);
  const Quotient fine = make_quotient(n);
  const Index nf = static_cast<Index>(fine.rep.size());
  // The samples per distinct point; duplicates across the cuts must agree.
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const Vec3& p : samples) {
    if (!finite(p)) throw_invalid_input("smooth fit: the geometry image has a non-finite sample");
    lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  }
  const double size = std::max((hi - lo).norm(), 1e-300);
  Eigen::MatrixX3d P(nf, 3);
  for (Index s = 0; s < fine.grid.n_samples(); ++s) {
    const Index u = fine.grid.unique_id[s];
    const Vec3& r = samples[fine.rep[u]];
    if ((samples[s] - r).norm() > 1e-6 * size)
      throw_invalid_input("smooth fit: samples (" + std::to_string(s % W) + ", " +
                          std::to_string(s / W) + ") and (" + std::to_string(fine.rep[u] % W) +
                          ", " + std::to_string(fine.rep[u] / W) +
                          ") are one point of the flat octahedron but differ by " +
                          std::to_string((samples[s] - r).norm()) +
                          "; the image is not a flat-octa geometry image");
    if (s == fine.rep[u]) P.row(u) = r.transpose();
  }

  const int nc = lsq ? n / 2 : n;
  const Quotient coarse = lsq ? make_quotient(nc) : Quotient{};
  const Quotient& cq = lsq ? coarse : fine;
  const SpMat E = evaluation_matrix(fine, cq, lsq ? 2 : 1);
  // Both systems are made symmetric positive definite with the torus measure M: interpolation
  // solves (M E) C = M P (E is M-self-adjoint); least squares solves Eᵀ M E C = Eᵀ M P.
  Eigen::VectorXd m = Eigen::Map<const Eigen::VectorXd>(fine.weight.data(), nf);
  SpMat A;
  Eigen::MatrixX3d rhs;
  if (!lsq) {
    A = m.asDiagonal() * E;
    rhs = m.asDiagonal() * P;
  } else {
    const SpMat Et = E.transpose();
    A = Et * m.asDiagonal() * E;
    rhs = Et * (m.asDiagonal() * P);
  }
  report_progress(progress, "smooth fit", 0.2);
  Eigen::ConjugateGradient<SpMat, Eigen::Lower | Eigen::Upper> cg;
  cg.setTolerance(options.tolerance);
  cg.setMaxIterations(options.max_iterations);
  cg.compute(A);
  Eigen::MatrixX3d C(A.rows(), 3);
  SmoothFitResult result;
  result.fit = options.fit;
  for (int c = 0; c < 3; ++c) {
    // Start from the samples themselves (interpolation) or their coarse counterparts: close.
    Eigen::VectorXd guess(A.rows());
    for (Index k = 0; k < A.rows(); ++k) {
      const int Wc = 2 * nc + 1;
      const Index g = cq.rep[k];
      const int i = g % Wc, j = g / Wc;
      guess[k] = P(fine.grid.unique_id[(lsq ? 2 * j : j) * W + (lsq ? 2 * i : i)], c);
    }
    C.col(c) = cg.solveWithGuess(rhs.col(c), guess);
    result.iterations = std::max(result.iterations, static_cast<int>(cg.iterations()));
    result.residual = std::max(result.residual, cg.error());
    if (cg.info() != Eigen::Success && cg.error() > options.tolerance) result.converged = false;
    report_progress(progress, "smooth fit", 0.2 + 0.25 * (c + 1));
  }
  const Eigen::MatrixX3d fitted = E * C;
  double max_err = 0.0, sum2 = 0.0;
  for (Index s = 0; s < nf; ++s) {
    const double e = (fitted.row(s) - P.row(s)).norm();
    max_err = std::max(max_err, e);
    sum2 += e * e;
  }
  result.max_sample_error = max_err;
  result.rms_sample_error = std::sqrt(sum2 / nf);
  const int Wc = 2 * nc + 1;
  std::vector<Vec3> control(static_cast<std::size_t>(Wc) * Wc);
  for (std::size_t g = 0; g < control.size(); ++g)
    control[g] = C.row(cq.grid.unique_id[g]).transpose();
  result.surface = SmoothSurface::from_control_points(nc, std::move(control));
  result.seconds = timer.seconds();
  report_progress(progress, "smooth fit", 1.0);
  return result;
}

}  // namespace globe
