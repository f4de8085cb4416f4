#include "sphere/detail/global_newton.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "globe/core/timer.h"
#include "sphere/detail/newton_assembly.h"
#include "sphere/detail/newton_line_search.h"
#include "sphere/detail/newton_solve.h"
#include "sphere/detail/parallel.h"
#include "sphere/detail/stretch_plan.h"
#include "sphere/detail/tangent_basis.h"

namespace globe::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Loops over fewer items run serially (a task arena costs more than it saves).
constexpr Index kSerialItems = 2048;
// smooth_line_search: once a step gains less than this fraction, the plans are kept for the rest
// of the call, so the steps converge on one smooth function instead of cycling between two.
constexpr double kFreezePlansBelow = 1e-3;
// Polish: an exact step whose relative decrement is below this is at the energy's rounding level
// (its gain is invisible to Armijo) ...
constexpr double kPolishDecrement = 1e-14;
// ... and this many such steps end the polish (each squares the distance to the minimum again).
constexpr int kPolishExtraSteps = 2;
// While polishing, a projected step (the exact Hessian was not positive definite there) stops
// the call only when it gains less than this fraction: it is on its way to where exact steps work.
constexpr double kPolishTolerance = 1e-10;

template <class F>
void parallel_items(Index n, int threads, const F& body) {
  parallel_range(0, n, n < kSerialItems ? 1 : threads, body);
}

// The exact Hessian's three rotation directions have curvature O(‖g‖) of either sign (knight near
// its minimum: −1.3e-2 at ‖g‖ = 5e-3), which a shift small enough to keep Newton quadratic does
// not cover. Exact steps therefore fix the gauge: vertex 0 does not move and the vertex closest
// to 90° from it moves only towards or away from it, which leaves every map reachable up to a
// rotation. Only when no vertex is fixed (fixed vertices already fix the gauge).
Gauge choose_gauge(const Vec3* sphere, Index nv) {
  Gauge g;
  if (nv < 3) return g;
  g.a = 0;
  double best = 2.0;
  for (Index v = 1; v < nv; ++v) {
    const double c = std::abs(sphere[v].dot(sphere[0]));
    if (c < best) best = c, g.b = v;
  }
  return g;
}

// One call of global_newton: the system, the energy and the step loop.
class NewtonRun {
 public:
  NewtonRun(const GlobalNewtonProblem& pr, const StretchOptions& stretch,
            const GlobalNewtonOptions& options)
      : pr_(pr),
        stretch_(stretch),
        options_(options),
        faces_(*pr.faces),
        nf_(pr.n_faces),
        nv_(pr.n_vertices),
        threads_(std::max(1, options.threads)),
        assembler_(pr.n_faces) {}

  GlobalNewtonStats run();

 private:
  bool set_up();
  double sum_faces(const Vec3* s, bool planned);
  double energy(const Vec3* s) { return sum_faces(s, options_.smooth_line_search); }
  void make_plans(const Vec3* s);
  // One step from the current map; false when the call is over.
  bool step();
  bool small_gain(double rel, double t, double slope, bool exact_step, bool rounding_level);

  const GlobalNewtonProblem& pr_;
  const StretchOptions& stretch_;
  const GlobalNewtonOptions& options_;
  const std::vector<Face>& faces_;
  const Index nf_, nv_;
  const int threads_;
  GlobalNewtonStats st_;
  std::unique_ptr<PreparedNewtonSystem> own_;
  PreparedNewtonSystem* sys_ = nullptr;
  std::vector<int> var_;
  NewtonAssembler assembler_;
  std::vector<MeshTriangleData> mesh_tri_;
  std::vector<double> fe_;
  std::vector<FaceStretchPlan> plans_;  // smooth_line_search
  bool plans_frozen_ = false;
  std::vector<Vec3> U_, W_, cand_;
  std::vector<double> exact_values_;
  Eigen::VectorXd G_, D_;
  double ecur_ = 0.0;
  // The exact phase (exact_hessian_below), the polish, and a point where the exact step failed.
  bool exact_phase_ = false, polishing_ = false, skip_exact_ = false;
  int rounding_level_steps_ = 0;
  int iterations_ = 0;
};

