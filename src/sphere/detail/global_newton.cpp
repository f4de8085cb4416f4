#include "sphere/detail/global_newton.h"

#include <Eigen/CholmodSupport>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>

#include "globe/core/huge_pages.h"
#include "globe/core/timer.h"
#include "sphere/detail/parallel.h"
#include "sphere/detail/stretch_plan.h"
#include "sphere/detail/tangent_basis.h"

// OpenBLAS (under CHOLMOD's supernodal kernels) splits work by its own thread count, which
// changes the rounding: pin it to one thread while we factorize so results depend only on our
// inputs. Weak: with another BLAS these are null and nothing is pinned. CHOLMOD's own OpenMP
// loops (4 threads, compiled in, around every large supernode) only scatter and gather; on two
// cores their fork/join and spinning cost more than they save (bunny final level: 0.71 -> 0.43
// CPU s per factorization when serial, same factor bit for bit), so OpenMP is made inactive
// (max active levels 0) for the duration of a call too.
extern "C" {
void openblas_set_num_threads(int) __attribute__((weak));
int openblas_get_num_threads() __attribute__((weak));
void omp_set_max_active_levels(int) __attribute__((weak));
int omp_get_max_active_levels() __attribute__((weak));
}

namespace globe::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using SpMat = Eigen::SparseMatrix<double>;

// Faces per chunk of the Hessian loop (see global_newton).
constexpr Index kChunk = 16384;

// The first t in (0, reach] where the orientation det[p0 + t d0, p1 + t d1, p2 + t d2] (a cubic
// in t; the normalization onto the sphere does not change its sign) reaches 0, +inf if it stays
// positive on [0, reach] (0 if it is not positive at t = 0). Computed on monotone pieces (split at
// the derivative's roots) by bisection to full precision: a continuous function of the points and
// the step, unlike a bisection of the feasibility test on a fixed grid of t, whose last bit flips
// between inputs that differ in their last bits.
double first_flip(const Vec3 p[3], const Vec3 d[3], double reach) {
  auto det = [](const Vec3& a, const Vec3& b, const Vec3& c) { return a.dot(b.cross(c)); };
  const double c0 = det(p[0], p[1], p[2]);
  const double c1 = det(d[0], p[1], p[2]) + det(p[0], d[1], p[2]) + det(p[0], p[1], d[2]);
  const double c2 = det(d[0], d[1], p[2]) + det(d[0], p[1], d[2]) + det(p[0], d[1], d[2]);
  const double c3 = det(d[0], d[1], d[2]);
  auto P = [&](double t) { return c0 + t * (c1 + t * (c2 + t * c3)); };
  if (!(c0 > 0.0)) return 0.0;
  double br[4] = {0.0, reach, reach, reach};
  int nb = 1;
  // Roots of P' = c1 + 2 c2 t + 3 c3 t² inside (0, reach).
  const double qa = 3.0 * c3, qb = 2.0 * c2, qc = c1;
  if (qa != 0.0) {
    const double disc = qb * qb - 4.0 * qa * qc;
    if (disc >= 0.0) {
      const double sq = std::sqrt(disc);
      const double q = -0.5 * (qb + (qb >= 0.0 ? sq : -sq));
      double r1 = q != 0.0 ? q / qa : 0.0, r2 = q != 0.0 ? qc / q : 0.0;
      if (r1 > r2) std::swap(r1, r2);
      if (r1 > 0.0 && r1 < reach) br[nb++] = r1;
      if (r2 > 0.0 && r2 < reach && r2 != r1) br[nb++] = r2;
    }
  } else if (qb != 0.0) {
    const double r = -qc / qb;
    if (r > 0.0 && r < reach) br[nb++] = r;
  }
  br[nb++] = reach;
  std::sort(br, br + nb);
  for (int k = 0; k + 1 < nb; ++k) {
    double lo = br[k], hi = br[k + 1];
    if (P(hi) > 0.0) continue;
    for (int i = 0; i < 80 && hi - lo > 0.0; ++i) {
      const double mid = 0.5 * (lo + hi);
      if (mid <= lo || mid >= hi) break;
      (P(mid) > 0.0 ? lo : hi) = mid;
    }
    return hi;
  }
  return kInf;
}

// Face loops below this size run serially (the arena costs more than it saves).
template <class F>
void parallel_faces(Index n, int threads, const F& body) {
  parallel_range(0, n, n < 2048 ? 1 : threads, body);
}

// Eigen's supernodal Cholesky with access to CHOLMOD's factor (for huge_page_factor below).
class SupernodalLLT : public Eigen::CholmodSupernodalLLT<SpMat, Eigen::Lower> {
 public:
  cholmod_factor* factor() { return this->m_cholmodFactor; }
};

// Allocates the numeric values of an analysed supernodal factor now and asks the kernel for
// transparent huge pages on them (THP is "madvise" on this VM), before anything touches them.
// With 4 KiB pages the first factorization of each level faulted its factor in page by page
// (igea's final level: 2.1 s instead of 0.7 s for the later ones; a whole igea run took 212k
// minor faults, 82k with this). Numerics unchanged.
void huge_page_factor(cholmod_factor* L, cholmod_common& cc) {
  constexpr std::size_t kHuge = std::size_t{2} << 20;
  if (!L || !L->is_super || L->xtype != CHOLMOD_PATTERN || L->xsize * sizeof(double) < 8 * kHuge)
    return;
  if (!cholmod_change_factor(CHOLMOD_REAL, 1, 1, 1, 1, L, &cc) || !L->x) return;
  advise_huge_pages(L->x, L->xsize * sizeof(double));
}

// The settings are process-wide while jobs may run concurrently (threads of one Python process,
// a batch runner): the first job in pins them and the last one out restores them. Restoring per
// scope let one job factorize with the thread count another had just restored (two concurrent
// parametrizations of one mesh differed by 1.7e-10).
class ScopedSerialBlas {
 public:
  ScopedSerialBlas() {
    std::lock_guard lock(state().mutex);
    if (state().users++ > 0) return;
    if (openblas_get_num_threads && openblas_set_num_threads) {
      state().previous = openblas_get_num_threads();
      openblas_set_num_threads(1);
    }
    if (omp_get_max_active_levels && omp_set_max_active_levels) {
      state().previous_levels = omp_get_max_active_levels();
      omp_set_max_active_levels(0);
    }
  }
  ~ScopedSerialBlas() {
    std::lock_guard lock(state().mutex);
    if (--state().users > 0) return;
    if (state().previous > 0) openblas_set_num_threads(state().previous);
    if (state().previous_levels >= 0) omp_set_max_active_levels(state().previous_levels);
    state().previous = 0;
    state().previous_levels = -1;
  }
  ScopedSerialBlas(const ScopedSerialBlas&) = delete;
  ScopedSerialBlas& operator=(const ScopedSerialBlas&) = delete;

