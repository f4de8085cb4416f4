#include "sphere/detail/relax.h"
#include "sphere/detail/tangent_basis.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace globe::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

void VertexRelaxer::gather(Index v, std::span<const Index> vf, const std::vector<Face>& faces,
                           const Vec3* positions, const Vec3* sphere, const double* face_weight,
                           const FaceMetric* face_metric) {
  star_.clear();
  for (Index f : vf) {
    const Face& t = faces[f];
    int k = t[0] == v ? 0 : (t[1] == v ? 1 : 2);
    const Index b = t[(k + 1) % 3], c = t[(k + 2) % 3];
    star_.push_back({mesh_triangle(positions[v], positions[b], positions[c]), sphere[b], sphere[c],
                     face_weight ? face_weight[f] : 1.0, face_metric ? &face_metric[f] : nullptr});
  }
}

double VertexRelaxer::energy(const Vec3& p) const {
  double e = 0.0;
  for (const StarFace& s : star_)
    e += s.weight * face_stretch(s.mesh, p, s.sb, s.sc, stretch_, s.metric).energy;
  return std::isfinite(e) ? e : kInf;
}

bool VertexRelaxer::feasible(const Vec3& p) const {
  for (const StarFace& s : star_)
    if (!is_positive_spherical_triangle(p, s.sb, s.sc)) return false;
  return true;
}

double VertexRelaxer::local_scale(const Vec3& p) const {
  double r2 = kInf;
  for (const StarFace& s : star_)
    r2 = std::min({r2, (s.sb - p).squaredNorm(), (s.sc - p).squaredNorm()});
  return std::sqrt(r2);
}

VertexRelaxer::Outcome VertexRelaxer::optimize(const Vec3& p, int iterations) {
  if (method_ == VertexOptimizer::PaperLineSearch) {
    Outcome o = line_search(p);
    for (int i = 1; i < iterations; ++i) {
      Outcome n = line_search(o.point);
      o.energy_after = n.energy_after;
      o.point = n.point;
      o.moved = o.moved || n.moved;
    }
    return o;
  }
  return newton(p, iterations);
}

