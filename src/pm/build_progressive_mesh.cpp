// Progressive mesh construction by half-edge collapses (paper §3.5, Hoppe 1996); the cost and the
// legality tests are described in include/globe/pm/progressive_mesh.h and docs/pm.md.
//
// Data structure: flat face array (input corner slots kept, so orientation and corner order survive
// every collapse) plus one small vector of incident faces per vertex, started from the topology
// core's vertex-face lists (mesh/connectivity.h, built once by the input check). A half-edge
// collapse u -> v
// only rewrites the faces of u, so this is all the adjacency the collapse needs; neighbours are
// read off the faces (the vertex after u in each face of u). Measured against OpenMesh's
// halfedge mesh + decimater (bench/RESULTS-pm.md): about 3x less CPU time with more checks, and
// recording vsplits is trivial here.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <queue>
#include <string>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "globe/core/error.h"
#include "globe/core/timer.h"
#include "globe/pm/progressive_mesh.h"
#include "pm/detail/topology_check.h"

namespace globe {
namespace {

constexpr double kSqrt3 = 1.7320508075688772;

// Symmetric 4x4 quadric: [A b; b^T c] stored as its 10 distinct entries.
struct Quadric {
  std::array<double, 10> q{};  // a00 a01 a02 b0 a11 a12 b1 a22 b2 c