 private:
  struct State {
    std::mutex mutex;
    int users = 0;
    int previous = 0;
    int previous_levels = -1;
  };
  static State& state() {
    static State s;
    return s;
  }
};

// The sparse pattern of the 2n×2n Hessian (both triangles) and, for every face, the value slot
// of each of its 9 (corner a, corner b) 2×2 blocks, so assembly is a scatter-add: entry (i, j)
// of block (a, b) is at slot + i + j · (column length of corner b's unknowns).
struct Pattern {
  SpMat matrix;
  std::vector<int> slot;  // nf × 9, -1 for fixed corners
  std::vector<int> diagonal_slot;
};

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
  std::int64_t nnz = 0;
  for (Index v = 0; v < nv; ++v)
    if (var[v] >= 0) nnz += 4 * static_cast<std::int64_t>(count[v]);
  p.matrix.resize(n_unknowns, n_unknowns);
  p.matrix.resizeNonZeros(static_cast<Eigen::Index>(nnz));
  int* outer = p.matrix.outerIndexPtr();
  int* inner = p.matrix.innerIndexPtr();
  double* values = p.matrix.valuePtr();
  std::vector<Index> vertex_of(static_cast<std::size_t>(n_unknowns / 2));
  for (Index v = 0; v < nv; ++v)
    if (var[v] >= 0) vertex_of[var[v]] = v;
  int at = 0;
  p.diagonal_slot.resize(n_unknowns);
  for (int k = 0; k < n_unknowns / 2; ++k) {  // columns in unknown order
    const Index v = vertex_of[k];
    for (int j = 0; j < 2; ++j) {
      outer[2 * k + j] = at;
      for (int q = 0; q < count[v]; ++q) {
        const int ku = var[nbr[start[v] + q]];
        if (ku == k) p.diagonal_slot[2 * k + j] = at + j;
        inner[at] = 2 * ku;
        values[at++] = 0.0;
        inner[at] = 2 * ku + 1;
        values[at++] = 0.0;
      }
    }
  }
  outer[n_unknowns] = at;
  return p;
}

// For every face, the value slot of each of its 9 (corner a, corner b) 2×2 blocks in the
// pattern (found in the column of corner b's first unknown; -1 for fixed corners).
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
        if (va < 0 || vb < 0) {
          slot[3 * a + b] = -1;
          continue;
        }
        const int* lo = inner + outer[2 * vb];
        const int* hi = inner + outer[2 * vb + 1];
        slot[3 * a + b] = static_cast<int>(std::lower_bound(lo, hi, 2 * va) - inner);
      }
  }
}

// ℓ = det[s0, s1, s2] / max |s_i × s_j|: about how far one corner of the spherical triangle moves
// before the three lie on a great circle, where the face flips and its energy has a pole (the
// gnomonic plane passes through the centre). Not positive for a triangle that is not positive.
double flip_distance(const Vec3 s[3]) {
  const double det = s[0].dot(s[1].cross(s[2]));
  const double arm =
      std::max({s[0].cross(s[1]).norm(), s[1].cross(s[2]).norm(), s[2].cross(s[0]).norm(), 1e-300});
  return det / arm;
}

// Gradient and Hessian of one face's energy in the tangent coordinates x (q_i = normalize(s_i +
// x_2i u_i + x_2i+1 w_i)) by central differences of the energy itself: 28 evaluations.
// H null: the gradient only (12 evaluations).
bool face_derivatives_full(const Vec3 p[3], const Vec3 s[3], const Vec3 u[3], const Vec3 w[3],
                           double weight, const StretchOptions& stretch, const FaceMetric* metric,
                           Vec6& g, Mat6* H, bool central_mixed = false) {
  const double c2 = std::min(
      {(s[1] - s[0]).squaredNorm(), (s[2] - s[1]).squaredNorm(), (s[0] - s[2]).squaredNorm()});
  // central_mixed (the exact Hessian): mixed partials to O(h²) and a 10× shorter step. This
  // path takes the caps (an angle near 180°), whose energy curves fast; with h = 1e-4 and
  // one-sided mixed partials, one cap face of the cow (sin² of its smallest angle 0.006) made
  // the assembled Hessian's curvature along the Newton step negative where the energy's is
  // positive, so the steps near the minimum were cut to 1/4 and converged linearly; with these,
  // quadratically (decrements 4e-8, 3e-10, 7e-12, 2e-14).
  // The step is also short against ℓ = flip_distance(s), the distance to the face's flip,
  // where its energy has a pole. On a cap ℓ is far shorter than a chord. A cow face with chords
  // 0.16–0.33 had ℓ = 1.7e-4, so h = 1e-4 · chord went a tenth of the way to the pole; the gradient
  // came out 1.6 % wrong in its large components, and the Newton step it predicted to gain 1.5 % of
  // the energy raised it at every step length. That ended the final level of the cow translated by
  // (-12345.678, 1, 2) after 6 steps, at efficiency 0.409 instead of 0.436.
  const double flip = flip_distance(s);
  const double reach = flip > 0.0 ? std::min(std::sqrt(c2), flip) : std::sqrt(c2);
  const double h = central_mixed ? 1e-5 * std::min(std::sqrt(c2), 10.0 * reach) : 1e-4 * reach;
  const MeshTriangleData mt = mesh_triangle(p[0], p[1], p[2]);
  const FaceStretchPlan plan = plan_face_stretch(mt, s[0], s[1], s[2], stretch, metric);
  auto eval = [&](const Vec6& x) {
    Vec3 q[3];
    for (int i = 0; i < 3; ++i) q[i] = (s[i] + x[2 * i] * u[i] + x[2 * i + 1] * w[i]).normalized();
    return weight * face_stretch_planned(mt, q[0], q[1], q[2], stretch, metric, plan).energy;
  };
  const double f0 = eval(Vec6::Zero());
  if (!std::isfinite(f0)) return false;
  double fp[6], fm[6];
  for (int k = 0; k < 6; ++k) {
    Vec6 x = Vec6::Zero();
    x[k] = h;
    fp[k] = eval(x);
    x[k] = -h;
    fm[k] = eval(x);
    if (!std::isfinite(fp[k]) || !std::isfinite(fm[k])) return false;
    g[k] = (fp[k] - fm[k]) / (2 * h);
    if (H) (*H)(k, k) = (fp[k] - 2 * f0 + fm[k]) / (h * h);
  }
  if (!H) return true;
  for (int k = 0; k < 6; ++k)
    for (int l = k + 1; l < 6; ++l) {
      Vec6 x = Vec6::Zero();
      x[k] = h;
      x[l] = h;
      const double fpp = eval(x);
      if (!std::isfinite(fpp)) return false;
      if (central_mixed) {
        const double fmm = eval(-x);
        if (!std::isfinite(fmm)) return false;
        (*H)(k, l) = (*H)(l, k) =
            (fpp - fp[k] - fp[l] + 2.0 * f0 - fm[k] - fm[l] + fmm) / (2.0 * h * h);
      } else {
        (*H)(k, l) = (*H)(l, k) = (fpp - fp[k] - fp[l] + f0) / (h * h);
      }
    }
  return true;
}