// The prepared system (same topology, another vertex numbering) or one set up here.
bool NewtonRun::set_up() {
  if (pr_.prepared && pr_.prepared_vertex && !pr_.fixed && pr_.prepared->analysed &&
      pr_.prepared->n_vertices == nv_ && pr_.prepared->n_free == nv_) {
    sys_ = pr_.prepared;
    var_.resize(nv_);
    for (Index v = 0; v < nv_; ++v) var_[v] = sys_->var[pr_.prepared_vertex[v]];
  } else {
    Stopwatch analyze_watch;
    own_ = std::make_unique<PreparedNewtonSystem>();
    set_up_system(*own_, faces_, nf_, nv_, pr_.fixed, options_.nested_dissection_vertices);
    st_.seconds_solve += analyze_watch.seconds();
    sys_ = own_.get();
    var_ = sys_->var;
  }
  if (sys_->n_free == 0 || !sys_->analysed) return false;
  assign_face_slots(sys_->pattern, faces_, nf_, var_);
  mesh_tri_.resize(nf_);
  parallel_items(nf_, threads_, [&](Index f) {
    const Face& t = faces_[f];
    mesh_tri_[f] = mesh_triangle(pr_.positions[t[0]], pr_.positions[t[1]], pr_.positions[t[2]]);
  });
  fe_.resize(nf_);
  if (options_.smooth_line_search) plans_.resize(nf_);
  U_.resize(nv_);
  W_.resize(nv_);
  cand_.resize(nv_);
  G_.resize(2 * sys_->n_free);
  D_.resize(2 * sys_->n_free);
  return true;
}

// The weighted energy summed in face order (independent of the thread count); kInf if not
// finite. planned: on the plans of make_plans (smooth_line_search).
double NewtonRun::sum_faces(const Vec3* s, bool planned) {
  parallel_items(nf_, threads_, [&](Index f) {
    const Face& t = faces_[f];
    const FaceMetric* metric = pr_.face_metric ? &pr_.face_metric[f] : nullptr;
    const FaceStretch fs =
        planned ? face_stretch_planned(mesh_tri_[f], s[t[0]], s[t[1]], s[t[2]], stretch_, metric,
                                       plans_[f])
                : face_stretch(mesh_tri_[f], s[t[0]], s[t[1]], s[t[2]], stretch_, metric);
    fe_[f] = pr_.face_weight[f] * fs.energy;
  });
  double e = 0.0;
  for (double x : fe_) e += x;
  return std::isfinite(e) ? e : kInf;
}

// smooth_line_search: the adaptive quadrature of face_stretch jumps where a face's split edge or
// subdivision depth changes (knight: +1.7e-5 of the energy); a line search on it stalls at such
// a jump, and where it stalls depends on the last bits of the input. Steps then evaluate the
// quadrature planned at their starting point, the function the derivatives differentiate.
void NewtonRun::make_plans(const Vec3* s) {
  parallel_items(nf_, threads_, [&](Index f) {
    const Face& t = faces_[f];
    const FaceMetric* metric = pr_.face_metric ? &pr_.face_metric[f] : nullptr;
    plans_[f] = plan_face_stretch(mesh_tri_[f], s[t[0]], s[t[1]], s[t[2]], stretch_, metric);
    plans_[f].continuous = true;
  });
}

// Converged when a full step gains little, or when even the full step's predicted gain (the
// Newton decrement -g·d, relative) is small. A backtracked step that gains little is not
// convergence: it hit a nearly flipping triangle, and the next step, from a new linearization,
// usually goes on (cow × 1e6 stopped at a decrement of 1.4 % and efficiency 0.411, not 0.436).
bool NewtonRun::small_gain(double rel, double t, double slope, bool exact_step,
                           bool rounding_level) {
  if (rounding_level) ++rounding_level_steps_;
  if (polishing_)
    return exact_step ? rounding_level_steps_ > kPolishExtraSteps : rel < kPolishTolerance;
  const double tol = options_.relative_tolerance;
  if (rel >= tol) return false;
  return t == 1.0 || -slope < tol * ecur_;
}