  void add_plane(const Vec3& n, double d, double w) {
    q[0] += w * n.x() * n.x();
    q[1] += w * n.x() * n.y();
    q[2] += w * n.x() * n.z();
    q[3] += w * n.x() * d;
    q[4] += w * n.y() * n.y();
    q[5] += w * n.y() * n.z();
    q[6] += w * n.y() * d;
    q[7] += w * n.z() * n.z();
    q[8] += w * n.z() * d;
    q[9] += w * d * d;
  }
  void operator+=(const Quadric& o) {
    for (int i = 0; i < 10; ++i) q[i] += o.q[i];
  }
  double eval(const Vec3& p) const {
    const double x = p.x(), y = p.y(), z = p.z();
    return x * (q[0] * x + 2.0 * (q[1] * y + q[2] * z + q[3])) +
           y * (q[4] * y + 2.0 * (q[5] * z + q[6])) + z * (q[7] * z + 2.0 * q[8]) + q[9];
  }
};

inline int slot_of(const Face& f, Index v) {
  return f[0] == v ? 0 : (f[1] == v ? 1 : 2);
}

// Costs are compared after rounding to 16 significant bits (relative 2^-16 = 1.5e-5): collapse
// costs that are equal in exact arithmetic (mirror-symmetric models) but differ in their last
// bits then tie and break by vertex id, so the same mesh scaled or translated — which changes
// only those bits — gets the same progressive mesh (issue 6: the cow x 1e6 had another base
// tetrahedron). A translation by 1e6 perturbs a unit-size model by 1e-10, so the rounding must
// be much coarser than float precision (2^-24 still reordered the icosphere's ties); costs
// within 1.5e-5 of each other are equally good collapses.
double comparable_cost(double c) {
  if (!(c > 0.0) || !std::isfinite(c)) return c;
  int exponent = 0;
  const double m = std::frexp(c, &exponent);
  return std::ldexp(std::nearbyint(std::ldexp(m, 16)), exponent - 16);
}

// Added to the cost of removing a protected vertex: larger than any quadric-plus-shape cost
// (coordinates are scaled to a unit diagonal, the shape term is at most 1e6).
constexpr double kProtectedPenalty = 1e12;

struct HeapEntry {
  double cost;
  Index vertex;
  std::uint32_t version;
  // std::priority_queue is a max-heap: "less" means "popped later".
  bool operator<(const HeapEntry& o) const {
    if (cost != o.cost) return cost > o.cost;
    return vertex > o.vertex;
  }
};

struct Collapse {
  Index u, v, vl, vr, fl, fr;  // input ids; fl = (v, u, vl), fr = (u, v, vr)
  std::uint8_t rot_l, rot_r;   // left rotations of (vs, vt, vl) / (vt, vs, vr) to input order
};

struct FanFace {
  Index f, a, b;  // face f = (u, a, b) in CCW order
  Vec3 n_old;     // (a - u) x (b - u)
  double len_old, ab2;
};

struct Evaluation {
  Index fl = -1, fr = -1, vl = -1, vr = -1;
  double cost = 0.0;
};

// Per-thread scratch of a vertex's collapse evaluation: its fan and the neighbour marks (for the
// link condition).
struct FanScratch {
  std::vector<FanFace> fan;
  std::vector<std::uint32_t> mark;
  std::uint32_t stamp = 0;
  std::int64_t rejected = 0;  // evaluations that failed a test
};

// The best collapse of one vertex: target -1 if none is legal.
struct BestCollapse {
  Index target = -1;
  double cost = 0.0;
};

// The initial costs are computed in parallel (each vertex's own slot) and queued in vertex
// order, so the heap does not depend on the thread count; below this many vertices in one
// thread.
constexpr Index kParallelVertices = 20000;
constexpr Index kVerticesPerTask = 1024;

enum class Mode { Strict = 0, Relaxed = 1, Topology = 2 };

class Simplifier {
 public:
  // `c`: the connectivity of `mesh` (require_closed_genus0's), whose vertex-face lists list
  // each vertex's faces in increasing order, as the collapse order was defined on.
  Simplifier(const Mesh& mesh, const Connectivity& c, const ProgressiveMeshOptions& options)
      : options_(options), faces_(mesh.faces) {
    const Index nv = mesh.n_vertices();
    const Index nf = mesh.n_faces();
    const double diag = bbox_diagonal(mesh);
    const double scale = diag > 0.0 ? 1.0 / diag : 1.0;
    Vec3 lo = mesh.positions[0];
    for (const Vec3& p : mesh.positions) lo = lo.cwiseMin(p);
    p_.resize(nv);
    for (Index i = 0; i < nv; ++i) p_[i] = (mesh.positions[i] - lo) * scale;

    vf_.resize(nv);
    for (Index i = 0; i < nv; ++i) {
      const auto first = c.vf_faces.begin() + c.vf_offsets[i];
      const auto last = c.vf_faces.begin() + c.vf_offsets[i + 1];
      vf_[i].reserve(static_cast<std::size_t>(last - first) + 2);
      vf_[i].assign(first, last);
    }
    face_alive_.assign(nf, 1);

    q_.resize(nv);
    for (Index f = 0; f < nf; ++f) {
      const Face& t = faces_[f];
      Vec3 n = (p_[t[1]] - p_[t[0]]).cross(p_[t[2]] - p_[t[0]]);
      const double len = n.norm();
      if (len <= 0.0) continue;
      n /= len;
      const double d = -n.dot(p_[t[0]]);
      const double area = 0.5 * len;
      for (Index v : t) q_[v].add_plane(n, d, area);
    }
    target_.assign(nv, -1);
    best_cost_.assign(nv, 0.0);
    version_.assign(nv, 0);
    main_.mark.assign(nv, 0);
    alive_vertices_ = nv;
    cos_strict_ = std::cos(options.max_normal_change_deg * kPi / 180.0);
    cos_relaxed_ = std::cos(options.relaxed_max_normal_change_deg * kPi / 180.0);
  }