// The same from 10 evaluations. Without a metric the energy is invariant under rotations of the
// sphere, so it is a function e(c) of the three squared chords c_ij = |q_i - q_j|² alone (the
// orientation is fixed positive). Differentiate e by central differences in c (evaluating it on
// a canonical triangle with those chords) and chain through the closed-form first and second
// derivatives of c_ij(x): ∂c_ij/∂x_ik = -2 t_ik·s_j, ∂²c_ij/∂x_ik∂x_il = 2 δ_kl s_i·s_j,
// ∂²c_ij/∂x_ik∂x_jl = -2 t_ik·t_jl (t_i0 = u_i, t_i1 = w_i).
// H null: the gradient only (6 evaluations).
bool face_derivatives_reduced(const Vec3 p[3], const Vec3 s[3], const Vec3 u[3], const Vec3 w[3],
                              double weight, const StretchOptions& stretch, Vec6& g, Mat6* H,
                              bool project, Mat6* exact = nullptr, bool central_mixed = false) {
  static constexpr int kEdge[3][2] = {{0, 1}, {1, 2}, {2, 0}};
  double c[3];
  for (int m = 0; m < 3; ++m) c[m] = (s[kEdge[m][0]] - s[kEdge[m][1]]).squaredNorm();
  const double cmin = std::min({c[0], c[1], c[2]});
  if (!(cmin > 0.0)) return false;
  // Chord coordinates are ill-conditioned for caps and needles (the canonical triangle's height
  // comes from a difference of nearly equal numbers): those take the 28-evaluation path.
  const double cross2 = (s[1] - s[0]).cross(s[2] - s[0]).squaredNorm();
  for (int m = 0; m < 3; ++m)  // sin² of the angle opposite edge m
    if (cross2 < 0.1 * c[(m + 1) % 3] * c[(m + 2) % 3]) return false;
  // So are large faces near a great circle, whatever their angles: their energy has a pole
  // within a chord step (flip_distance below a tenth of the shortest chord). One of the
  // dinosaur's 16-vertex level (×7, energy 949) made a projected step that went uphill at every
  // length and ended the level.
  if (!(flip_distance(s) >= 0.1 * std::sqrt(cmin))) return false;
  const MeshTriangleData mt = mesh_triangle(p[0], p[1], p[2]);
  const FaceStretchPlan plan = plan_face_stretch(mt, s[0], s[1], s[2], stretch);
  // Canonical positive triangle with squared chords (c01, c12, c20): q0 = e_x, q1 in the xy
  // plane, q2 above it; written so that no 1 - (1 - ε) cancellation occurs.
  auto energy = [&](double c01, double c12, double c20) {
    const double y1 = std::sqrt(std::max(c01 * (1.0 - 0.25 * c01), 0.0));
    if (!(y1 > 0.0)) return kInf;
    const double y2 = (0.5 * (c01 + c20 - c12) - 0.25 * c01 * c20) / y1;
    const double z2sq = c20 * (1.0 - 0.25 * c20) - y2 * y2;
    if (!(z2sq > 0.0)) return kInf;
    const Vec3 q0(1.0, 0.0, 0.0), q1(1.0 - 0.5 * c01, y1, 0.0),
        q2(1.0 - 0.5 * c20, y2, std::sqrt(z2sq));
    return weight * face_stretch_planned(mt, q0, q1, q2, stretch, nullptr, plan).energy;
  };
  double d[3];
  // The exact Hessian's (central_mixed) differences use a 10× shorter step: its polish goes to
  // where the gradient's O(d²) error matters (cow, 4 copies: maps within 1e-7 instead of 7e-7),
  // while the Hessian's rounding error, ε / d² relative, stays ~2.5e-7.
  for (int m = 0; m < 3; ++m) d[m] = (central_mixed ? 2e-5 : 2e-4) * std::sqrt(cmin * c[m]);
  auto at = [&](double a, double b, double e) {
    return energy(c[0] + a * d[0], c[1] + b * d[1], c[2] + e * d[2]);
  };
  const double ep[3] = {at(1, 0, 0), at(0, 1, 0), at(0, 0, 1)};
  const double em[3] = {at(-1, 0, 0), at(0, -1, 0), at(0, 0, -1)};
  for (double x : {ep[0], ep[1], ep[2], em[0], em[1], em[2]})
    if (!std::isfinite(x)) return false;
  Eigen::Vector3d ge;
  for (int m = 0; m < 3; ++m) ge[m] = (ep[m] - em[m]) / (2.0 * d[m]);
  const Vec3* t[3][2] = {{&u[0], &w[0]}, {&u[1], &w[1]}, {&u[2], &w[2]}};
  Eigen::Matrix<double, 3, 6> J = Eigen::Matrix<double, 3, 6>::Zero();
  for (int m = 0; m < 3; ++m) {
    const int i = kEdge[m][0], j = kEdge[m][1];
    for (int k = 0; k < 2; ++k) {
      J(m, 2 * i + k) = -2.0 * t[i][k]->dot(s[j]);
      J(m, 2 * j + k) = -2.0 * s[i].dot(*t[j][k]);
    }
  }
  g = J.transpose() * ge;
  if (!H) return true;
  const double e0 = at(0, 0, 0);
  const double e01 = at(1, 1, 0), e12 = at(0, 1, 1), e02 = at(1, 0, 1);
  for (double x : {e0, e01, e12, e02})
    if (!std::isfinite(x)) return false;
  Eigen::Matrix3d He;
  for (int m = 0; m < 3; ++m) He(m, m) = (ep[m] - 2.0 * e0 + em[m]) / (d[m] * d[m]);
  if (central_mixed) {
    // Mixed partials to O(d^2) with the three (-, -) points (3 more evaluations): the one-sided
    // formula below errs by O(d) times the third derivatives, which on large obtuse spherical
    // triangles (chords up to 1.2, where the map from chords to the triangle is ill-conditioned)
    // was as large as the Hessian itself (knight: a face eigenvalue of -83 where the
    // 28-evaluation difference gives -4.6, and the error shrinking linearly with the step).
    // Clamping hides that; the unprojected Hessian (exact_hessian_below) needs it right.
    const double m01 = at(-1, -1, 0), m12 = at(0, -1, -1), m02 = at(-1, 0, -1);
    for (double x : {m01, m12, m02})
      if (!std::isfinite(x)) return false;
    auto mixed = [&](double pp, double mm, int a, int b) {
      return (pp - ep[a] - ep[b] + 2.0 * e0 - em[a] - em[b] + mm) / (2.0 * d[a] * d[b]);
    };
    He(0, 1) = He(1, 0) = mixed(e01, m01, 0, 1);
    He(1, 2) = He(2, 1) = mixed(e12, m12, 1, 2);
    He(0, 2) = He(2, 0) = mixed(e02, m02, 0, 2);
  } else {
    He(0, 1) = He(1, 0) = (e01 - ep[0] - ep[1] + e0) / (d[0] * d[1]);
    He(1, 2) = He(2, 1) = (e12 - ep[1] - ep[2] + e0) / (d[1] * d[2]);
    He(0, 2) = He(2, 0) = (e02 - ep[0] - ep[2] + e0) / (d[0] * d[2]);
  }
  Mat6& Hm = *H;
  Hm = J.transpose() * He * J;
  for (int m = 0; m < 3; ++m) {
    const int i = kEdge[m][0], j = kEdge[m][1];
    const double sij = s[i].dot(s[j]);
    for (int k = 0; k < 2; ++k) {
      Hm(2 * i + k, 2 * i + k) += ge[m] * 2.0 * sij;
      Hm(2 * j + k, 2 * j + k) += ge[m] * 2.0 * sij;
      for (int l = 0; l < 2; ++l) {
        const double x = ge[m] * -2.0 * t[i][k]->dot(*t[j][l]);
        Hm(2 * i + k, 2 * j + l) += x;
        Hm(2 * j + l, 2 * i + k) += x;
      }
    }
  }
  if (exact) *exact = Hm;
  if (!project) return true;
  // Projection to positive semi-definite in chord space: the energy depends on x through the
  // three chords only, so the directions that matter are the row space of J; the other three
  // (infinitesimal rotations of the triangle, where the energy is flat to first order) are
  // dropped. With P = Jᵀ M J (M = (J Jᵀ)⁻¹) the orthogonal projector onto that row space,
  // P Hm P = Jᵀ He' J with He' = M J Hm Jᵀ M, and clamping He'’s three eigenvalues gives a
  // positive semi-definite Hessian for a 3×3 instead of a 6×6 eigen-decomposition.
  const Eigen::Matrix3d JJt = J * J.transpose();
  Eigen::Matrix3d M;
  bool invertible = false;
  double det = 0.0;
  JJt.computeInverseAndDetWithCheck(M, det, invertible);
  if (!invertible || !(det > 0.0)) return false;
  const Eigen::Matrix<double, 3, 6> MJ = M * J;
  Eigen::Matrix3d Hr = MJ * Hm * MJ.transpose();
  Hr = 0.5 * (Hr + Hr.transpose()).eval();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(Hr);
  Eigen::Vector3d lam = es.eigenvalues();
  if (!lam.allFinite()) return false;
  const double lmax = std::max(lam.cwiseAbs().maxCoeff(), 1e-300);
  for (int k = 0; k < 3; ++k) lam[k] = std::max(lam[k], 1e-8 * lmax);
  const Eigen::Matrix<double, 3, 6> VJ = es.eigenvectors().transpose() * J;
  Hm = VJ.transpose() * lam.asDiagonal() * VJ;
  return Hm.allFinite();
}

