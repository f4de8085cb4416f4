#include "sphere/detail/newton_assembly.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "sphere/detail/exact_stretch_derivatives.h"
#include "sphere/detail/parallel.h"
#include "sphere/detail/stretch_plan.h"

namespace globe::detail {
namespace {

// Faces per chunk of the Hessian loop: the per-face 6×6 buffers of a whole igea final level were
// 77 MB, and first-touch page faults of such buffers are expensive.
constexpr Index kChunk = 16384;
// Face loops below this size run serially (a task arena costs more than it saves).
constexpr Index kSerialFaces = 2048;
// Finite-difference step as a fraction of the face's reach (its shortest chord or its flip
// distance, where the energy has a pole): short enough for the O(h²) error, long enough that
// rounding (ε / h² relative in a second difference) stays ~1e-8.
constexpr double kStep = 1e-4;
// The exact Hessian's step (polish to a decrement of 1e-14 needs the gradient's O(h²) error
// smaller), with its reach allowed up to 10× the flip distance.
constexpr double kExactStep = 1e-5;
constexpr double kExactReach = 10.0;
// Clamped eigenvalues are raised to this fraction of the face's largest: positive definite
// without changing the well-curved directions.
constexpr double kEigenFloor = 1e-8;
// Diagonal shift of the assembled projected Hessian (relative to its largest diagonal entry, and
// to each entry): makes the rotations' null space factorizable without moving the steps.
constexpr double kShiftOfMax = 1e-9;
constexpr double kShiftOfEntry = 1e-12;
// The three edges (i, j) of a face, m = edge index; chord m is |q_i − q_j|².
constexpr int kEdge[3][2] = {{0, 1}, {1, 2}, {2, 0}};

template <class F>
void parallel_faces(Index n, int threads, const F& body) {
  parallel_range(0, n, n < kSerialFaces ? 1 : threads, body);
}

// The face's reach: its shortest chord, or the distance to its flip if that is shorter. On a
// cap the flip is far closer than a chord (a cow face with chords 0.16–0.33 had ℓ = 1.7e-4), and
// a step a tenth of the way to the pole made the gradient 1.6 % wrong.
double face_reach(const Vec3 s[3]) {
  const double c2 = std::min(
      {(s[1] - s[0]).squaredNorm(), (s[2] - s[1]).squaredNorm(), (s[0] - s[2]).squaredNorm()});
  const double flip = flip_distance(s);
  return flip > 0.0 ? std::min(std::sqrt(c2), flip) : std::sqrt(c2);
}

double step_length(const Vec3 s[3], bool exact) {
  const double reach = face_reach(s);
  if (!exact) return kStep * reach;
  const double c = std::sqrt(std::min(
      {(s[1] - s[0]).squaredNorm(), (s[2] - s[1]).squaredNorm(), (s[0] - s[2]).squaredNorm()}));
  return kExactStep * std::min(c, kExactReach * reach);
}

// One face's energy at tangent offsets x (q_i = normalize(s_i + x_2i u_i + x_2i+1 w_i)), on the
// quadrature planned at x = 0 (stretch_plan.h: a difference across a plan's jump is garbage).
struct FaceEnergy {
  const Vec3* s;
  const Vec3* u;
  const Vec3* w;
  double weight;
  const StretchOptions& stretch;
  const FaceMetric* metric;
  MeshTriangleData mt;
  FaceStretchPlan plan;

  FaceEnergy(const Vec3 p[3], const Vec3 s_[3], const Vec3 u_[3], const Vec3 w_[3], double wt,
             const StretchOptions& st, const FaceMetric* me)
      : s(s_),
        u(u_),
        w(w_),
        weight(wt),
        stretch(st),
        metric(me),
        mt(mesh_triangle(p[0], p[1], p[2])) {
    // The exact integral has no discrete choices: its plan is unused and costs an evaluation.
    if (me || st.integration != StretchIntegration::Exact ||
        st.direction != StretchDirection::SphereToSurface)
      plan = plan_face_stretch(mt, s_[0], s_[1], s_[2], st, me);
  }