  void run(ProgressiveMeshResult& result, const Progress& progress) {
    const Index target = options_.target_vertices;
    const Index total = alive_vertices_ - target;
    records_.reserve(std::max<Index>(total, 0));
    rebuild_heap();
    Index since_rebuild = 0;
    int rebuilds_in_mode = 0;
    Index next_report = 0;
    const Index report_step = std::max<Index>(1, total / 100);
    while (alive_vertices_ > target) {
      if (heap_.empty()) {
        // Entries of vertices two rings away from a collapse can go stale without a recompute;
        // a full rebuild catches them before the tests are relaxed.
        if (since_rebuild > 0 && rebuilds_in_mode < 16) {
          ++rebuilds_in_mode;
        } else if (mode_ != Mode::Topology) {
          mode_ = static_cast<Mode>(static_cast<int>(mode_) + 1);
          rebuilds_in_mode = 0;
        } else {
          throw_numerical_error("progressive mesh: no legal edge collapse left at " +
                                std::to_string(alive_vertices_) +
                                " vertices (the input is not a genus-0 manifold?)");
        }
        since_rebuild = 0;
        rebuild_heap();
        continue;
      }
      const HeapEntry top = heap_.top();
      heap_.pop();
      const Index u = top.vertex;
      if (top.version != version_[u]) continue;
      const Index v = target_[u];
      prepare_fan(u, main_);
      Evaluation e;
      if (!evaluate(u, v, e, main_)) {
        ++result.n_rejected_collapses;
        recompute(u);
        continue;
      }
      if (comparable_cost(e.cost) > top.cost) {  // stale (cheaper when queued): requeue
        recompute(u);
        continue;
      }
      collapse(u, v, e);
      ++since_rebuild;
      if (mode_ == Mode::Relaxed) ++result.n_relaxed_collapses;
      if (mode_ == Mode::Topology) ++result.n_topology_collapses;
      const Index done = static_cast<Index>(records_.size());
      if (done >= next_report) {
        report_progress(progress, "progressive mesh", static_cast<double>(done) / total);
        next_report = done + report_step;
      }
    }
    result.n_collapses = static_cast<Index>(records_.size());
  }

  ProgressiveMesh make_progressive_mesh(const Mesh& mesh) const {
    const Index nv = mesh.n_vertices();
    const Index nf = mesh.n_faces();
    const Index n_collapses = static_cast<Index>(records_.size());
    const Index nb = nv - n_collapses;
    const Index nbf = nf - 2 * n_collapses;

    std::vector<Index> pm_vertex(nv, -1), pm_face(nf, -1);
    Index next = 0;
    for (Index v = 0; v < nv; ++v)
      if (!vf_[v].empty()) pm_vertex[v] = next++;
    next = 0;
    for (Index f = 0; f < nf; ++f)
      if (face_alive_[f]) pm_face[f] = next++;
    for (Index j = 0; j < n_collapses; ++j) {
      const Collapse& c = records_[j];
      const Index i = n_collapses - 1 - j;  // vsplit index
      pm_vertex[c.u] = nb + i;
      pm_face[c.fl] = nbf + 2 * i;
      pm_face[c.fr] = nbf + 2 * i + 1;
    }

    ProgressiveMesh pm;
    pm.vertex_to_input.resize(nv);
    for (Index v = 0; v < nv; ++v) pm.vertex_to_input[pm_vertex[v]] = v;
    pm.face_to_input.resize(nf);
    for (Index f = 0; f < nf; ++f) pm.face_to_input[pm_face[f]] = f;
    pm.face_rotation.assign(nf, 0);

    Mesh& base = pm.base;
    base.name = mesh.name;
    base.positions.resize(nb);
    for (Index b = 0; b < nb; ++b) base.positions[b] = mesh.positions[pm.vertex_to_input[b]];
    base.faces.resize(nbf);
    for (Index b = 0; b < nbf; ++b) {
      const Face& t = faces_[pm.face_to_input[b]];
      base.faces[b] = {pm_vertex[t[0]], pm_vertex[t[1]], pm_vertex[t[2]]};
    }
    auto split_attribute = [&](const auto& input, auto& base_out, auto& vsplit_out) {
      if (input.empty()) return;
      base_out.resize(nb);
      for (Index b = 0; b < nb; ++b) base_out[b] = input[pm.vertex_to_input[b]];
      vsplit_out.resize(n_collapses);
      for (Index i = 0; i < n_collapses; ++i) vsplit_out[i] = input[pm.vertex_to_input[nb + i]];
    };
    split_attribute(mesh.normals, base.normals, pm.vsplit_normals);
    split_attribute(mesh.colors, base.colors, pm.vsplit_colors);
    split_attribute(mesh.texcoords, base.texcoords, pm.vsplit_texcoords);
    if (!mesh.hole_faces.empty()) {
      pm.hole_faces.resize(nf);
      for (Index f = 0; f < nf; ++f) pm.hole_faces[f] = mesh.hole_faces[pm.face_to_input[f]];
      base.hole_faces.assign(pm.hole_faces.begin(), pm.hole_faces.begin() + nbf);
    }

    pm.vsplits.resize(n_collapses);
    for (Index j = 0; j < n_collapses; ++j) {
      const Collapse& c = records_[j];
      const Index i = n_collapses - 1 - j;
      Vsplit& s = pm.vsplits[i];
      s.vs = pm_vertex[c.v];
      s.vl = pm_vertex[c.vl];
      s.vr = pm_vertex[c.vr];
      s.position = mesh.positions[c.u];
      pm.face_rotation[nbf + 2 * i] = c.rot_l;
      pm.face_rotation[nbf + 2 * i + 1] = c.rot_r;
    }
    return pm;
  }