// Nested-dissection order of the free vertices (METIS through CHOLMOD, on the vertex graph
// rather than on the 2n×2n matrix: a quarter of the edges). Returns order[k] = the free index
// placed k-th, or an empty vector if METIS failed. On igea's final level (268k unknowns) the
// factorization needs 8.4 GFlop instead of AMD's 22 (CHOLMOD's own METIS ordering of the
// matrix gave the same fill but took 2.5 s to compute).
std::vector<int> nested_dissection(const std::vector<Face>& faces, Index nf,
                                   const std::vector<int>& var, int n_free, cholmod_common& cc) {
  // Upper-triangular pattern (row < column) of the free-vertex adjacency, column by column.
  std::vector<int> start(static_cast<std::size_t>(n_free) + 1, 0);
  for (Index f = 0; f < nf; ++f)
    for (int a = 0; a < 3; ++a) {
      const int x = var[faces[f][a]], y = var[faces[f][(a + 1) % 3]];
      if (x >= 0 && y >= 0) ++start[std::max(x, y) + 1];
    }
  for (int k = 0; k < n_free; ++k) start[k + 1] += start[k];
  std::vector<int> rows(static_cast<std::size_t>(start[n_free]));
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (Index f = 0; f < nf; ++f)
    for (int a = 0; a < 3; ++a) {
      const int x = var[faces[f][a]], y = var[faces[f][(a + 1) % 3]];
      if (x >= 0 && y >= 0) rows[fill[std::max(x, y)]++] = std::min(x, y);
    }
  std::vector<int> col(static_cast<std::size_t>(n_free) + 1, 0);
  int at = 0;
  for (int k = 0; k < n_free; ++k) {  // sort and deduplicate each column (an edge is in 2 faces)
    int* lo = rows.data() + start[k];
    int* hi = rows.data() + start[k + 1];
    std::sort(lo, hi);
    hi = std::unique(lo, hi);
    col[k] = at;
    for (int* q = lo; q < hi; ++q) rows[at++] = *q;
  }
  col[n_free] = at;
  cholmod_sparse A{};
  A.nrow = A.ncol = static_cast<std::size_t>(n_free);
  A.nzmax = static_cast<std::size_t>(std::max(at, 1));
  A.p = col.data();
  A.i = rows.data();
  A.stype = 1;
  A.itype = CHOLMOD_INT;
  A.xtype = CHOLMOD_PATTERN;
  A.dtype = CHOLMOD_DOUBLE;
  A.sorted = 1;
  A.packed = 1;
  std::vector<int> order(static_cast<std::size_t>(n_free));
  if (!cholmod_metis(&A, nullptr, 0, 1, order.data(), &cc)) return {};
  return order;
}

}  // namespace