VertexRelaxer::Outcome VertexRelaxer::newton(const Vec3& p, int iterations) {
  const double e0 = energy(p);
  Outcome out{p, e0, e0, false};
  if (!std::isfinite(e0) || star_.empty()) return out;
  Vec3 cur = p;
  double ecur = e0;
  for (int it = 0; it < iterations; ++it) {
    const double r = local_scale(cur);
    Vec3 u, w;
    tangent_basis(cur, u, w);
    auto at = [&](double x, double y) { return (cur + x * u + y * w).normalized(); };
    double h = 1e-4 * r;
    double fxp = 0, fxm = 0, fyp = 0, fym = 0, fxy = 0;
    bool ok = false;
    for (int attempt = 0; attempt < 3 && !ok; ++attempt, h *= 0.05) {
      fxp = energy(at(h, 0));
      fxm = energy(at(-h, 0));
      fyp = energy(at(0, h));
      fym = energy(at(0, -h));
      fxy = energy(at(h, h));
      ok = std::isfinite(fxp) && std::isfinite(fxm) && std::isfinite(fyp) && std::isfinite(fym) &&
           std::isfinite(fxy);
    }
    if (!ok) break;
    h /= 0.05;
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
    const double floor = 1e-6 * std::max(std::abs(lmax), 1e-300);
    if (lmin < floor) {
      const double shift = floor - lmin + 1e-3 * std::abs(lmax);
      hxx += shift;
      hyy += shift;
    }
    const double d2 = hxx * hyy - hxy * hxy;
    if (!(d2 > 0.0)) break;
    double dx = -(hyy * gx - hxy * gy) / d2;
    double dy = -(-hxy * gx + hxx * gy) / d2;
    const double len = std::hypot(dx, dy);
    if (!(len > 0.0) || !std::isfinite(len)) break;
    const double cap = 0.5 * r;
    if (len > cap) {
      dx *= cap / len;
      dy *= cap / len;
    }
    bool accepted = false;
    double t = 1.0;
    for (int ls = 0; ls < 14; ++ls, t *= 0.5) {
      const Vec3 cand = at(t * dx, t * dy);
      if (!feasible(cand)) continue;
      const double ec = energy(cand);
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

VertexRelaxer::Outcome VertexRelaxer::line_search(const Vec3& p) {
  const double e0 = energy(p);
  Outcome out{p, e0, e0, false};
  if (!std::isfinite(e0) || star_.empty()) return out;
  Vec3 cur = p;
  double ecur = e0;
  std::uniform_real_distribution<double> angle(0.0, 2.0 * kPi);
  for (int d = 0; d < directions_; ++d) {
    Vec3 u, w;
    tangent_basis(cur, u, w);
    const double th = angle(rng_);
    Vec3 dir = std::cos(th) * u + std::sin(th) * w;
    const double r = local_scale(cur);
    auto f = [&](double s) {
      const Vec3 q = (cur + s * dir).normalized();
      return feasible(q) ? energy(q) : kInf;
    };
    double best_s = 0.0, best_f = ecur;
    auto consider = [&](double s, double fs) {
      if (fs < best_f) {
        best_f = fs;
        best_s = s;
      }
    };
    double s = 0.05 * r;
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
      for (int k = 0; k < 20 && fc < fb; ++k) {
        a = b, fa = fb, b = c, fb = fc;
        c = b + 1.618 * (b - a);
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

Vec3 kernel_point(const VertexRelaxer& star, const Vec3& hint, const Vec3& hint_direction) {
  auto feasible = [&](const Vec3& p) { return star.feasible(p); };
  Vec3 c = Vec3::Zero();
  for (const StarFace& f : star.star()) c += f.sb;
  const bool has_c = c.norm() > 1e-12;
  if (has_c) {
    c.normalize();
    if (feasible(c)) return c;
  }
  // Fallback: a point near the hint, stepping into the kernel along the hint direction.
  double r2 = kInf;
  for (const StarFace& f : star.star()) {
    const double d2 = (f.sb - hint).squaredNorm();
    if (d2 > 1e-24) r2 = std::min(r2, d2);
  }
  double eta = std::isfinite(r2) ? 0.5 * std::sqrt(r2) : 0.1;
  Vec3 f = Vec3::Zero();
  bool found = false;
  for (int i = 0; i < 80 && !found; ++i, eta *= 0.5) {
    f = (hint + eta * hint_direction).normalized();
    found = feasible(f);
  }
  if (!found) return Vec3::Zero();
  if (!has_c) return f;
  // The kernel is convex: the feasible part of the arc f → c is an interval starting at f.
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (feasible(((1 - mid) * f + mid * c).normalized()))
      lo = mid;
    else
      hi = mid;
  }
  const Vec3 q = ((1 - 0.5 * lo) * f + 0.5 * lo * c).normalized();
  return feasible(q) ? q : f;
}

RelaxStats relax_vertices(const RelaxProblem& pr, VertexRelaxer& relaxer,
                          std::span<const Index> seeds, double threshold, std::int64_t max_visits) {
  RelaxStats stats;
  std::vector<double> prio(pr.n_vertices, 0.0);
  std::priority_queue<std::pair<double, Index>> queue;
  auto push = [&](Index v, double p) {
    if (pr.fixed && pr.fixed[v]) return;
    prio[v] = p;
    queue.push({p, v});
  };
  if (seeds.empty()) {
    for (Index v = 0; v < pr.n_vertices; ++v) push(v, kInf);
  } else {
    for (Index v : seeds) push(v, kInf);
  }
  const std::vector<Face>& faces = *pr.faces;
  while (!queue.empty()) {
    const auto [p, v] = queue.top();
    queue.pop();
    if (p != prio[v]) continue;  // stale entry
    if (p < threshold) break;
    if (stats.visits >= max_visits) {
      stats.converged = false;
      break;
    }
    prio[v] = 0.0;
    ++stats.visits;
    relaxer.gather(v, pr.vertex_faces(v), faces, pr.positions, pr.sphere, pr.face_weight,
                   pr.face_metric);
    const auto o = relaxer.optimize(pr.sphere[v]);
    if (!o.moved) continue;
    ++stats.moves;
    pr.sphere[v] = o.point;
    const double delta = (o.energy_before - o.energy_after) / std::max(o.energy_before, 1e-300);
    push(v, prio[v] + delta);
    for (Index f : pr.vertex_faces(v)) {
      for (Index u : faces[f]) {
        if (u == v) continue;
        // Each neighbour appears in two faces of the star: half the change per face.
        if (std::isfinite(prio[u])) push(u, prio[u] + 0.5 * delta);
      }
    }
  }
  return stats;
}

}  // namespace globe::detail