 private:
  void rebuild_heap() {
    heap_ = {};
    const Index nv = static_cast<Index>(vf_.size());
    std::vector<BestCollapse> best(static_cast<std::size_t>(nv));
    if (nv < kParallelVertices) {
      for (Index u = 0; u < nv; ++u)
        if (!vf_[u].empty()) best[u] = best_collapse(u, main_);
    } else {
      tbb::enumerable_thread_specific<FanScratch> scratch([nv] {
        FanScratch s;
        s.mark.assign(static_cast<std::size_t>(nv), 0);
        return s;
      });
      tbb::parallel_for(tbb::blocked_range<Index>(0, nv, kVerticesPerTask),
                        [&](const tbb::blocked_range<Index>& r) {
                          FanScratch& s = scratch.local();
                          for (Index u = r.begin(); u < r.end(); ++u)
                            if (!vf_[u].empty()) best[u] = best_collapse(u, s);
                        });
      for (const FanScratch& s : scratch) main_.rejected += s.rejected;
    }
    for (Index u = 0; u < nv; ++u)
      if (!vf_[u].empty()) queue_best(u, best[u]);
  }

  // Gathers the fan of u (each face as u, a, b in CCW order, with its current normal) and marks
  // the neighbours of u with a fresh stamp (for the link condition). evaluate() reads both.
  void prepare_fan(Index u, FanScratch& s) const {
    if (++s.stamp == 0) {
      std::fill(s.mark.begin(), s.mark.end(), 0);
      s.stamp = 1;
    }
    s.fan.clear();
    const Vec3& pu = p_[u];
    for (Index f : vf_[u]) {
      const Face& t = faces_[f];
      const int k = slot_of(t, u);
      FanFace ff;
      ff.f = f;
      ff.a = t[(k + 1) % 3];
      ff.b = t[(k + 2) % 3];
      const Vec3& pa = p_[ff.a];
      const Vec3& pb = p_[ff.b];
      ff.n_old = (pa - pu).cross(pb - pu);
      ff.len_old = ff.n_old.norm();
      ff.ab2 = (pa - pb).squaredNorm();
      s.mark[ff.a] = s.stamp;
      s.fan.push_back(ff);
      // evaluate(u, a) reads a's quadric and face list at random places: start those loads
      // now (the PM build waits on memory, not arithmetic; a hint, no change in results).
      __builtin_prefetch(&q_[ff.a]);
      __builtin_prefetch(reinterpret_cast<const char*>(&q_[ff.a]) + sizeof(Quadric) - 1);
      __builtin_prefetch(&vf_[ff.a]);
    }
    for (const FanFace& ff : s.fan) __builtin_prefetch(vf_[ff.a].data());
  }

