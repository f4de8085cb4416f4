#include "sphere/detail/newton_solve.h"

#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>

#include "globe/core/huge_pages.h"

// OpenBLAS (under CHOLMOD's supernodal kernels) splits work by its own thread count, which
// changes the rounding: pin it to one thread while we factorize so results depend only on our
// inputs. Weak: with another BLAS these are null and nothing is pinned. CHOLMOD's own OpenMP
// loops (compiled in, around every large supernode) only scatter and gather; on two cores their
// fork/join and spinning cost more than they save (bunny final level: 0.71 -> 0.43 CPU s per
// factorization when serial, same factor bit for bit), so OpenMP is made inactive too.
extern "C" {
void openblas_set_num_threads(int) __attribute__((weak));
int openblas_get_num_threads() __attribute__((weak));
void omp_set_max_active_levels(int) __attribute__((weak));
int omp_get_max_active_levels() __attribute__((weak));
}

namespace globe::detail {
namespace {

// Depth of DirectOpenMpRegions scopes on this thread.
thread_local int direct_regions = 0;

}  // namespace
}  // namespace globe::detail

// CHOLMOD (Debian's build) wraps its scatter and gather loops in OpenMP parallel regions: about
// 28,000 per factorization of horse's final level. Inactive (ScopedSerialBlas), each still costs
// libgomp a team of one, allocated and freed, and a futex wake-up system call at its end: 30 % of
// the factorization's CPU time. Inside a DirectOpenMpRegions scope this thread calls the region's
// body itself, which is what a team of one does (OpenMP sees one thread, orphaned work-sharing),
// minus the team; elsewhere, and on every other thread, the call goes on to libgomp unchanged.
// Whether the executable's copy of this symbol is the one CHOLMOD binds to (not, e.g., in a
// module loaded with local symbols) changes the time only: the factor is the same bit for bit.
extern "C" __attribute__((visibility("default"))) void GOMP_parallel(void (*fn)(void*), void* data,
                                                                     unsigned num_threads,
                                                                     unsigned flags) {
  using Parallel = void (*)(void (*)(void*), void*, unsigned, unsigned);
  static const Parallel next = reinterpret_cast<Parallel>(dlsym(RTLD_NEXT, "GOMP_parallel"));
  if (globe::detail::direct_regions > 0 || !next) {
    fn(data);
    return;
  }
  next(fn, data, num_threads, flags);
}

