// Internal: the embedding-preserving one-vertex optimizer of globe (paper §3.5 "vertex
// optimization"), shared by the spherical parametrization (relax.h: the stretch of a mesh star)
// and the stretch-optimized domain maps (domain/optimize.cpp: the D → S stretch of a domain
// star). A star is any type with
//   double energy(const Vec3& p) const       // its energy with the vertex at p (+inf if not
//   finite) bool feasible(const Vec3& p) const       // every star triangle positive with the
//   vertex at p double local_scale(const Vec3& p) const  // distance from p to the nearest ring
//   vertex
// Every move is a point on the sphere that is feasible and lowers the energy, or no move: the
// vertex stays strictly inside the kernel of its 1-ring, so an embedding stays an embedding.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "globe/core/types.h"
#include "tangent_basis.h"  // same directory: the tests include this header by path

namespace globe::detail {

struct MoveOutcome {
  Vec3 point;            // new position (== old if not moved)
  double energy_before;  // star energy before
  double energy_after;   // star energy after
  bool moved;
};

namespace moves {
// Newton move: finite differences at this fraction of the local scale (shrunk by kFdShrink, up to
// kFdAttempts times, where a probe leaves the energy's finite domain).
constexpr double kFdStep = 1e-4;
constexpr double kFdShrink = 0.05;
constexpr int kFdAttempts = 3;
// The 2×2 Hessian is shifted until its smallest eigenvalue is this fraction of its largest (plus
// kHessianShift of it), so that the step is a descent direction.
constexpr double kHessianFloor = 1e-6;
constexpr double kHessianShift = 1e-3;
// A step is at most this fraction of the distance to the nearest ring vertex, and halved up to
// kBacktracks times until feasible and lower (2^-14: below that, the gain is at rounding level).
constexpr double kMaxStepFraction = 0.5;
constexpr int kBacktracks = 14;
// The paper's line search: first probe at this fraction of the local scale, golden-ratio
// bracketing (at most kBracketSteps), then one parabolic step.
constexpr double kProbeFraction = 0.05;
constexpr int kBracketSteps = 20;
constexpr double kGolden = 1.618;
// Gradient move: attempts per visit, and the per-vertex step's growth after an accepted and its
// shrinking after a rejected attempt (the step adapts to each vertex's curvature over visits).
constexpr int kGradientAttempts = 5;
constexpr double kStepGrowth = 1.3;
constexpr double kStepShrink = 0.4;
constexpr double kMinStep = 1e-12;
}  // namespace moves

/// Newton steps in the tangent plane at p: finite-difference gradient and Hessian of the star's
/// energy, made positive definite, capped, then backtracking until feasible and lower.
template <class Star>
MoveOutcome newton_move(const Star& star, const Vec3& p, int iterations) {
  using namespace moves;
  const double e0 = star.energy(p);
  MoveOutcome out{p, e0, e0, false};
  if (!std::isfinite(e0) || star.empty()) return out;
  Vec3 cur = p;
  double ecur = e0;
  for (int it = 0; it < iterations; ++it) {
    const double r = star.local_scale(cur);
    Vec3 u, w;
    tangent_basis(cur, u, w);
    auto at = [&](double x, double y) { return (cur + x * u + y * w).normalized(); };
    double h = kFdStep * r;
    double fxp = 0, fxm = 0, fyp = 0, fym = 0, fxy = 0;
    bool ok = false;
    for (int attempt = 0; attempt < kFdAttempts && !ok; ++attempt, h *= kFdShrink) {
      fxp = star.energy(at(h, 0));
      fxm = star.energy(at(-h, 0));
      fyp = star.energy(at(0, h));
      fym = star.energy(at(0, -h));
      fxy = star.energy(at(h, h));
      ok = std::isfinite(fxp) && std::isfinite(fxm) && std::isfinite(fyp) && std::isfinite(fym) &&
           std::isfinite(fxy);
    }
    if (!ok) break;
    h /= kFdShrink;
    const double gx = (fxp - fxm) / (2 * h), gy = (fyp - fym) / (2 * h);
    double hxx = (fxp - 2 * ecur + fxm) / (h * h);
    double hyy = (fyp - 2 * ecur + fym) / (h * h);
    const double hxy = (fxy - fxp - fyp + ecur) / (h * h);
    // Make the Hessian positive definite (Levenberg shift) so the step is a descent direction.
    const double tr = hxx + hyy;
    const double det = hxx * hyy - hxy * hxy;
    const double disc = std::sqrt(std::max(0.25 * tr * tr - det, 0.0));
    const double lmin = 0.5 * tr - disc;
    const double lmax = 0.5 * tr + disc;
    const double floor = kHessianFloor * std::max(std::abs(lmax), 1e-300);
    if (lmin < floor) {
      const double shift = floor - lmin + kHessianShift * std::abs(lmax);
      hxx += shift;
      hyy += shift;
    }
    const double d2 = hxx * hyy - hxy * hxy;
    if (!(d2 > 0.0)) break;
    double dx = -(hyy * gx - hxy * gy) / d2;
    double dy = -(-hxy * gx + hxx * gy) / d2;
    const double len = std::hypot(dx, dy);
    if (!(len > 0.0) || !std::isfinite(len)) break;
    const double cap = kMaxStepFraction * r;
    if (len > cap) {
      dx *= cap / len;
      dy *= cap / len;
    }
    bool accepted = false;
    double t = 1.0;
    for (int ls = 0; ls < kBacktracks; ++ls, t *= 0.5) {
      const Vec3 cand = at(t * dx, t * dy);
      if (!star.feasible(cand)) continue;
      const double ec = star.energy(cand);
      if (ec < ecur) {
        cur = cand;
        ecur = ec;
        accepted = true;
        break;
      }
    }
    if (!accepted) break;
    out.moved = true;
  }
  out.point = cur;
  out.energy_after = ecur;
  return out;
}

/// The paper's move: great-circle searches in `directions` random tangent directions, each
/// bracketed and finished by one parabolic step.
template <class Star>
MoveOutcome line_search_move(const Star& star, const Vec3& p, int directions,
                             std::mt19937_64& rng) {
  using namespace moves;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double e0 = star.energy(p);
  MoveOutcome out{p, e0, e0, false};
  if (!std::isfinite(e0) || star.empty()) return out;
  Vec3 cur = p;
  double ecur = e0;
  std::uniform_real_distribution<double> angle(0.0, 2.0 * kPi);
  for (int d = 0; d < directions; ++d) {
    Vec3 u, w;
    tangent_basis(cur, u, w);
    const double th = angle(rng);
    Vec3 dir = std::cos(th) * u + std::sin(th) * w;
    const double r = star.local_scale(cur);
    auto f = [&](double s) {
      const Vec3 q = (cur + s * dir).normalized();
      return star.feasible(q) ? star.energy(q) : kInf;
    };
    double best_s = 0.0, best_f = ecur;
    auto consider = [&](double s, double fs) {
      if (fs < best_f) {
        best_f = fs;
        best_s = s;
      }
    };
    double s = kProbeFraction * r;
    double f1 = f(s);
    double fa, fb, fc, a, b, c;
    // Downhill direction: +dir if the first step decreases, else -dir if that does; otherwise
    // the current point already brackets a minimum on [-s, s].
    double f_down = f1, fm = kInf;
    if (!(f1 < ecur)) {
      fm = f(-s);
      if (fm < ecur) {
        dir = -dir;
        f_down = fm;
      }
    }
    if (f_down < ecur) {
      a = 0, fa = ecur, b = s, fb = f_down;
      c = 2 * s;
      fc = f(c);
      for (int k = 0; k < kBracketSteps && fc < fb; ++k) {
        a = b, fa = fb, b = c, fb = fc;
        c = b + kGolden * (b - a);
        fc = f(c);
      }
    } else {
      a = -s, fa = fm, b = 0, fb = ecur, c = s, fc = f1;
    }
    consider(b, fb);
    consider(c, fc);
    if (std::isfinite(fa) && std::isfinite(fc)) {
      const double num = (b - a) * (b - a) * (fb - fc) - (b - c) * (b - c) * (fb - fa);
      const double den = (b - a) * (fb - fc) - (b - c) * (fb - fa);
      if (den != 0.0) {
        const double x = b - 0.5 * num / den;
        if (x > std::min(a, c) && x < std::max(a, c)) consider(x, f(x));
      }
    } else if (!std::isfinite(fc)) {
      const double x = 0.5 * (b + c);
      consider(x, f(x));
    }
    if (best_s != 0.0 && best_f < ecur) {
      cur = (cur + best_s * dir).normalized();
      ecur = best_f;
      out.moved = true;
    }
  }
  out.point = cur;
  out.energy_after = ecur;
  return out;
}

/// Gradient move with a per-vertex step (in/out, adapted over visits): along the negative
/// tangent part of `gradient` (the energy's gradient at p), up to kGradientAttempts tries.
template <class Star>
MoveOutcome gradient_move(const Star& star, const Vec3& p, const Vec3& gradient, double& step) {
  using namespace moves;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double e0 = star.feasible(p) ? star.energy(p) : kInf;
  MoveOutcome out{p, e0, e0, false};
  const Vec3 g = gradient - gradient.dot(p) * p;
  const double gn = g.norm();
  if (gn < 1e-300) return out;
  const Vec3 dir = -g / gn;
  for (int attempt = 0; attempt < kGradientAttempts; ++attempt) {
    const Vec3 q = (p + step * dir).normalized();
    const double e1 = star.feasible(q) ? star.energy(q) : kInf;
    if (e1 < e0) {
      out = {q, e0, e1, true};
      step *= kStepGrowth;
      break;
    }
    step *= kStepShrink;
  }
  step = std::max(step, kMinStep);
  return out;
}

}  // namespace globe::detail