  // Legality and cost of the half-edge collapse u -> v; needs prepare_fan(u) first.
  bool evaluate(Index u, Index v, Evaluation& e, const FanScratch& s) const {
    e.fl = e.fr = -1;
    for (const FanFace& ff : s.fan) {
      if (ff.a == v) {
        e.fr = ff.f;
        e.vr = ff.b;
      } else if (ff.b == v) {
        e.fl = ff.f;
        e.vl = ff.a;
      }
    }
    if (e.fl < 0 || e.fr < 0) return false;
    if (vf_[e.vl].size() <= 3 || vf_[e.vr].size() <= 3) return false;
    // Link condition: the common neighbours of u and v must be exactly vl and vr.
    int common = 0;
    for (Index f : vf_[v]) {
      const Face& t = faces_[f];
      if (s.mark[t[(slot_of(t, v) + 1) % 3]] == s.stamp && ++common > 2) return false;
    }
    if (common != 2) return false;

    const Vec3& pv = p_[v];
    const Vec3& pu = p_[u];
    double q_min = 1.0;
    const double cos_limit = mode_ == Mode::Strict ? cos_strict_ : cos_relaxed_;
    const double q_limit = mode_ == Mode::Strict ? options_.min_triangle_quality : 1e-9;
    for (const FanFace& ff : s.fan) {
      if (ff.f == e.fl || ff.f == e.fr) continue;
      const Vec3 da = p_[ff.a] - pv;
      const Vec3 db = p_[ff.b] - pv;
      const Vec3 n_new = da.cross(db);
      const double len_new = n_new.norm();
      const double s = da.squaredNorm() + db.squaredNorm() + ff.ab2;
      const double q = s > 0.0 ? 2.0 * kSqrt3 * len_new / s : 0.0;
      q_min = std::min(q_min, q);
      if (mode_ == Mode::Topology) continue;
      if (q < q_limit) return false;
      if (ff.len_old > 0.0 && ff.n_old.dot(n_new) < cos_limit * ff.len_old * len_new) return false;
    }
    double penalty = 0.0;
    if (!options_.protected_vertices.empty() && options_.protected_vertices[u]) {
      // Protected vertices go last: only in the topology-only pass, after every other vertex
      // (the penalty is beyond any scale-free quadric-plus-shape cost).
      if (mode_ != Mode::Topology) return false;
      penalty += kProtectedPenalty;
    }
    if (alive_vertices_ == 5 && options_.target_vertices == 4) {
      // The last collapse must leave a proper (positively oriented) tetrahedron.
      if (final_volume(u, v, e) <= 1e-9) {
        if (mode_ != Mode::Topology) return false;
        penalty = 1e6;
      }
    }
    const double l2 = (pu - pv).squaredNorm();
    q_min = std::max(q_min, 1e-6);
    Quadric sum = q_[u];
    sum += q_[v];
    e.cost = std::max(0.0, sum.eval(pv)) + options_.shape_weight * l2 * l2 * (1.0 / q_min - 1.0) +
             penalty;
    return true;
  }

  // Six times the signed volume of the tetrahedron that collapsing u -> v leaves (5 vertices now).
  double final_volume(Index u, Index v, const Evaluation& e) const {
    Index a = -1, b = -1;
    for (Index f : vf_[u]) {
      if (f == e.fl || f == e.fr) continue;
      const Face& t = faces_[f];
      const int k = slot_of(t, u);
      a = t[(k + 1) % 3];
      b = t[(k + 2) % 3];
      break;
    }
    if (a < 0) return 0.0;
    Index c = -1;
    for (Index w : {u, v})
      for (Index f : vf_[w])
        for (Index x : faces_[f])
          if (x != u && x != v && x != a && x != b) c = x;
    if (c < 0) return 0.0;
    const Vec3& pv = p_[v];
    return (p_[b] - pv).dot((p_[a] - pv).cross(p_[c] - pv));
  }