// The topology-only part of a Newton system: the unknowns' numbering, the sparse pattern and
// CHOLMOD's symbolic analysis (with the factor's numeric storage allocated, see
// huge_page_factor). It depends on the faces and the fixed vertices only.
struct PreparedNewtonSystem {
  Index n_vertices = 0;
  int n_free = 0;
  std::vector<int> var;  // vertex -> unknown pair (-1 fixed)
  Pattern pattern;       // matrix and diagonal slots (face slots are the caller's numbering)
  SupernodalLLT cholesky;
  bool analysed = false;
};

namespace {

void set_up_system(PreparedNewtonSystem& sys, const std::vector<Face>& faces, Index nf, Index nv,
                   const std::uint8_t* fixed, int nested_dissection_vertices) {
  sys.n_vertices = nv;
  sys.var.assign(nv, -1);
  sys.n_free = 0;
  for (Index v = 0; v < nv; ++v)
    if (!(fixed && fixed[v])) sys.var[v] = sys.n_free++;
  if (sys.n_free == 0) return;
  SupernodalLLT& cholesky = sys.cholesky;
  if (sys.n_free >= nested_dissection_vertices) {
    // Unknowns renumbered in nested-dissection order, factorized in that (natural) order.
    const std::vector<int> order =
        nested_dissection(faces, nf, sys.var, sys.n_free, cholesky.cholmod());
    if (!order.empty()) {
      std::vector<int> rank(static_cast<std::size_t>(sys.n_free));
      for (int k = 0; k < sys.n_free; ++k) rank[order[k]] = k;
      for (Index v = 0; v < nv; ++v)
        if (sys.var[v] >= 0) sys.var[v] = rank[sys.var[v]];
      cholesky.cholmod().nmethods = 1;
      cholesky.cholmod().method[0].ordering = CHOLMOD_NATURAL;
    }
  }
  sys.pattern = build_pattern_matrix(faces, nf, sys.var, 2 * sys.n_free);
  // Coarser supernode amalgamation than CHOLMOD's default (nrelax 4/16/48, zrelax 0.8/0.1/0.05):
  // a little more fill, larger dense blocks. Measured on the bunny's final-level system (70k
  // unknowns): 0.34 -> 0.28 s per factorization; igea's (270k): 1.44 -> 1.31 s.
  cholesky.cholmod().nrelax[0] = 16;
  cholesky.cholmod().nrelax[1] = 64;
  cholesky.cholmod().nrelax[2] = 128;
  cholesky.cholmod().zrelax[0] = 0.9;
  cholesky.cholmod().zrelax[1] = 0.3;
  cholesky.cholmod().zrelax[2] = 0.15;
  // The pattern is fixed, so one symbolic analysis serves every step.
  cholesky.analyzePattern(sys.pattern.matrix);
  huge_page_factor(cholesky.factor(), cholesky.cholmod());
  sys.analysed = true;
}

}  // namespace

void PreparedNewtonSystemDeleter::operator()(PreparedNewtonSystem* p) const {
  delete p;
}

PreparedNewtonSystemPtr prepare_newton_system(const std::vector<Face>& faces, Index n_vertices,
                                              const GlobalNewtonOptions& options) {
  PreparedNewtonSystemPtr sys(new PreparedNewtonSystem);
  set_up_system(*sys, faces, static_cast<Index>(faces.size()), n_vertices, nullptr,
                options.nested_dissection_vertices);
  return sys;
}

