#include "sphere/detail/parametrize_insert.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>

#include "globe/core/timer.h"

namespace globe::detail {
namespace {

// Rounds with fewer tasks than this run on the calling thread: starting the workers costs more
// than the few visits.
constexpr int kMinParallelTasks = 4;
// The placement direction degenerates when vr and vl are (numerically) the same direction from
// the split vertex; then the new vertex is pushed away from both instead.
constexpr double kMinDirection = 1e-12;

// Unit tangent at s pointing along the great circle toward q (zero if q is ±s).
Vec3 tangent_toward(const Vec3& s, const Vec3& q) {
  const Vec3 t = q - q.dot(s) * s;
  const double n = t.norm();
  return n > 0.0 ? Vec3(t / n) : Vec3::Zero();
}

}  // namespace

VisitScheduler::VisitScheduler(const ParamState& st)
    : last_round_(static_cast<std::size_t>(st.pm.n_vertices()), -1),
      reach_(static_cast<std::size_t>(st.pm.n_vertices()), 0),
      threads_(st.threads) {
  if (st.threads > 1 && st.options.method == VertexOptimizer::Newton) {
    arena_.emplace(st.threads);
    for (int w = 0; w < st.threads + 1; ++w)
      worker_relaxers_.push_back(std::make_unique<VertexRelaxer>(
          st.stretch, st.options.method, kPaperLineSearchDirections, st.options.seed));
  }
}

void VisitScheduler::visit(ParamState& st, VertexRelaxer& rx, Index v) const {
  rx.gather(v, st.refiner.vertex_faces(v), st.refiner.faces(), st.positions.data(),
            st.sphere.data(), st.weight.data(), st.metric);
  const VertexRelaxer::Outcome o = rx.optimize(st.sphere[v]);
  if (o.moved) st.sphere[v] = o.point;
}

void VisitScheduler::run_task(ParamState& st, VertexRelaxer& rx, int t) const {
  for (std::size_t q = task_start_[t]; q < task_start_[t + 1]; ++q) visit(st, rx, queue_[q]);
}

// Assigns each task its round (see the header) and sorts the tasks by round; returns the number
// of rounds.
int VisitScheduler::schedule_rounds(const ParamState& st) {
  const int n_tasks = static_cast<int>(task_start_.size()) - 1;
  round_of_.resize(n_tasks);
  int n_rounds = 0;
  for (int t = 0; t < n_tasks; ++t) {
    int rd = -1;
    for (std::size_t q = task_start_[t]; q < task_start_[t + 1]; ++q)
      for (Index f : st.refiner.vertex_faces(queue_[q]))
        for (Index u : st.refiner.faces()[f]) rd = std::max(rd, last_round_[u]);
    ++rd;
    for (std::size_t q = task_start_[t]; q < task_start_[t + 1]; ++q) last_round_[queue_[q]] = rd;
    round_of_[t] = rd;
    n_rounds = std::max(n_rounds, rd + 1);
  }
  round_start_.assign(static_cast<std::size_t>(n_rounds) + 1, 0);
  for (int rd : round_of_) ++round_start_[rd + 1];
  for (int k = 0; k < n_rounds; ++k) round_start_[k + 1] += round_start_[k];
  by_round_.resize(n_tasks);
  std::vector<int> fill(round_start_.begin(), round_start_.end() - 1);
  for (int t = 0; t < n_tasks; ++t) by_round_[fill[round_of_[t]]++] = t;
  for (Index v : queue_) last_round_[v] = -1;
  return n_rounds;
}

void VisitScheduler::run(ParamState& st) {
  if (queue_.empty()) return;
  const Stopwatch watch;
  st.result.vertex_visits += static_cast<std::int64_t>(queue_.size());
  task_start_.push_back(queue_.size());
  if (!arena_) {
    for (Index v : queue_) visit(st, st.relaxer, v);
  } else {
    const int n_rounds = schedule_rounds(st);
    for (int k = 0; k < n_rounds; ++k) {
      const int lo = round_start_[k], hi = round_start_[k + 1];
      if (hi - lo < kMinParallelTasks) {
        for (int j = lo; j < hi; ++j) run_task(st, st.relaxer, by_round_[j]);
        continue;
      }
      arena_->execute([&] {
        tbb::parallel_for(
            tbb::blocked_range<int>(lo, hi, 1), [&](const tbb::blocked_range<int>& br) {
              const int slot =
                  std::clamp(tbb::this_task_arena::current_thread_index(), 0, threads_);
              VertexRelaxer& rx = *worker_relaxers_[static_cast<std::size_t>(slot)];
              for (int j = br.begin(); j < br.end(); ++j) run_task(st, rx, by_round_[j]);
            });
      });
    }
  }
  for (Index v : reached_) reach_[v] = 0;
  reached_.clear();
  reach_tasks_ = 0;
  queue_.clear();
  task_start_.clear();
  st.result.seconds_insertion += watch.seconds();
}

Vec3 place_split_vertex(ParamState& st, const Vsplit& vs, Index vt) {
  // Start from the split vertex, in the direction that separates vr from vl (the side the new
  // vertex's faces lie on), then into the kernel (kernel_point).
  const std::vector<Vec3>& sph = st.sphere;
  const Vec3& s = sph[vs.vs];
  Vec3 dir = s.cross(tangent_toward(s, sph[vs.vr]) - tangent_toward(s, sph[vs.vl]));
  if (dir.norm() < kMinDirection)
    dir = -(tangent_toward(s, sph[vs.vr]) + tangent_toward(s, sph[vs.vl]));
  if (dir.norm() > 0.0) dir.normalize();
  st.relaxer.gather(vt, st.refiner.vertex_faces(vt), st.refiner.faces(), st.positions.data(),
                    sph.data(), st.weight.data());
  return kernel_point(st.relaxer, s, dir);
}

void VisitScheduler::queue_split(const ParamState& st, Index vt) {
  ring_.clear();
  for (Index f : st.refiner.vertex_faces(vt))
    for (Index u : st.refiner.faces()[f])
      if (u != vt) ring_.push_back(u);
  std::sort(ring_.begin(), ring_.end());
  ring_.erase(std::unique(ring_.begin(), ring_.end()), ring_.end());
  task_start_.push_back(queue_.size());
  queue_.push_back(vt);
  for (int pass = 0; pass < st.schedule.ring_passes; ++pass) {
    for (Index u : ring_) queue_.push_back(u);
    queue_.push_back(vt);
  }
}

bool VisitScheduler::touches_queue(const ParamState& st, const Vsplit& split) {
  if (queue_.empty()) return false;
  const std::vector<Face>& faces = st.refiner.faces();
  for (; reach_tasks_ < task_start_.size(); ++reach_tasks_) {
    const std::size_t end =
        reach_tasks_ + 1 < task_start_.size() ? task_start_[reach_tasks_ + 1] : queue_.size();
    for (std::size_t q = task_start_[reach_tasks_]; q < end; ++q)
      for (Index f : st.refiner.vertex_faces(queue_[q]))
        for (Index x : faces[f])
          if (!reach_[x]) {
            reach_[x] = 1;
            reached_.push_back(x);
          }
  }
  for (Index f : st.refiner.vertex_faces(split.vs))
    for (Index x : faces[f])
      if (reach_[x]) return true;
  return false;
}

}  // namespace globe::detail