namespace globe::detail {

DirectOpenMpRegions::DirectOpenMpRegions() {
  ++direct_regions;
}

DirectOpenMpRegions::~DirectOpenMpRegions() {
  --direct_regions;
}

namespace {

// The exact Hessian's Levenberg-Marquardt shift in units of ‖g‖: small enough to keep Newton
// quadratic near a minimum (the rotations are pinned, so it need not cover them) ...
constexpr double kExactShift = 0.01;
// ... raised 10× at most this many times before the step falls back to the projected Hessian.
constexpr int kExactShiftRaises = 2;
// The gauge's pin, relative to the largest diagonal entry: stiff enough to fix the vertices.
constexpr double kGaugePin = 1e4;
// Diagonal shift of the exact Hessian relative to each entry (rounding-level regularization).
constexpr double kExactShiftOfEntry = 1e-12;
// A factor smaller than this (bytes) gains nothing from huge pages.
constexpr std::size_t kHugePage = std::size_t{2} << 20;
constexpr std::size_t kHugeFactorMin = 8 * kHugePage;

// Allocates the numeric values of an analysed supernodal factor now and asks the kernel for
// transparent huge pages on them (THP is "madvise" on this VM), before anything touches them.
// With 4 KiB pages the first factorization of each level faulted its factor in page by page
// (igea's final level: 2.1 s instead of 0.7 s for the later ones). Numerics unchanged.
void huge_page_factor(cholmod_factor* L, cholmod_common& cc) {
  if (!L || !L->is_super || L->xtype != CHOLMOD_PATTERN ||
      L->xsize * sizeof(double) < kHugeFactorMin)
    return;
  if (!cholmod_change_factor(CHOLMOD_REAL, 1, 1, 1, 1, L, &cc) || !L->x) return;
  advise_huge_pages(L->x, L->xsize * sizeof(double));
  // Faulted in here: for the final level that is on the second core, ahead of the factorizations
  // (horse: 110 MB, 0.2 s of system time in the first factorization otherwise).
  std::memset(L->x, 0, L->xsize * sizeof(double));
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

// CHOLMOD postorders the elimination tree after our nested-dissection order. Left in the
// factor, that permutation costs every factorization two transposes of the matrix (the permuted
// path of cholmod_factorize); folded into the vertex numbering, the matrix arrives in factor order
// and is used as stored: the same supernodes and the same factor, bit for bit (horse's final
// level; with CHOLMOD's own AMD order the factor changed in the last bits, so small systems keep
// it). The postorder keeps each vertex's two unknowns adjacent (the first is the second's only
// child in the elimination tree), so it is a vertex permutation; otherwise nothing is folded.
void fold_postorder(PreparedNewtonSystem& sys, const std::vector<Face>& faces, Index nf) {
  const cholmod_factor* L = sys.cholesky.factor();
  if (!L || L->ordering == CHOLMOD_NATURAL || !L->Perm) return;
  const int* perm = static_cast<const int*>(L->Perm);
  std::vector<int> position(static_cast<std::size_t>(sys.n_free));
  for (int j = 0; j < sys.n_free; ++j) {
    if (perm[2 * j] % 2 != 0 || perm[2 * j + 1] != perm[2 * j] + 1) return;
    position[perm[2 * j] / 2] = j;
  }
  for (int& x : sys.var)
    if (x >= 0) x = position[x];
  sys.pattern = build_pattern_matrix(faces, nf, sys.var, 2 * sys.n_free);
  cholmod_common& cc = sys.cholesky.cholmod();
  cc.nmethods = 1;
  cc.method[0].ordering = CHOLMOD_NATURAL;
  cc.postorder = 0;
  sys.cholesky.analyzePattern(sys.pattern.matrix);
}

struct BlasState {
  std::mutex mutex;
  int users = 0;
  int previous = 0;
  int previous_levels = -1;
};

BlasState& blas_state() {
  static BlasState s;
  return s;
}

}  // namespace

void set_up_system(PreparedNewtonSystem& sys, const std::vector<Face>& faces, Index nf, Index nv,
                   const std::uint8_t* fixed, int nested_dissection_vertices) {
  sys.n_vertices = nv;
  sys.var.assign(nv, -1);
  sys.n_free = 0;
  for (Index v = 0; v < nv; ++v)
    if (!(fixed && fixed[v])) sys.var[v] = sys.n_free++;
  if (sys.n_free == 0) return;
  const DirectOpenMpRegions direct;
  SupernodalLLT& cholesky = sys.cholesky;
  bool nested = false;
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
      nested = true;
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
  // "Not positive definite" is an answer here (the exact Hessian), not an error to print; at
  // print level 1 CHOLMOD still prints it as "CHOLMOD error", and the library never prints.
  cholesky.cholmod().print = 0;
  // The pattern is fixed, so one symbolic analysis serves every step.
  cholesky.analyzePattern(sys.pattern.matrix);
  if (nested && cholesky.info() == Eigen::Success) fold_postorder(sys, faces, nf);
  huge_page_factor(cholesky.factor(), cholesky.cholmod());
  sys.analysed = true;
}

// Restoring per scope let one job factorize with the thread count another had just restored
// (two concurrent parametrizations of one mesh differed by 1.7e-10), hence the count of users.
ScopedSerialBlas::ScopedSerialBlas() {
  BlasState& s = blas_state();
  std::lock_guard lock(s.mutex);
  if (s.users++ > 0) return;
  if (openblas_get_num_threads && openblas_set_num_threads) {
    s.previous = openblas_get_num_threads();
    openblas_set_num_threads(1);
  }
  if (omp_get_max_active_levels && omp_set_max_active_levels) {
    s.previous_levels = omp_get_max_active_levels();
    omp_set_max_active_levels(0);
  }
}

ScopedSerialBlas::~ScopedSerialBlas() {
  BlasState& s = blas_state();
  std::lock_guard lock(s.mutex);
  if (--s.users > 0) return;
  if (s.previous > 0) openblas_set_num_threads(s.previous);
  if (s.previous_levels >= 0) omp_set_max_active_levels(s.previous_levels);
  s.previous = 0;
  s.previous_levels = -1;
}

// The energy's own Hessian (the sum of the unprojected face Hessians) plus μ·I with the gauge
// pinned: Levenberg-Marquardt with μ ∝ ‖g‖ keeps Newton's quadratic rate near a minimum.
bool factorize_exact(PreparedNewtonSystem& sys, std::vector<double>& exact_values,
                     const std::vector<int>& var, Gauge gauge, double gradient_norm,
                     GlobalNewtonStats& st) {
  Pattern& pattern = sys.pattern;
  SpMat& H = pattern.matrix;
  double* values = H.valuePtr();
  const int n = static_cast<int>(pattern.diagonal_slot.size());
  // exact_values holds the projected values after the swap, for the fallback.
  std::swap_ranges(values, values + H.nonZeros(), exact_values.data());
  const std::vector<double> unshifted(values, values + H.nonZeros());
  double dmax = 1e-300;
  for (int i = 0; i < n; ++i) dmax = std::max(dmax, values[pattern.diagonal_slot[i]]);
  double mu = kExactShift * gradient_norm;
  for (int raise = 0; raise <= kExactShiftRaises; ++raise, mu *= 10.0) {
    if (raise > 0) std::copy(unshifted.begin(), unshifted.end(), values);
    for (int i = 0; i < n; ++i) {
      double& d = values[pattern.diagonal_slot[i]];
      d += mu + kExactShiftOfEntry * std::abs(d);
    }
    if (gauge.b >= 0) {
      const double pin = kGaugePin * dmax;
      values[pattern.diagonal_slot[2 * var[gauge.a]]] += pin;
      values[pattern.diagonal_slot[2 * var[gauge.a] + 1]] += pin;
      values[pattern.diagonal_slot[2 * var[gauge.b]]] += pin;
    }
    sys.cholesky.factorize(H);
    ++st.factorizations;
    ++st.exact_attempts;
    if (sys.cholesky.info() == Eigen::Success) return true;
  }
  ++st.exact_failures;
  std::copy(exact_values.begin(), exact_values.end(), values);
  return false;
}

}  // namespace globe::detail
