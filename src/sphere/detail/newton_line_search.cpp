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

LineSearchResult NewtonLineSearch::search(double e0, double slope, bool extrapolate,
                                          bool rounding_level, std::vector<Vec3>& out) {
  LineSearchResult r;
  double t = 1.0;
  for (int ls = 0; ls < kMaxHalvings; ++ls, t *= 0.5) {
    double e = trial(t, out);
    if (ls == 0 && e == kInf) {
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