  double operator()(const Vec6& x) const {
    Vec3 q[3];
    for (int i = 0; i < 3; ++i) q[i] = (s[i] + x[2 * i] * u[i] + x[2 * i + 1] * w[i]).normalized();
    return weight * face_stretch_planned(mt, q[0], q[1], q[2], stretch, metric, plan).energy;
  }
};

// Gradient and Hessian in the six tangent coordinates by central differences: 28 evaluations
// (central_mixed: 43, mixed partials to O(h²)). The path for faces with a sphere metric (no
// rotation invariance) and the fallback of face_derivatives_shape.
bool face_derivatives_full(const FaceEnergy& e, double h, Vec6& g, Mat6& H, bool central_mixed) {
  const double f0 = e(Vec6::Zero());
  if (!std::isfinite(f0)) return false;
  double fp[6], fm[6];
  for (int k = 0; k < 6; ++k) {
    Vec6 x = Vec6::Zero();
    x[k] = h;
    fp[k] = e(x);
    fm[k] = e(-x);
    if (!std::isfinite(fp[k]) || !std::isfinite(fm[k])) return false;
    g[k] = (fp[k] - fm[k]) / (2 * h);
    H(k, k) = (fp[k] - 2 * f0 + fm[k]) / (h * h);
  }
  for (int k = 0; k < 6; ++k)
    for (int l = k + 1; l < 6; ++l) {
      Vec6 x = Vec6::Zero();
      x[k] = h;
      x[l] = h;
      const double fpp = e(x);
      if (!std::isfinite(fpp)) return false;
      double second = fpp - fp[k] - fp[l] + f0;
      if (central_mixed) {
        const double fmm = e(-x);
        if (!std::isfinite(fmm)) return false;
        second = 0.5 * (fpp - fp[k] - fp[l] + 2.0 * f0 - fm[k] - fm[l] + fmm);
      }
      H(k, l) = H(l, k) = second / (h * h);
    }
  return true;
}

// The chords' derivatives at x = 0: J = ∂c/∂x (∂c_ij/∂x_ik = −2 t_ik·s_j, t_i0 = u_i, t_i1 = w_i)
// and the bilinear form of their second derivatives, B(a, b)_m = aᵀ ∇²c_m b
// (∂²c_ij/∂x_ik∂x_il = 2 δ_kl s_i·s_j, ∂²c_ij/∂x_ik∂x_jl = −2 t_ik·t_jl).
struct ChordDerivatives {
  Eigen::Matrix<double, 3, 6> J = Eigen::Matrix<double, 3, 6>::Zero();
  double sdot[3];        // s_i·s_j of edge m
  double tdot[3][2][2];  // t_ik·t_jl of edge m

  ChordDerivatives(const Vec3 s[3], const Vec3 u[3], const Vec3 w[3]) {
    const Vec3* t[3][2] = {{&u[0], &w[0]}, {&u[1], &w[1]}, {&u[2], &w[2]}};
    for (int m = 0; m < 3; ++m) {
      const int i = kEdge[m][0], j = kEdge[m][1];
      sdot[m] = s[i].dot(s[j]);
      for (int k = 0; k < 2; ++k) {
        J(m, 2 * i + k) = -2.0 * t[i][k]->dot(s[j]);
        J(m, 2 * j + k) = -2.0 * s[i].dot(*t[j][k]);
        for (int l = 0; l < 2; ++l) tdot[m][k][l] = t[i][k]->dot(*t[j][l]);
      }
    }
  }

  Eigen::Vector3d B(const Vec6& a, const Vec6& b) const {
    Eigen::Vector3d r;
    for (int m = 0; m < 3; ++m) {
      const int i = kEdge[m][0], j = kEdge[m][1];
      double x = 2.0 * sdot[m] *
                 (a[2 * i] * b[2 * i] + a[2 * i + 1] * b[2 * i + 1] + a[2 * j] * b[2 * j] +
                  a[2 * j + 1] * b[2 * j + 1]);
      for (int k = 0; k < 2; ++k)
        for (int l = 0; l < 2; ++l)
          x -= 2.0 * tdot[m][k][l] * (a[2 * i + k] * b[2 * j + l] + b[2 * i + k] * a[2 * j + l]);
      r[m] = x;
    }
    return r;
  }

