#include "sphere/detail/relax.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <queue>

namespace globe::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// kernel_point: the ring's centroid is unusable below this norm (a ring around a great circle).
constexpr double kMinCentroidNorm = 1e-12;
// ... ring vertices closer than this (squared) to the hint are the hint itself (its edge's end).
constexpr double kSameSquaredDistance = 1e-24;
// The first step from the hint is half the distance to the nearest other ring vertex (or this
// without one), halved up to kHintSteps times (2^-80: below any double's resolution of a unit
// vector) until inside the kernel.
constexpr double kDefaultHintStep = 0.1;
constexpr int kHintSteps = 80;
// Bisections of the arc from that point toward the centroid (2^-40 of the arc).
constexpr int kArcBisections = 40;
// relax_sweeps: rounds with fewer vertices than this run on the calling thread (starting the
// workers costs more than a few visits).
constexpr std::size_t kMinParallelRound = 64;
// ... and the others in tasks of this many visits (a visit is a few microseconds).
constexpr std::size_t kVisitsPerTask = 16;
// Each sweep visits this fraction of the pending vertices, those of highest priority: closer to
// the queue's order than sweeping all, for about the same visits (docs/sphere.md,
// "Batches").
constexpr double kSweepFraction = 0.25;

// Relative star-energy change of a move: the priority it adds to the vertex and its neighbours.
double relative_change(const MoveOutcome& o) {
  return (o.energy_before - o.energy_after) / std::max(o.energy_before, 1e-300);
}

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
    Outcome o = line_search_move(*this, p, directions_, rng_);
    for (int i = 1; i < iterations; ++i) {
      Outcome n = line_search_move(*this, o.point, directions_, rng_);
      o.energy_after = n.energy_after;
      o.point = n.point;
      o.moved = o.moved || n.moved;
    }
    return o;
  }
  return newton_move(*this, p, iterations);
}