GlobalNewtonStats global_newton(const GlobalNewtonProblem& pr, const StretchOptions& stretch,
                                const GlobalNewtonOptions& options) {
  GlobalNewtonStats st;
  const std::vector<Face>& faces = *pr.faces;
  const Index nf = pr.n_faces, nv = pr.n_vertices;
  const int threads = std::max(1, options.threads);
  if (options.max_iterations <= 0) return st;
  // The prepared system (same topology, another vertex numbering) or one set up here.
  std::unique_ptr<PreparedNewtonSystem> own;
  PreparedNewtonSystem* sys = nullptr;
  std::vector<int> var;
  if (pr.prepared && pr.prepared_vertex && !pr.fixed && pr.prepared->analysed &&
      pr.prepared->n_vertices == nv && pr.prepared->n_free == nv) {
    sys = pr.prepared;
    var.resize(nv);
    for (Index v = 0; v < nv; ++v) var[v] = sys->var[pr.prepared_vertex[v]];
  } else {
    Stopwatch analyze_watch;
    own = std::make_unique<PreparedNewtonSystem>();
    set_up_system(*own, faces, nf, nv, pr.fixed, options.nested_dissection_vertices);
    st.seconds_solve += analyze_watch.seconds();
    sys = own.get();
    var = sys->var;
  }
  const int n_free = sys->n_free;
  if (n_free == 0 || !sys->analysed) return st;
  const int n_unknowns = 2 * n_free;
  SupernodalLLT& cholesky = sys->cholesky;
  // "Not positive definite" is an answer here (the exact Hessian), not an error to print; at
  // print level 1 CHOLMOD still prints it as "CHOLMOD error", and the library never prints.
  cholesky.cholmod().print = 0;
  Pattern& pattern = sys->pattern;
  assign_face_slots(pattern, faces, nf, var);

  auto metric = [&](Index f) { return pr.face_metric ? &pr.face_metric[f] : nullptr; };
  std::vector<double> fe(nf);
  std::vector<MeshTriangleData> mesh_tri(nf);
  parallel_faces(nf, threads, [&](Index f) {
    const Face& t = faces[f];
    mesh_tri[f] = mesh_triangle(pr.positions[t[0]], pr.positions[t[1]], pr.positions[t[2]]);
  });
  // The weighted sum of face_energy(f) over the faces (kInf if not finite).
  auto sum_faces = [&](const auto& face_energy) {
    parallel_faces(nf, threads, [&](Index f) { fe[f] = pr.face_weight[f] * face_energy(f); });
    double e = 0.0;
    for (double x : fe) e += x;  // fixed order: independent of the thread count
    return std::isfinite(e) ? e : kInf;
  };
  auto total = [&](const Vec3* s) {
    return sum_faces([&](Index f) {
      const Face& t = faces[f];
      return face_stretch(mesh_tri[f], s[t[0]], s[t[1]], s[t[2]], stretch, metric(f)).energy;
    });
  };
  // smooth_line_search: the adaptive quadrature of face_stretch jumps where a face's split edge
  // or subdivision depth changes (knight: +1.7e-5 of the energy); a line search on it stalls at
  // such a jump (steps halved to t = 1e-9 at a constant Newton decrement of 1.3e-5) and where it
  // stalls depends on the last bits of the input. Steps then evaluate the quadrature planned at
  // their starting point, the function the gradient and Hessian differentiate; once a step gains
  // little the plans are kept for the rest of the call, so the steps converge on one smooth
  // function instead of cycling between two quadratures.
  std::vector<FaceStretchPlan> plans(options.smooth_line_search ? nf : 0);
  bool plans_frozen = false;
  auto make_plans = [&](const Vec3* s) {
    parallel_faces(nf, threads, [&](Index f) {
      const Face& t = faces[f];
      plans[f] = plan_face_stretch(mesh_tri[f], s[t[0]], s[t[1]], s[t[2]], stretch, metric(f));
      plans[f].continuous = true;
    });
  };
  auto total_planned = [&](const Vec3* s) {
    return sum_faces([&](Index f) {
      const Face& t = faces[f];
      return face_stretch_planned(mesh_tri[f], s[t[0]], s[t[1]], s[t[2]], stretch, metric(f),
                                  plans[f])
          .energy;
    });
  };

  std::vector<Vec3> U(nv), W(nv), cand(nv), cand2(nv);
  std::vector<double> fa(nf);  // per-face spherical areas of a trial step
  std::vector<Vec6> grad(std::min<Index>(nf, kChunk));
  std::vector<Mat6> hess(std::min<Index>(nf, kChunk));
  // exact_hessian_below: the unprojected face Hessians, assembled into their own values.
  std::vector<Mat6> hess_exact;
  std::vector<double> exact_values, exact_unshifted;
  bool exact_phase = false, polishing = false, skip_exact = false;
  int rounding_level_steps = 0;
  Eigen::VectorXd G(n_unknowns), D(n_unknowns);
  SpMat& H = pattern.matrix;
  double ecur = total(pr.sphere);
  st.energy_before = st.energy_after = ecur;
  if (!std::isfinite(ecur)) return st;
  // OpenBLAS stays pinned to one thread for the whole call (its only BLAS use is CHOLMOD).
  const ScopedSerialBlas serial;

  // Lagged factorization (Shamanskii): after a step with a fresh factor, further steps reuse
  // it with the new gradient while they keep decreasing the energy well; those steps cost a
  // gradient (6 evaluations per face, no eigen-decomposition) and two triangular solves
  // instead of a Hessian and a factorization. The tangent frames of a stale step are the
  // factor's, projected to the new tangent planes, so the factor's 2×2 blocks still match.
  bool need_fresh = true;
  int stale_run = 0;
  double fresh_rel = 0.0, prev_rel = 0.0;
  for (int it = 0; it < options.max_iterations;) {
    Stopwatch hessian_watch;
    const bool fresh = need_fresh;
    if (options.smooth_line_search) {
      if (!plans_frozen) make_plans(pr.sphere);
      ecur = total_planned(pr.sphere);
      if (!std::isfinite(ecur)) break;
    }
    const bool exact = fresh && exact_phase && !skip_exact;
    skip_exact = false;
    // The exact Hessian's three rotation directions have curvature O(‖g‖) of either sign
    // (knight near its minimum: −1.3e-2 at ‖g‖ = 5e-3), which a shift small enough to keep
    // Newton quadratic does not cover. Exact steps therefore fix the gauge: vertex gauge_a does
    // not move and vertex gauge_b (the one closest to 90° from it) moves only towards or away
    // from it, which leaves every map reachable up to a rotation (the energy does not change
    // under rotations). Only when no vertex is fixed (fixed vertices already fix the gauge).
    Index gauge_a = -1, gauge_b = -1;
    if (exact && n_free == nv && nv >= 3) {
      gauge_a = 0;
      double best = 2.0;
      for (Index v = 1; v < nv; ++v) {
        const double c = std::abs(pr.sphere[v].dot(pr.sphere[0]));
        if (c < best) best = c, gauge_b = v;
      }
    }
    if (fresh) {
      for (Index v = 0; v < nv; ++v) tangent_basis(pr.sphere[v], U[v], W[v]);
      if (gauge_b >= 0) {
        // U[gauge_b]: the direction a rotation about gauge_a moves it, pinned below.
        U[gauge_b] = pr.sphere[gauge_a].cross(pr.sphere[gauge_b]).normalized();
        W[gauge_b] = pr.sphere[gauge_b].cross(U[gauge_b]);
      }
    } else {
      for (Index v = 0; v < nv; ++v) {
        const Vec3& q = pr.sphere[v];
        U[v] = (U[v] - U[v].dot(q) * q).normalized();
        W[v] = q.cross(U[v]);
      }
    }
    // Face gradients and Hessians in chunks: computed in parallel into per-face slots of a
    // chunk-sized buffer, then added in face order (deterministic). A whole-mesh buffer of
    // 6×6 Hessians was 77 MB at igea's final level, and first-touch page faults are expensive.
    G.setZero();
    double* values = H.valuePtr();
    const int* outer = H.outerIndexPtr();
    if (fresh) std::fill(values, values + H.nonZeros(), 0.0);
    if (exact) {
      hess_exact.resize(hess.size());
      exact_values.assign(static_cast<std::size_t>(H.nonZeros()), 0.0);
    }
    for (Index c0 = 0; c0 < nf; c0 += kChunk) {
      const Index c1 = std::min<Index>(nf, c0 + kChunk);
      parallel_range(c0, c1, nf >= 2048 ? threads : 1, [&](Index f) {
        Vec6& gf = grad[f - c0];
        Mat6& hf = hess[f - c0];
        Mat6* hx = exact ? &hess_exact[f - c0] : nullptr;
        const Face& t = faces[f];
        const Vec3 s[3] = {pr.sphere[t[0]], pr.sphere[t[1]], pr.sphere[t[2]]};
        const Vec3 u[3] = {U[t[0]], U[t[1]], U[t[2]]};
        const Vec3 w[3] = {W[t[0]], W[t[1]], W[t[2]]};
        const Vec3 p[3] = {pr.positions[t[0]], pr.positions[t[1]], pr.positions[t[2]]};
        Vec6 g;
        Mat6 Hf;
        Mat6* hp = fresh ? &Hf : nullptr;
        bool ok = false;
        const bool chord_projection = options.chord_space_projection;
        if (!pr.face_metric && options.reduced_hessian)
          ok = face_derivatives_reduced(p, s, u, w, pr.face_weight[f], stretch, g, hp,
                                        chord_projection, hx, exact);
        if (ok) {
          gf = g;
          if (fresh && chord_projection) hf = Hf;  // already projected
          if (!fresh || chord_projection) return;
        } else {
          ok = face_derivatives_full(p, s, u, w, pr.face_weight[f], stretch, metric(f), g, hp,
                                     exact);
        }
        if (!ok) {
          gf.setZero();
          if (fresh) hf.setZero();
          if (hx) hx->setZero();
          return;
        }
        gf = g;
        if (!fresh) return;
        if (hx) *hx = Hf;
        // Projected Newton: clamp the face Hessian's eigenvalues positive.
        Eigen::SelfAdjointEigenSolver<Mat6> es(Hf);
        Vec6 lam = es.eigenvalues();
        const double lmax = std::max(lam.cwiseAbs().maxCoeff(), 1e-300);
        for (int k = 0; k < 6; ++k) lam[k] = std::max(lam[k], 1e-8 * lmax);
        hf = es.eigenvectors() * lam.asDiagonal() * es.eigenvectors().transpose();
      });
      // Assembly in face order.
      for (Index f = c0; f < c1; ++f) {
        const Face& t = faces[f];
        const Vec6& gf = grad[f - c0];
        for (int a = 0; a < 3; ++a) {
          const int va = var[t[a]];
          if (va < 0) continue;
          G[2 * va] += gf[2 * a];
          G[2 * va + 1] += gf[2 * a + 1];
        }
        if (!fresh) continue;
        const int* slot = &pattern.slot[static_cast<std::size_t>(f) * 9];
        auto scatter = [&](const Mat6& hf, double* into) {
          for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) {
              const int at = slot[3 * a + b];
              if (at < 0) continue;
              const int vb = var[t[b]];
              const int stride = outer[2 * vb + 1] - outer[2 * vb];
              into[at] += hf(2 * a, 2 * b);
              into[at + 1] += hf(2 * a + 1, 2 * b);
              into[at + stride] += hf(2 * a, 2 * b + 1);
              into[at + stride + 1] += hf(2 * a + 1, 2 * b + 1);
            }
        };
        scatter(hess[f - c0], values);
        if (exact) scatter(hess_exact[f - c0], exact_values.data());
      }
    }
    if (fresh) {
      double dmax = 1e-300;
      for (int i = 0; i < n_unknowns; ++i) dmax = std::max(dmax, values[pattern.diagonal_slot[i]]);
      for (int i = 0; i < n_unknowns; ++i) {
        double& d = values[pattern.diagonal_slot[i]];
        d += 1e-9 * dmax + 1e-12 * d;
      }
    }
    st.seconds_hessian += hessian_watch.seconds();

    Stopwatch solve_watch;
    bool exact_step = false;
    if (exact) {
      // The energy's own Hessian (the sum of the unprojected face Hessians) plus μ·I with the
      // gauge pinned (Levenberg-Marquardt with μ = exact_shift·‖g‖ keeps Newton's quadratic
      // rate near a minimum), μ raised 10× at a time where that is not positive definite, and
      // the projected Hessian where it still is not. (exact_values holds the projected values
      // after the swap, for that fallback.)
      std::swap_ranges(values, values + H.nonZeros(), exact_values.data());
      exact_unshifted.assign(values, values + H.nonZeros());
      double dmax = 1e-300;
      for (int i = 0; i < n_unknowns; ++i) dmax = std::max(dmax, values[pattern.diagonal_slot[i]]);
      double mu = options.exact_shift * G.norm();
      for (int raise = 0; raise <= options.exact_shift_raises && !exact_step; ++raise, mu *= 10.0) {
        if (raise > 0) std::copy(exact_unshifted.begin(), exact_unshifted.end(), values);
        for (int i = 0; i < n_unknowns; ++i) {
          double& d = values[pattern.diagonal_slot[i]];
          d += mu + 1e-12 * std::abs(d);
        }
        if (gauge_b >= 0) {
          const double pin = 1e4 * dmax;
          values[pattern.diagonal_slot[2 * var[gauge_a]]] += pin;
          values[pattern.diagonal_slot[2 * var[gauge_a] + 1]] += pin;
          values[pattern.diagonal_slot[2 * var[gauge_b]]] += pin;
        }
        cholesky.factorize(H);
        ++st.factorizations;
        ++st.exact_attempts;
        exact_step = cholesky.info() == Eigen::Success;
      }
      if (!exact_step) {
        ++st.exact_failures;
        std::copy(exact_values.begin(), exact_values.end(), values);
      }
    }
    if (fresh && !exact_step) {
      cholesky.factorize(H);
      ++st.factorizations;
      if (cholesky.info() != Eigen::Success) break;
    }
    D = -cholesky.solve(G);
    st.seconds_solve += solve_watch.seconds();
    const double slope = D.allFinite() ? G.dot(D) : 0.0;
    if (!(slope < 0.0)) {
      if (fresh) break;
      need_fresh = true;
      continue;
    }

    Stopwatch ls_watch;
    // Energy of the step t·D written into `out`, +inf if a triangle would flip or the degree
    // changed (all triangles positive and total area 4π: still an embedding).
    auto feasible_step = [&](double t, std::vector<Vec3>& out) {
      parallel_faces(nv, threads, [&](Index v) {
        const int k = var[v];
        out[v] =
            k < 0 ? pr.sphere[v]
                  : Vec3((pr.sphere[v] + t * (D[2 * k] * U[v] + D[2 * k + 1] * W[v])).normalized());
      });
      // Per-face areas in parallel (0 marks a triangle that is not positive), summed in face
      // order: the same sum for any thread count.
      parallel_faces(nf, threads, [&](Index f) {
        const Face& tf = faces[f];
        fa[f] = is_positive_spherical_triangle(out[tf[0]], out[tf[1]], out[tf[2]])
                    ? std::max(spherical_triangle_area(out[tf[0]], out[tf[1]], out[tf[2]]),
                               std::numeric_limits<double>::min())
                    : 0.0;
      });
      double area = 0.0;
      for (Index f = 0; f < nf; ++f) {
        if (fa[f] == 0.0) return false;
        area += fa[f];
      }
      return std::abs(area - kFourPi) <= 1e-6 * kFourPi;
    };
    auto try_step = [&](double t, std::vector<Vec3>& out) {
      if (!feasible_step(t, out)) return kInf;
      return options.smooth_line_search ? total_planned(out.data()) : total(out.data());
    };
    // While polishing: this exact step's decrement (its predicted gain's double) is below
    // polish_decrement, i.e. at the energy's rounding level.
    const bool at_rounding_level =
        polishing && exact_step && -slope < options.polish_decrement * ecur;
    bool accepted = false;
    double rel = 0.0;
    double t = 1.0;
    if (options.exact_max_step) {
      // The longest step that keeps every triangle positive, from the cubics of the face
      // orientations; the first step tried is min(1, 0.9 of it): a continuous function of the
      // input, where "full step if feasible, else a bisection on a 1/64 grid" jumps.
      parallel_faces(nf, threads, [&](Index f) {
        const Face& tf = faces[f];
        Vec3 p[3], d[3];
        for (int a = 0; a < 3; ++a) {
          const Index v = tf[a];
          const int k = var[v];
          p[a] = pr.sphere[v];
          d[a] = k < 0 ? Vec3::Zero() : Vec3(D[2 * k] * U[v] + D[2 * k + 1] * W[v]);
        }
        fa[f] = first_flip(p, d, 1.0 / 0.9);
      });
      double tmax = kInf;
      for (Index f = 0; f < nf; ++f) tmax = std::min(tmax, fa[f]);
      t = std::min(1.0, 0.9 * tmax);
      if (t < 1.0) ++st.limited_steps;
    }
    for (int ls = 0; ls < 30; ++ls, t *= 0.5) {
      double enew = try_step(t, cand);
      // (exact_max_step: t already started at min(1, 0.9 · the longest feasible step), above.)
      if (!options.exact_max_step && ls == 0 && enew == kInf && options.feasible_bisection > 0) {
        // The full step flips a triangle (igea's final level: every step, a few spots). Find
        // the longest feasible step by bisection on feasibility alone (no energy evaluations)
        // and try 0.9 of it before halving from there.
        double lo = 0.0, hi = 1.0;
        for (int b = 0; b < options.feasible_bisection; ++b) {
          const double mid = 0.5 * (lo + hi);
          (feasible_step(mid, cand2) ? lo : hi) = mid;
        }
        if (0.9 * lo > 0.5) {
          t = 0.9 * lo;
          enew = try_step(t, cand);
        }
      }
      // At the rounding level Armijo cannot see the gain: a full exact step is then taken
      // unless it visibly raises the energy (Newton's local convergence does the rest).
      if (!(enew <= ecur + 1e-4 * t * slope) &&
          !(at_rounding_level && t == 1.0 && enew <= ecur * (1.0 + 1e-14)))
        continue;  // Armijo
      // A full step that was accepted: the clamped Hessians overestimate the curvature, so a
      // longer step often does better still (measured: fewer steps per level).
      for (double tx = 2.0 * t; t == 1.0 && options.extrapolate && !exact_step && tx <= 8.0;
           tx *= 2.0) {
        const double ex = try_step(tx, cand2);
        if (!(ex < enew)) break;
        enew = ex;
        std::swap(cand, cand2);
      }
      rel = (ecur - enew) / ecur;
      std::copy(cand.begin(), cand.end(), pr.sphere);
      ecur = enew;
      accepted = true;
      ++st.iterations;
      break;
    }
    st.seconds_line_search += ls_watch.seconds();
    // Converged when a full step gains little, or when even the full step's predicted gain
    // (the Newton decrement -g·d, relative) is small. A backtracked step that gains little is
    // not convergence: it hit a nearly flipping triangle, and the next step, from a new
    // linearization, usually goes on (measured: cow x 1e6 stopped at a decrement of 1.4 % and
    // efficiency 0.411 instead of 0.436).
    if (!accepted) {
      if (exact_step) {
        skip_exact = true;  // retry this point with the projected Hessian
        continue;
      }
      if (fresh) break;
      need_fresh = true;  // the stale direction failed: retry with a fresh factor
      continue;
    }
    ++it;
    if (options.smooth_line_search && rel < options.freeze_plans_below) plans_frozen = true;
    if (rel < options.exact_hessian_below) exact_phase = true;
    stale_run = fresh ? 0 : stale_run + 1;
    if (fresh) fresh_rel = rel;
    const double tol = options.relative_tolerance;
    // While polishing, a projected step (the exact Hessian was not positive definite there)
    // stops only on a gain below polish_tolerance: it is on its way to where exact steps work.
    if (at_rounding_level) ++rounding_level_steps;
    const bool small = polishing ? (exact_step ? rounding_level_steps > options.polish_extra_steps
                                               : rel < options.polish_tolerance)
                                 : rel < tol && (options.decrement_stop > 0.0
                                                     ? -slope < options.decrement_stop * tol * ecur
                                                     : t == 1.0 || -slope < tol * ecur);
    if (small && options.polish && !polishing) {
      // The projected steps' end: from here on exact steps, until their decrement is tiny.
      polishing = exact_phase = need_fresh = true;
      prev_rel = rel;
      continue;
    }
    if (small) {
      // A stale step's small gain says little about what a fresh one would do, unless the
      // fresh step before it was already small.
      if (fresh || fresh_rel < options.stale_stop_factor * options.relative_tolerance) break;
      need_fresh = true;
    } else {
      // Refactor when the stale steps slow down (linear convergence) or after too many.
      need_fresh = stale_run >= options.max_stale_steps ||
                   (!fresh && rel < options.stale_slowdown * prev_rel);
    }
    prev_rel = rel;
  }
  st.energy_after = options.smooth_line_search ? total(pr.sphere) : ecur;
  return st;
}

}  // namespace globe::detail