bool NewtonRun::step() {
  Stopwatch hessian_watch;
  if (options_.smooth_line_search) {
    if (!plans_frozen_) make_plans(pr_.sphere);
    ecur_ = energy(pr_.sphere);
    if (!std::isfinite(ecur_)) return false;
  }
  const bool exact = exact_phase_ && !skip_exact_;
  skip_exact_ = false;
  const Gauge gauge = exact && sys_->n_free == nv_ ? choose_gauge(pr_.sphere, nv_) : Gauge{};
  for (Index v = 0; v < nv_; ++v) tangent_basis(pr_.sphere[v], U_[v], W_[v]);
  if (gauge.b >= 0) {
    // U[b]: the direction a rotation about vertex a moves it, pinned in factorize_exact.
    U_[gauge.b] = pr_.sphere[gauge.a].cross(pr_.sphere[gauge.b]).normalized();
    W_[gauge.b] = pr_.sphere[gauge.b].cross(U_[gauge.b]);
  }
  AssemblyInput in;
  in.faces = &faces_;
  in.n_faces = nf_;
  in.positions = pr_.positions;
  in.sphere = pr_.sphere;
  in.U = U_.data();
  in.W = W_.data();
  in.face_weight = pr_.face_weight;
  in.face_metric = pr_.face_metric;
  in.var = &var_;
  in.stretch = &stretch_;
  in.threads = threads_;
  in.chord_projection = options_.chord_space_projection;
  in.exact = exact;
  assembler_.assemble(in, sys_->pattern, G_, &exact_values_);
  st_.seconds_hessian += hessian_watch.seconds();

  Stopwatch solve_watch;
  const bool exact_step =
      exact && factorize_exact(*sys_, exact_values_, var_, gauge, G_.norm(), st_);
  if (!exact_step) {
    sys_->cholesky.factorize(sys_->pattern.matrix);
    ++st_.factorizations;
    if (sys_->cholesky.info() != Eigen::Success) return false;
  }
  D_ = -sys_->cholesky.solve(G_);
  st_.seconds_solve += solve_watch.seconds();
  const double slope = D_.allFinite() ? G_.dot(D_) : 0.0;
  if (!(slope < 0.0)) return false;

  Stopwatch ls_watch;
  LineSearchInput li;
  li.faces = &faces_;
  li.n_faces = nf_;
  li.n_vertices = nv_;
  li.sphere = pr_.sphere;
  li.U = U_.data();
  li.W = W_.data();
  li.var = &var_;
  li.D = D_.data();
  li.threads = threads_;
  li.energy = [&](const Vec3* s) { return energy(s); };
  NewtonLineSearch search(li);
  const bool rounding_level = polishing_ && exact_step && -slope < kPolishDecrement * ecur_;
  const LineSearchResult ls = search.search(ecur_, slope, !exact_step, rounding_level, cand_);
  st_.seconds_line_search += ls_watch.seconds();
  if (!ls.accepted) {
    skip_exact_ = exact_step;  // retry this point with the projected Hessian
    return exact_step;
  }
  const double rel = (ecur_ - ls.energy) / ecur_;
  std::copy(cand_.begin(), cand_.end(), pr_.sphere);
  ecur_ = ls.energy;
  ++st_.iterations;
  ++iterations_;
  if (options_.smooth_line_search && rel < kFreezePlansBelow) plans_frozen_ = true;
  if (rel < options_.exact_hessian_below) exact_phase_ = true;
  const bool small = small_gain(rel, ls.t, slope, exact_step, rounding_level);
  if (small && options_.polish && !polishing_) {
    polishing_ = exact_phase_ = true;  // the projected steps' end: exact steps from here on
    return true;
  }
  return !small;
}

GlobalNewtonStats NewtonRun::run() {
  if (options_.max_iterations <= 0 || !set_up()) return st_;
  ecur_ = sum_faces(pr_.sphere, false);
  st_.energy_before = st_.energy_after = ecur_;
  if (!std::isfinite(ecur_)) return st_;
  // OpenBLAS stays pinned to one thread for the whole call (its only BLAS use is CHOLMOD).
  const ScopedSerialBlas serial;
  while (iterations_ < options_.max_iterations && step()) {
  }
  st_.energy_after = options_.smooth_line_search ? sum_faces(pr_.sphere, false) : ecur_;
  return st_;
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
  NewtonRun run(pr, stretch, options);
  return run.run();
}

}  // namespace globe::detail