Vec3 kernel_point(const VertexRelaxer& star, const Vec3& hint, const Vec3& hint_direction) {
  auto feasible = [&](const Vec3& p) { return star.feasible(p); };
  Vec3 c = Vec3::Zero();
  for (const StarFace& f : star.star()) c += f.sb;
  const bool has_c = c.norm() > kMinCentroidNorm;
  if (has_c) {
    c.normalize();
    if (feasible(c)) return c;
  }
  // Fallback: a point near the hint, stepping into the kernel along the hint direction.
  double r2 = kInf;
  for (const StarFace& f : star.star()) {
    const double d2 = (f.sb - hint).squaredNorm();
    if (d2 > kSameSquaredDistance) r2 = std::min(r2, d2);
  }
  double eta = std::isfinite(r2) ? 0.5 * std::sqrt(r2) : kDefaultHintStep;
  Vec3 f = Vec3::Zero();
  bool found = false;
  for (int i = 0; i < kHintSteps && !found; ++i, eta *= 0.5) {
    f = (hint + eta * hint_direction).normalized();
    found = feasible(f);
  }
  if (!found) return Vec3::Zero();
  if (!has_c) return f;
  // The kernel is convex: the feasible part of the arc f → c is an interval starting at f.
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < kArcBisections; ++i) {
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
    const double delta = relative_change(o);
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

RelaxStats relax_sweeps(const RelaxProblem& pr, VertexRelaxer& relaxer, double threshold,
                        std::int64_t max_visits, int threads) {
  RelaxStats stats;
  const std::vector<Face>& faces = *pr.faces;
  const Index n = pr.n_vertices;
  if (relaxer.method() != VertexOptimizer::Newton) threads = 1;
  // Per-worker copies of the relaxer (scratch only: the Newton move draws no random numbers).
  std::vector<std::unique_ptr<VertexRelaxer>> workers;
  std::optional<tbb::task_arena> arena;
  if (threads > 1) {
    arena.emplace(threads);
    for (int w = 0; w <= threads; ++w) workers.push_back(std::make_unique<VertexRelaxer>(relaxer));
  }
  std::vector<double> prio(n, kInf), delta(n, 0.0);
  if (pr.fixed)
    for (Index v = 0; v < n; ++v)
      if (pr.fixed[v]) prio[v] = 0.0;
  std::vector<int> round(n, -1);
  std::vector<Index> sweep, by_round;
  std::vector<double> cut;
  std::vector<std::size_t> round_start;
  for (;;) {
    sweep.clear();
    for (Index v = 0; v < n; ++v)
      if (prio[v] >= threshold) sweep.push_back(v);
    if (sweep.empty()) break;
    if (sweep.size() > 1) {
      // Only the pending vertices with the highest priorities (ties included), as the queue
      // would take them first: the visits go where the map still changes.
      cut.clear();
      for (Index v : sweep) cut.push_back(prio[v]);
      const std::size_t k = static_cast<std::size_t>(kSweepFraction * (cut.size() - 1));
      std::nth_element(cut.begin(), cut.begin() + k, cut.end(), std::greater<double>());
      const double bar = cut[k];
      std::size_t w = 0;
      for (Index v : sweep)
        if (prio[v] >= bar) sweep[w++] = v;
      sweep.resize(w);
    }
    if (stats.visits + static_cast<std::int64_t>(sweep.size()) > max_visits) {
      stats.converged = false;
      sweep.resize(static_cast<std::size_t>(std::max<std::int64_t>(max_visits - stats.visits, 0)));
      if (sweep.empty()) break;
    }
    // Rounds: one after the latest neighbour earlier in the sweep (round[] is -1 for vertices
    // not yet assigned in this sweep, and for those not in it).
    int n_rounds = 0;
    for (Index v : sweep) {
      int r = 0;
      for (Index f : pr.vertex_faces(v))
        for (Index u : faces[f])
          if (u != v) r = std::max(r, round[u] + 1);
      round[v] = r;
      n_rounds = std::max(n_rounds, r + 1);
    }
    round_start.assign(static_cast<std::size_t>(n_rounds) + 1, 0);
    for (Index v : sweep) ++round_start[static_cast<std::size_t>(round[v]) + 1];
    for (int k = 0; k < n_rounds; ++k) round_start[k + 1] += round_start[k];
    by_round.resize(sweep.size());
    {
      std::vector<std::size_t> fill(round_start.begin(), round_start.end() - 1);
      for (Index v : sweep) by_round[fill[static_cast<std::size_t>(round[v])]++] = v;
    }
    for (Index v : sweep) round[v] = -1;
    auto visit = [&](VertexRelaxer& rx, Index v) {
      rx.gather(v, pr.vertex_faces(v), faces, pr.positions, pr.sphere, pr.face_weight,
                pr.face_metric);
      const MoveOutcome o = rx.optimize(pr.sphere[v]);
      delta[v] = -1.0;  // not moved
      if (!o.moved) return;
      pr.sphere[v] = o.point;
      delta[v] = relative_change(o);
    };
    for (int k = 0; k < n_rounds; ++k) {
      const std::size_t lo = round_start[k], hi = round_start[k + 1];
      if (threads <= 1 || hi - lo < kMinParallelRound) {
        for (std::size_t j = lo; j < hi; ++j) visit(relaxer, by_round[j]);
      } else {
        arena->execute([&] {
          tbb::parallel_for(tbb::blocked_range<std::size_t>(lo, hi, kVisitsPerTask),
                            [&](const tbb::blocked_range<std::size_t>& br) {
                              const int slot = std::clamp(
                                  tbb::this_task_arena::current_thread_index(), 0, threads);
                              VertexRelaxer& rx = *workers[static_cast<std::size_t>(slot)];
                              for (std::size_t j = br.begin(); j < br.end(); ++j)
                                visit(rx, by_round[j]);
                            });
        });
      }
      // Priorities as relax_vertices updates them, in the round's (id) order.
      for (std::size_t j = lo; j < hi; ++j) {
        const Index v = by_round[j];
        ++stats.visits;
        prio[v] = 0.0;
        if (delta[v] < 0.0) continue;
        ++stats.moves;
        prio[v] = delta[v];
        for (Index f : pr.vertex_faces(v))
          for (Index u : faces[f])
            if (u != v && std::isfinite(prio[u]) && !(pr.fixed && pr.fixed[u]))
              prio[u] += 0.5 * delta[v];
      }
    }
    if (!stats.converged) break;
  }
  return stats;
}

}  // namespace globe::detail