  // The cheapest legal collapse of u (ties: the lowest target id); reads only the mesh.
  BestCollapse best_collapse(Index u, FanScratch& s) const {
    prepare_fan(u, s);
    Evaluation e;
    BestCollapse best;
    for (std::size_t k = 0; k < s.fan.size(); ++k) {
      const Index v = s.fan[k].a;
      if (!evaluate(u, v, e, s)) {
        ++s.rejected;
        continue;
      }
      e.cost = comparable_cost(e.cost);
      if (best.target < 0 || e.cost < best.cost || (e.cost == best.cost && v < best.target)) {
        best.cost = e.cost;
        best.target = v;
      }
    }
    return best;
  }

  void queue_best(Index u, const BestCollapse& best) {
    ++version_[u];
    target_[u] = -1;
    if (best.target < 0) return;
    target_[u] = best.target;
    best_cost_[u] = best.cost;
    heap_.push({best.cost, u, version_[u]});
  }

  void recompute(Index u) { queue_best(u, best_collapse(u, main_)); }

  static void erase_face(std::vector<Index>& list, Index f) {
    auto it = std::find(list.begin(), list.end(), f);
    *it = list.back();
    list.pop_back();
  }

  void collapse(Index u, Index v, const Evaluation& e) {
    Collapse c{u, v, e.vl, e.vr, e.fl, e.fr, 0, 0};
    // PM face (vs, vt, vl) starts at the slot of v in fl, (vt, vs, vr) at the slot of u in fr;
    // rotating left by (3 - slot) % 3 gives the input corner order back.
    c.rot_l = static_cast<std::uint8_t>((3 - slot_of(faces_[e.fl], v)) % 3);
    c.rot_r = static_cast<std::uint8_t>((3 - slot_of(faces_[e.fr], u)) % 3);
    records_.push_back(c);
    u_ring_.clear();
    for (Index f : vf_[u]) {
      const Face& t = faces_[f];
      u_ring_.push_back(t[(slot_of(t, u) + 1) % 3]);
    }

    face_alive_[e.fl] = face_alive_[e.fr] = 0;
    erase_face(vf_[v], e.fl);
    erase_face(vf_[v], e.fr);
    erase_face(vf_[e.vl], e.fl);
    erase_face(vf_[e.vr], e.fr);
    for (Index f : vf_[u]) {
      if (f == e.fl || f == e.fr) continue;
      Face& t = faces_[f];
      t[slot_of(t, u)] = v;
      vf_[v].push_back(f);
    }
    vf_[u].clear();
    vf_[u].shrink_to_fit();
    q_[v] += q_[u];
    ++version_[u];
    --alive_vertices_;

    recompute(v);
    // Copy the ring first: recompute() reuses the fan and the marks.
    ring_.clear();
    for (Index f : vf_[v]) {
      const Face& t = faces_[f];
      ring_.push_back(t[(slot_of(t, v) + 1) % 3]);
    }
    for (Index w : ring_) {
      // A neighbour of v that was not a neighbour of u kept its faces: only its collapse into v
      // changed (v's quadric and link), unless that was its best, then everything is redone.
      const bool near_u = std::find(u_ring_.begin(), u_ring_.end(), w) != u_ring_.end();
      if (near_u || target_[w] == v || target_[w] < 0) {
        recompute(w);
        continue;
      }
      prepare_fan(w, main_);
      Evaluation ew;
      if (!evaluate(w, v, ew, main_)) {
        ++main_.rejected;
        continue;
      }
      ew.cost = comparable_cost(ew.cost);
      if (ew.cost < best_cost_[w] || (ew.cost == best_cost_[w] && v < target_[w])) {
        ++version_[w];
        target_[w] = v;
        best_cost_[w] = ew.cost;
        heap_.push({ew.cost, w, version_[w]});
      }
    }
  }

