#include "sphere/detail/newton_line_search.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "globe/sphere/stretch.h"
#include "sphere/detail/parallel.h"

namespace globe::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Loops over fewer items run serially (a task arena costs more than it saves).
constexpr Index kSerialItems = 2048;
// Armijo's sufficient-decrease fraction of the predicted gain.
constexpr double kArmijo = 1e-4;
// Halvings before the search gives up (t = 2⁻³⁰: the step is lost in rounding).
constexpr int kMaxHalvings = 30;
// An infeasible full step: bisection steps on feasibility alone (no energy evaluations) for the
// longest feasible step (to 1/64), of which kInsideFlip is tried when it is above 1/2 ...
constexpr int kFeasibleBisections = 6;
// ... and the fraction of the longest feasible step tried first (just inside the first flip,
// where the energy's pole is still far enough for Armijo).
constexpr double kInsideFlip = 0.9;
// Longest extrapolation of an accepted full step (2, 4, 8): the clamped Hessians overestimate
// some curvatures, and a longer step often does better still (measured: fewer steps per level).
constexpr double kMaxExtrapolation = 8.0;
// The spherical area of an embedding is 4π up to rounding; a fold changes it by multiples of 4π.
constexpr double kAreaTolerance = 1e-6;
// At the energy's rounding level a full exact step is accepted unless it raises the energy by
// more than this fraction.
constexpr double kRoundingRise = 1e-14;

template <class F>
void parallel_items(Index n, int threads, const F& body) {
  parallel_range(0, n, n < kSerialItems ? 1 : threads, body);
}

}  // namespace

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

NewtonLineSearch::NewtonLineSearch(const LineSearchInput& in)
    : in_(in),
      face_value_(static_cast<std::size_t>(in.n_faces)),
      spare_(static_cast<std::size_t>(in.n_vertices)) {}

// The map moved by t·D written into `out`; true if every triangle stays positive and the total
// area 4π (per-face areas in parallel, summed in face order: the same for any thread count).
bool NewtonLineSearch::feasible(double t, std::vector<Vec3>& out) {
  const std::vector<int>& var = *in_.var;
  const Vec3* s = in_.sphere;
  parallel_items(in_.n_vertices, in_.threads, [&](Index v) {
    const int k = var[v];
    out[v] = k < 0 ? s[v]
                   : Vec3((s[v] + t * (in_.D[2 * k] * in_.U[v] + in_.D[2 * k + 1] * in_.W[v]))
                              .normalized());
  });
  const std::vector<Face>& faces = *in_.faces;
  parallel_items(in_.n_faces, in_.threads, [&](Index f) {
    const Face& tf = faces[f];
    face_value_[f] = is_positive_spherical_triangle(out[tf[0]], out[tf[1]], out[tf[2]])
                         ? std::max(spherical_triangle_area(out[tf[0]], out[tf[1]], out[tf[2]]),
                                    std::numeric_limits<double>::min())
                         : 0.0;
  });
  double area = 0.0;
  for (Index f = 0; f < in_.n_faces; ++f) {
    if (face_value_[f] == 0.0) return false;
    area += face_value_[f];
  }
  return std::abs(area - kFourPi) <= kAreaTolerance * kFourPi;
}

double NewtonLineSearch::trial(double t, std::vector<Vec3>& out) {
  return feasible(t, out) ? in_.energy(out.data()) : kInf;
}

// min over faces of the first flip on (0, 1/kInsideFlip]: a continuous function of the input.
double NewtonLineSearch::longest_feasible_step() {
  const std::vector<int>& var = *in_.var;
  const std::vector<Face>& faces = *in_.faces;
  parallel_items(in_.n_faces, in_.threads, [&](Index f) {
    Vec3 p[3], d[3];
    for (int a = 0; a < 3; ++a) {
      const Index v = faces[f][a];
      const int k = var[v];
      p[a] = in_.sphere[v];
      d[a] = k < 0 ? Vec3::Zero() : Vec3(in_.D[2 * k] * in_.U[v] + in_.D[2 * k + 1] * in_.W[v]);
    }
    face_value_[f] = first_flip(p, d, 1.0 / kInsideFlip);
  });
  double tmax = kInf;
  for (Index f = 0; f < in_.n_faces; ++f) tmax = std::min(tmax, face_value_[f]);
  return tmax;
}

LineSearchResult NewtonLineSearch::search(double e0, double slope, bool exact_max_step,
                                          bool extrapolate, bool rounding_level,
                                          std::vector<Vec3>& out) {
  LineSearchResult r;
  double t = 1.0;
  if (exact_max_step) {
    t = std::min(1.0, kInsideFlip * longest_feasible_step());
    r.limited = t < 1.0;
  }
  for (int ls = 0; ls < kMaxHalvings; ++ls, t *= 0.5) {
    double e = trial(t, out);
    if (!exact_max_step && ls == 0 && e == kInf) {
      // The full step flips a triangle (igea's final level: every step, a few spots).
      double lo = 0.0, hi = 1.0;
      for (int b = 0; b < kFeasibleBisections; ++b) {
        const double mid = 0.5 * (lo + hi);
        (feasible(mid, spare_) ? lo : hi) = mid;
      }
      if (kInsideFlip * lo > 0.5) {
        t = kInsideFlip * lo;
        e = trial(t, out);
      }
    }
    if (!(e <= e0 + kArmijo * t * slope) &&
        !(rounding_level && t == 1.0 && e <= e0 * (1.0 + kRoundingRise)))
      continue;
    for (double tx = 2.0 * t; t == 1.0 && extrapolate && tx <= kMaxExtrapolation; tx *= 2.0) {
      const double ex = trial(tx, spare_);
      if (!(ex < e)) break;
      e = ex;
      std::swap(out, spare_);
    }
    r.accepted = true;
    r.t = t;
    r.energy = e;
    return r;
  }
  return r;
}

}  // namespace globe::detail