  // H = Jᵀ He J + Σ_m ge_m ∇²c_m: the chain rule from chord space to tangent coordinates.
  Mat6 chain(const Eigen::Matrix3d& He, const Eigen::Vector3d& ge) const {
    Mat6 H = J.transpose() * He * J;
    for (int m = 0; m < 3; ++m) {
      const int i = kEdge[m][0], j = kEdge[m][1];
      for (int k = 0; k < 2; ++k) {
        H(2 * i + k, 2 * i + k) += ge[m] * 2.0 * sdot[m];
        H(2 * j + k, 2 * j + k) += ge[m] * 2.0 * sdot[m];
        for (int l = 0; l < 2; ++l) {
          const double x = ge[m] * -2.0 * tdot[m][k][l];
          H(2 * i + k, 2 * j + l) += x;
          H(2 * j + l, 2 * i + k) += x;
        }
      }
    }
    return H;
  }
};

// Projection to positive semi-definite in chord space: the energy depends on x through the three
// chords only, so the directions that matter are J's row space; the other three (the triangle's
// infinitesimal rotations, flat to first order) are dropped. With M = (J Jᵀ)⁻¹, P = Jᵀ M J
// projects onto that row space and P H P = Jᵀ He' J, He' = M J H Jᵀ M: clamping He'’s three
// eigenvalues costs a 3×3 eigen-decomposition instead of a 6×6.
bool project_chord_space(const Eigen::Matrix<double, 3, 6>& J, const Eigen::Matrix3d& M, Mat6& H) {
  const Eigen::Matrix<double, 3, 6> MJ = M * J;
  Eigen::Matrix3d Hr = MJ * H * MJ.transpose();
  Hr = 0.5 * (Hr + Hr.transpose()).eval();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(Hr);
  Eigen::Vector3d lam = es.eigenvalues();
  if (!lam.allFinite()) return false;
  const double lmax = std::max(lam.cwiseAbs().maxCoeff(), 1e-300);
  for (int k = 0; k < 3; ++k) lam[k] = std::max(lam[k], kEigenFloor * lmax);
  const Eigen::Matrix<double, 3, 6> VJ = es.eigenvectors().transpose() * J;
  H = VJ.transpose() * lam.asDiagonal() * VJ;
  return H.allFinite();
}

// Without a metric the energy is invariant under rotations of the sphere: a function e(c) of the
// three squared chords alone. Its chord gradient ge and Hessian He come from 10 evaluations along
// tangent directions v_m of the real triangle that change chord m only, to first order (J v_m =
// d_m e_m, v_m in J's row space; the longest corner move of each v_m is the step h): second
// differences along v pick up ge·B(v, v), the chords' own curvature, which is subtracted. Unlike
// differences in chord space on a canonical triangle rebuilt from the chords (ill-conditioned for
// caps and needles, which then needed the 28 evaluations), these are as well conditioned as the
// energy itself. Then H = Jᵀ He J + Σ ge_m ∇²c_m. exact: the unprojected H as well.
bool face_derivatives_shape(const FaceEnergy& e, const ChordDerivatives& cd, double h, Vec6& g,
                            Mat6& H, bool project, Mat6* exact, bool central_mixed) {
  const Eigen::Matrix<double, 3, 6>& J = cd.J;
  Eigen::Matrix3d M;
  bool invertible = false;
  double det = 0.0;
  (J * J.transpose()).eval().computeInverseAndDetWithCheck(M, det, invertible);
  if (!invertible || !(det > 0.0)) return false;
  const Eigen::Matrix<double, 6, 3> Jp = J.transpose() * M;  // J Jp = I
  Vec6 v[3];
  double d[3], ep[3], em[3];
  for (int m = 0; m < 3; ++m) {
    double big = 0.0;
    for (int i = 0; i < 3; ++i) big = std::max(big, std::hypot(Jp(2 * i, m), Jp(2 * i + 1, m)));
    if (!(big > 0.0) || !std::isfinite(big)) return false;
    d[m] = h / big;
    v[m] = d[m] * Jp.col(m);
    ep[m] = e(v[m]);
    em[m] = e(-v[m]);
    if (!std::isfinite(ep[m]) || !std::isfinite(em[m])) return false;
  }
  const double e0 = e(Vec6::Zero());
  if (!std::isfinite(e0)) return false;
  Eigen::Vector3d ge;
  for (int m = 0; m < 3; ++m) ge[m] = (ep[m] - em[m]) / (2.0 * d[m]);
  g = J.transpose() * ge;
  Eigen::Matrix3d He;
  for (int m = 0; m < 3; ++m)
    He(m, m) = (ep[m] - 2.0 * e0 + em[m] - ge.dot(cd.B(v[m], v[m]))) / (d[m] * d[m]);
  for (int m = 0; m < 3; ++m)
    for (int n = m + 1; n < 3; ++n) {
      const double pp = e(v[m] + v[n]);
      if (!std::isfinite(pp)) return false;
      double second = pp - ep[m] - ep[n] + e0;
      if (central_mixed) {  // to O(h²): the one-sided form errs by O(h) × the third derivatives
        const double mm = e(-v[m] - v[n]);
        if (!std::isfinite(mm)) return false;
        second = 0.5 * (pp - ep[m] - ep[n] + 2.0 * e0 - em[m] - em[n] + mm);
      }
      He(m, n) = He(n, m) = (second - ge.dot(cd.B(v[m], v[n]))) / (d[m] * d[n]);
    }
  H = cd.chain(He, ge);
  if (exact) *exact = H;
  if (!project) return H.allFinite();
  return project_chord_space(J, M, H);
}

// The exact integral's energy is a closed form in the three chords: its chord gradient ge and
// Hessian He in closed form (exact_stretch_derivatives.h), chained to tangent coordinates,
// H = Jᵀ He J + Σ ge_m ∇²c_m. One evaluation instead of 10 (28 for caps), and no step error.
bool face_derivatives_closed_form(const MeshTriangleData& mt, const Vec3 s[3],
                                  const ChordDerivatives& cd, double weight,
                                  const StretchOptions& stretch, Vec6& g, Mat6& H) {
  ChordEnergyDerivatives d;
  if (!exact_chord_derivatives(mt, s[0], s[1], s[2], stretch, d)) return false;
  const Eigen::Vector3d ge = weight * d.gradient;
  g = cd.J.transpose() * ge;
  H = cd.chain(weight * d.hessian, ge);
  return g.allFinite() && H.allFinite();
}

bool has_closed_form(const StretchOptions& st, const FaceMetric* metric) {
  return !metric && st.integration == StretchIntegration::Exact &&
         st.direction == StretchDirection::SphereToSurface;
}

// The chord-space projection of a closed-form H (false where J Jᵀ is singular).
bool project_closed_form(const ChordDerivatives& cd, Mat6& H) {
  Eigen::Matrix3d M;
  bool invertible = false;
  double det = 0.0;
  (cd.J * cd.J.transpose()).eval().computeInverseAndDetWithCheck(M, det, invertible);
  if (!invertible || !(det > 0.0)) return false;
  return project_chord_space(cd.J, M, H);
}

// A cap: the planar triangle through the three points has an angle above 120°. Two of its
// chords then change almost together, the shape directions get long against the chord changes
// they make, and the fourth-order terms of the differences dominate (Hessian error 2.5e-3 at
// 120°, 1.5e-2 at 140°, 0.1 at 160°; needles stay at 1e-6 against the 28 evaluations): caps take
// the 28-evaluation path.
constexpr double kCapCosine = -0.5;

bool is_cap(const Vec3 s[3]) {
  for (int k = 0; k < 3; ++k) {
    const Vec3 a = s[(k + 1) % 3] - s[k], b = s[(k + 2) % 3] - s[k];
    if (a.dot(b) < kCapCosine * a.norm() * b.norm()) return true;
  }
  return false;
}

// Projected Newton on the whole 6×6: its eigenvalues clamped positive.
void clamp_eigenvalues(Mat6& H) {
  Eigen::SelfAdjointEigenSolver<Mat6> es(H);
  Vec6 lam = es.eigenvalues();
  const double lmax = std::max(lam.cwiseAbs().maxCoeff(), 1e-300);
  for (int k = 0; k < 6; ++k) lam[k] = std::max(lam[k], kEigenFloor * lmax);
  H = es.eigenvectors() * lam.asDiagonal() * es.eigenvectors().transpose();
}

}  // namespace

double flip_distance(const Vec3 s[3]) {
  const double det = s[0].dot(s[1].cross(s[2]));
  const double arm =
      std::max({s[0].cross(s[1]).norm(), s[1].cross(s[2]).norm(), s[2].cross(s[0]).norm(), 1e-300});
  return det / arm;
}

Pattern build_pattern_matrix(const std::vector<Face>& faces, Index nf, const std::vector<int>& var,
                             int n_unknowns) {
  // Built directly in compressed-column form (no triplets: at 70k faces those were 40 MB of
  // first-touch pages and 40 % of the run's page faults). Column pair (2k, 2k+1) of free
  // vertex v holds rows 2u, 2u+1 for u in v's closed neighbourhood, sorted.
  const Index nv = static_cast<Index>(var.size());
  std::vector<int> start(static_cast<std::size_t>(nv) + 1, 0);
  for (Index f = 0; f < nf; ++f)
    for (Index c : faces[f]) start[c + 1] += 3;
  for (Index v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<int> nbr(static_cast<std::size_t>(start[nv]));
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (Index f = 0; f < nf; ++f)
    for (Index c : faces[f])
      for (Index u : faces[f]) nbr[fill[c]++] = u;
  std::vector<int> count(nv, 0);  // unique free neighbours (incl. v) after compaction
  for (Index v = 0; v < nv; ++v) {
    int* lo = nbr.data() + start[v];
    int* hi = nbr.data() + start[v + 1];
    std::sort(lo, hi);
    hi = std::unique(lo, hi);
    hi = std::remove_if(lo, hi, [&](int u) { return var[u] < 0; });
    // Rows of a column sorted by unknown (var need not follow the vertex order).
    std::sort(lo, hi, [&](int a, int b) { return var[a] < var[b]; });
    count[v] = static_cast<int>(hi - lo);
  }
  Pattern p;
  // Lower triangle only (CHOLMOD reads no other): column 2k holds rows 2u, 2u+1 of the
  // neighbours u with var[u] >= k, column 2k+1 the same minus row 2k.
  std::int64_t nnz = 0;
  std::vector<Index> vertex_of(static_cast<std::size_t>(n_unknowns / 2));
  for (Index v = 0; v < nv; ++v)
    if (var[v] >= 0) vertex_of[var[v]] = v;
  std::vector<int> lower(static_cast<std::size_t>(n_unknowns / 2));  // first row with var >= k
  for (int k = 0; k < n_unknowns / 2; ++k) {
    const Index v = vertex_of[k];
    const int* lo = nbr.data() + start[v];
    const int* at_k =
        std::lower_bound(lo, lo + count[v], k, [&](int u, int kk) { return var[u] < kk; });
    lower[k] = static_cast<int>(at_k - lo);
    nnz += 4 * static_cast<std::int64_t>(count[v] - lower[k]) - 1;
  }
  p.matrix.resize(n_unknowns, n_unknowns);
  p.matrix.resizeNonZeros(static_cast<Eigen::Index>(nnz));
  int* outer = p.matrix.outerIndexPtr();
  int* inner = p.matrix.innerIndexPtr();
  double* values = p.matrix.valuePtr();
  int at = 0;
  p.diagonal_slot.resize(n_unknowns);
  for (int k = 0; k < n_unknowns / 2; ++k) {  // columns in unknown order
    const Index v = vertex_of[k];
    for (int j = 0; j < 2; ++j) {
      outer[2 * k + j] = at;
      p.diagonal_slot[2 * k + j] = at;  // the diagonal is each column's first row
      for (int q = lower[k]; q < count[v]; ++q) {
        const int ku = var[nbr[start[v] + q]];
        if (ku != k || j == 0) {
          inner[at] = 2 * ku;
          values[at++] = 0.0;
        }
        inner[at] = 2 * ku + 1;
        values[at++] = 0.0;
      }
    }
  }
  outer[n_unknowns] = at;
  return p;
}

void assign_face_slots(Pattern& p, const std::vector<Face>& faces, Index nf,
                       const std::vector<int>& var) {
  const int* outer = p.matrix.outerIndexPtr();
  const int* inner = p.matrix.innerIndexPtr();
  p.slot.resize(static_cast<std::size_t>(nf) * 9);
  for (Index f = 0; f < nf; ++f) {
    int* slot = &p.slot[static_cast<std::size_t>(f) * 9];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        const int va = var[faces[f][a]], vb = var[faces[f][b]];
        if (va < 0 || vb < 0 || va < vb) {
          slot[3 * a + b] = -1;
          continue;
        }
        const int* lo = inner + outer[2 * vb];
        const int* hi = inner + outer[2 * vb + 1];
        slot[3 * a + b] = static_cast<int>(std::lower_bound(lo, hi, 2 * va) - inner);
      }
  }
}

bool face_derivatives(const Vec3 p[3], const Vec3 s[3], const Vec3 u[3], const Vec3 w[3],
                      double weight, const StretchOptions& stretch, const FaceMetric* metric,
                      FaceDerivativeMethod method, Vec6& g, Mat6& H) {
  if (method == FaceDerivativeMethod::ClosedForm) {
    if (!has_closed_form(stretch, metric)) return false;
    return face_derivatives_closed_form(mesh_triangle(p[0], p[1], p[2]), s,
                                        ChordDerivatives(s, u, w), weight, stretch, g, H);
  }
  const FaceEnergy e(p, s, u, w, weight, stretch, metric);
  const double h = step_length(s, false);
  if (method == FaceDerivativeMethod::ShapeDirections && !metric && !is_cap(s))
    return face_derivatives_shape(e, ChordDerivatives(s, u, w), h, g, H, false, nullptr, false);
  return face_derivatives_full(e, h, g, H, false);
}

NewtonAssembler::NewtonAssembler(Index n_faces)
    : grad_(std::min<Index>(n_faces, kChunk)), hess_(std::min<Index>(n_faces, kChunk)) {}

// Face f's gradient and projected Hessian (and the unprojected one) into its chunk slots; zeros
// where the energy is not finite nearby (such a face cannot steer the step).
void NewtonAssembler::face_terms(const AssemblyInput& in, Index f, Index c0) {
  const Face& t = (*in.faces)[f];
  const Vec3 s[3] = {in.sphere[t[0]], in.sphere[t[1]], in.sphere[t[2]]};
  const Vec3 u[3] = {in.U[t[0]], in.U[t[1]], in.U[t[2]]};
  const Vec3 w[3] = {in.W[t[0]], in.W[t[1]], in.W[t[2]]};
  const Vec3 p[3] = {in.positions[t[0]], in.positions[t[1]], in.positions[t[2]]};
  const FaceMetric* metric = in.face_metric ? &in.face_metric[f] : nullptr;
  Vec6& g = grad_[f - c0];
  Mat6& H = hess_[f - c0];
  Mat6* hx = in.exact ? &hess_exact_[f - c0] : nullptr;
  auto zero = [&] {
    g.setZero();
    H.setZero();
    if (hx) hx->setZero();
  };
  if (has_closed_form(*in.stretch, metric)) {
    const ChordDerivatives cd(s, u, w);
    if (!face_derivatives_closed_form(mesh_triangle(p[0], p[1], p[2]), s, cd, in.face_weight[f],
                                      *in.stretch, g, H))
      return zero();
    if (hx) *hx = H;
    // Caps keep the 6×6 clamp (as with the 28 differences they took before).
    if (in.chord_projection && !is_cap(s) && project_closed_form(cd, H)) return;
    clamp_eigenvalues(H);
    return;
  }
  const FaceEnergy e(p, s, u, w, in.face_weight[f], *in.stretch, metric);
  const double h = step_length(s, in.exact);
  bool ok = !metric && !is_cap(s) &&
            face_derivatives_shape(e, ChordDerivatives(s, u, w), h, g, H, in.chord_projection, hx,
                                   in.exact);
  if (ok && in.chord_projection) return;
  if (!ok) ok = face_derivatives_full(e, h, g, H, in.exact);
  if (!ok) return zero();
  if (hx) *hx = H;
  clamp_eigenvalues(H);
}

void NewtonAssembler::assemble(const AssemblyInput& in, Pattern& pattern, Eigen::VectorXd& G,
                               std::vector<double>* exact_values) {
  const std::vector<Face>& faces = *in.faces;
  const std::vector<int>& var = *in.var;
  const Index nf = in.n_faces;
  SpMat& H = pattern.matrix;
  double* values = H.valuePtr();
  const int* outer = H.outerIndexPtr();
  G.setZero();
  std::fill(values, values + H.nonZeros(), 0.0);
  if (in.exact) {
    hess_exact_.resize(hess_.size());
    exact_values->assign(static_cast<std::size_t>(H.nonZeros()), 0.0);
  }
  // Face terms in parallel into per-face slots of a chunk, then added in face order.
  for (Index c0 = 0; c0 < nf; c0 += kChunk) {
    const Index c1 = std::min<Index>(nf, c0 + kChunk);
    parallel_range(c0, c1, nf >= kSerialFaces ? in.threads : 1,
                   [&](Index f) { face_terms(in, f, c0); });
    for (Index f = c0; f < c1; ++f) {
      const Face& t = faces[f];
      const Vec6& gf = grad_[f - c0];
      for (int a = 0; a < 3; ++a) {
        const int va = var[t[a]];
        if (va < 0) continue;
        G[2 * va] += gf[2 * a];
        G[2 * va + 1] += gf[2 * a + 1];
      }
      const int* slot = &pattern.slot[static_cast<std::size_t>(f) * 9];
      auto scatter = [&](const Mat6& hf, double* into) {
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) {
            const int at = slot[3 * a + b];
            if (at < 0) continue;
            const int vb = var[t[b]];
            // Column 2vb+1 lacks column 2vb's row 2vb: row r sits stride further on.
            const int stride = outer[2 * vb + 1] - outer[2 * vb] - 1;
            into[at] += hf(2 * a, 2 * b);
            into[at + 1] += hf(2 * a + 1, 2 * b);
            if (a != b) into[at + stride] += hf(2 * a, 2 * b + 1);
            into[at + stride + 1] += hf(2 * a + 1, 2 * b + 1);
          }
      };
      scatter(hess_[f - c0], values);
      if (in.exact) scatter(hess_exact_[f - c0], exact_values->data());
    }
  }
  const int n = static_cast<int>(pattern.diagonal_slot.size());
  double dmax = 1e-300;
  for (int i = 0; i < n; ++i) dmax = std::max(dmax, values[pattern.diagonal_slot[i]]);
  for (int i = 0; i < n; ++i) {
    double& d = values[pattern.diagonal_slot[i]];
    d += kShiftOfMax * dmax + kShiftOfEntry * d;
  }
}

}  // namespace globe::detail