  const ProgressiveMeshOptions& options_;
  std::vector<Face> faces_;
  std::vector<Vec3> p_;
  std::vector<std::vector<Index>> vf_;
  std::vector<std::uint8_t> face_alive_;
  std::vector<Quadric> q_;
  std::vector<Index> target_;
  std::vector<std::uint32_t> version_;
  FanScratch main_;  // the calling thread's
  std::priority_queue<HeapEntry> heap_;
  std::vector<Index> ring_, u_ring_;
  std::vector<double> best_cost_;
  std::vector<Collapse> records_;
  Index alive_vertices_ = 0;
  Mode mode_ = Mode::Strict;
  double cos_strict_ = 0.5, cos_relaxed_ = -0.9;

 public:
  std::int64_t n_rejected() const { return main_.rejected; }
};

void check_options(const ProgressiveMeshOptions& o, const Mesh& mesh) {
  if (o.target_vertices < 4)
    throw_invalid_input("progressive mesh: target_vertices must be >= 4 (got " +
                        std::to_string(o.target_vertices) + ")");
  if (!(o.shape_weight >= 0.0) || !std::isfinite(o.shape_weight))
    throw_invalid_input("progressive mesh: shape_weight must be finite and >= 0");
  if (!(o.max_normal_change_deg > 0.0 && o.max_normal_change_deg < 180.0) ||
      !(o.relaxed_max_normal_change_deg > 0.0 && o.relaxed_max_normal_change_deg < 180.0))
    throw_invalid_input("progressive mesh: normal-change thresholds must be in (0, 180) degrees");
  if (!(o.min_triangle_quality >= 0.0 && o.min_triangle_quality < 1.0))
    throw_invalid_input("progressive mesh: min_triangle_quality must be in [0, 1)");
  auto check_size = [&](std::size_t n, const char* what) {
    if (n != 0 && n != mesh.positions.size())
      throw_invalid_input(mesh.name + ": " + what + " has " + std::to_string(n) + " entries for " +
                          std::to_string(mesh.positions.size()) + " vertices");
  };
  check_size(mesh.normals.size(), "normals");
  check_size(mesh.colors.size(), "colors");
  check_size(mesh.texcoords.size(), "texcoords");
  if (!o.protected_vertices.empty() && o.protected_vertices.size() != mesh.positions.size())
    throw_invalid_input(mesh.name + ": protected_vertices has " +
                        std::to_string(o.protected_vertices.size()) + " entries for " +
                        std::to_string(mesh.positions.size()) + " vertices");
  if (!mesh.hole_faces.empty() && mesh.hole_faces.size() != mesh.faces.size())
    throw_invalid_input(mesh.name + ": hole_faces has " + std::to_string(mesh.hole_faces.size()) +
                        " entries for " + std::to_string(mesh.faces.size()) + " faces");
}

}  // namespace

ProgressiveMeshResult build_progressive_mesh(const Mesh& mesh,
                                             const ProgressiveMeshOptions& options,
                                             const Progress& progress) {
  Stopwatch timer;
  check_options(options, mesh);
  // The connectivity lives only until the simplifier has its own lists.
  Simplifier simplifier = [&] {
    const Connectivity connectivity = detail::require_closed_genus0(mesh);
    return Simplifier(mesh, connectivity, options);
  }();
  report_progress(progress, "progressive mesh", 0.0);
  ProgressiveMeshResult result;
  simplifier.run(result, progress);
  result.n_rejected_collapses += static_cast<Index>(simplifier.n_rejected());
  result.pm = simplifier.make_progressive_mesh(mesh);
  report_progress(progress, "progressive mesh", 1.0);
  result.seconds = timer.seconds();
  return result;
}

}  // namespace globe
