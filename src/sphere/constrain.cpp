// Feature constraints through the coarse-to-fine scheme: protected progressive mesh, features
// moved at a coarse level by a homotopy, pinned refinement (features.h has the outline).
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <string>

#include "globe/core/error.h"
#include "globe/core/spherical.h"
#include "globe/core/timer.h"
#include "globe/pm/progressive_mesh.h"
#include "globe/sphere/constrain.h"
#include "globe/sphere/optimize.h"
#include "globe/sphere/parametrize.h"

namespace globe {

namespace {

// Wendland's C² bump: 1 at r = 0, 0 with zero slope and curvature at r = 1.
double bump(double r) {
  if (r >= 1.0) return 0.0;
  const double u = 1.0 - r;
  return u * u * u * u * (4.0 * r + 1.0);
}

// The point a fraction t along the great circle from a to b (unit vectors, not antipodal).
Vec3 slerp(const Vec3& a, const Vec3& b, double t) {
  const double theta = arc_length(a, b);
  if (theta < 1e-15) return b;
  const double s = std::sin(theta);
  return ((std::sin((1.0 - t) * theta) / s) * a + (std::sin(t * theta) / s) * b).normalized();
}

Vec3 rotate(const Vec3& s, const Vec3& w) {
  const double angle = w.norm();
  if (angle == 0.0) return s;
  return Eigen::AngleAxisd(angle, w / angle) * s;
}

Index count_flipped(const std::vector<Face>& faces, const std::vector<Vec3>& s) {
  Index n = 0;
  for (const Face& f : faces)
    if (!is_positive_spherical_triangle(s[f[0]], s[f[1]], s[f[2]])) ++n;
  return n;
}

std::string feature_name(const std::string& mesh, std::size_t i, Index vertex) {
  return mesh + ": feature " + std::to_string(i) + " (vertex " + std::to_string(vertex) + ")";
}

[[noreturn]] void throw_unreachable(const std::string& mesh, std::size_t i, Index vertex,
                                    const std::string& detail) {
  throw_invalid_input(feature_name(mesh, i, vertex) +
                      " cannot reach its target without folding the map (" + detail +
                      "); check that the features correspond and are in the same order in every "
                      "file");
}

// The rotation R minimizing Σ |R a_i − b_i|² (Kabsch; one point: the shortest rotation).
Mat3 fit_rotation(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  if (a.size() == 1) return Eigen::Quaterniond::FromTwoVectors(a[0], b[0]).toRotationMatrix();
  Mat3 h = Mat3::Zero();
  for (std::size_t i = 0; i < a.size(); ++i) h += b[i] * a[i].transpose();
  Eigen::JacobiSVD<Mat3> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 d = Mat3::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) d(2, 2) = -1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

// Projection of the origin onto the affine hull of the points q (1 to 3), if it lies in their
// convex hull (barycentrics ≥ 0).
std::optional<Vec3> hull_projection(const Vec3* q, int m) {
  if (m == 1) return q[0];
  const Vec3 e1 = q[1] - q[0];
  if (m == 2) {
    const double d = e1.squaredNorm();
    if (!(d > 0.0)) return std::nullopt;
    const double t = -q[0].dot(e1) / d;
    if (t < 0.0 || t > 1.0) return std::nullopt;
    return Vec3(q[0] + t * e1);
  }
  const Vec3 e2 = q[2] - q[0];
  Eigen::Matrix2d g;
  g << e1.dot(e1), e1.dot(e2), e1.dot(e2), e2.dot(e2);
  const double det = g.determinant();
  if (!(std::abs(det) > 1e-14 * g(0, 0) * g(1, 1))) return std::nullopt;
  const Eigen::Vector2d ab = g.inverse() * Eigen::Vector2d(-q[0].dot(e1), -q[0].dot(e2));
  if (ab[0] < 0.0 || ab[1] < 0.0 || ab[0] + ab[1] > 1.0) return std::nullopt;
  return Vec3(q[0] + ab[0] * e1 + ab[1] * e2);
}

// The point of S deepest inside every half-space n_j · p > 0 (unit n_j): the direction of the
// minimum-norm point of conv{n_j} (minimax duality). That point lies on a face of the hull
// spanned by at most 3 of the n_j (Carathéodory), so the smallest projection of the origin over
// all such faces is exact; Gilbert's iteration first, which is exact enough when the kernel is
// wide, the enumeration when it is not (or for a feature's high-valence ring, not at all).
// Returns the point and its depth min_j n_j · p (≤ 0: the kernel is empty).
std::pair<Vec3, double> deepest_point(const std::vector<Vec3>& n) {
  auto depth_of = [&](const Vec3& x) {
    if (!(x.squaredNorm() > 1e-30)) return std::pair<Vec3, double>{Vec3::Zero(), 0.0};
    const Vec3 p = x.normalized();
    double depth = 1.0;
    for (const Vec3& v : n) depth = std::min(depth, v.dot(p));
    return std::pair<Vec3, double>{p, depth};
  };
  Vec3 x = Vec3::Zero();
  for (const Vec3& v : n) x += v;
  x /= static_cast<double>(n.size());
  for (int it = 0; it < 100 && x.squaredNorm() > 1e-30; ++it) {
    std::size_t j = 0;
    for (std::size_t i = 1; i < n.size(); ++i)
      if (n[i].dot(x) < n[j].dot(x)) j = i;
    const Vec3 d = n[j] - x;
    const double gap = -x.dot(d);  // |x|² − n_j·x: the duality gap
    if (gap <= 1e-3 * x.squaredNorm()) break;
    x += std::clamp(gap / d.squaredNorm(), 0.0, 1.0) * d;
  }
  auto best = depth_of(x);
  const std::size_t m = n.size();
  if (best.second > 0.0 && m > 24) return best;
  // y is the min-norm point of the hull iff every n_j · y ≥ |y|² (y supports the hull).
  auto try_face = [&](const Vec3* q, int c) {
    const auto y = hull_projection(q, c);
    if (!y || !(y->squaredNorm() > 1e-30)) return false;
    const double nn = y->squaredNorm();
    for (const Vec3& v : n)
      if (v.dot(*y) < nn * (1.0 - 1e-9)) return false;
    const auto cand = depth_of(*y);
    if (cand.second > best.second) best = cand;
    return true;
  };
  Vec3 q[3];
  for (std::size_t i = 0; i < m; ++i) {
    q[0] = n[i];
    if (try_face(q, 1)) return best;
  }
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = i + 1; j < m; ++j) {
      q[0] = n[i], q[1] = n[j];
      if (try_face(q, 2)) return best;
    }
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = i + 1; j < m; ++j)
      for (std::size_t k = j + 1; k < m; ++k) {
        q[0] = n[i], q[1] = n[j], q[2] = n[k];
        if (try_face(q, 3)) return best;
      }
  return best;
}

// The corners of the faces around each feature: how far its bump must reach so that its
// neighbours follow it.
std::vector<std::vector<Index>> feature_rings(const Mesh& mesh,
                                              const std::vector<Index>& features) {
  std::vector<std::vector<Index>> rings(features.size());
  std::map<Index, std::size_t> feature_of;
  for (std::size_t i = 0; i < features.size(); ++i) feature_of[features[i]] = i;
  for (const Face& f : mesh.faces)
    for (int c = 0; c < 3; ++c)
      if (const auto it = feature_of.find(f[c]); it != feature_of.end()) {
        rings[it->second].push_back(f[(c + 1) % 3]);
        rings[it->second].push_back(f[(c + 2) % 3]);
      }
  return rings;
}

// One homotopy step's rotation field: feature i moves from cur[i] to next[i], and the field
// Σ_j c_j bump(|p − cur_j| / radius_j) rotates every other point p.
struct WarpField {
  std::vector<double> radius;  // bump radius per feature
  std::vector<Vec3> cur, next;
  std::vector<Vec3> omega;  // the coefficients c_j (rotation vectors) once solved
  bool usable = true;       // false: a step too long for its bump, or a singular system
};

// Bump radii: out to the nearest other feature, but at least a few of its rings wide so that
// its neighbours follow it; overlapping bumps are made to interpolate by solving K c = ω.
WarpField warp_field(const std::vector<Vec3>& s, const std::vector<Index>& features,
                     const std::vector<std::vector<Index>>& rings, const std::vector<Vec3>& start,
                     const std::vector<Vec3>& goal, double t_next,
                     const ConstrainOptions& options) {
  const std::size_t k = features.size();
  WarpField w;
  w.radius.assign(k, options.warp_radius);
  w.cur.resize(k), w.next.resize(k), w.omega.resize(k);
  for (std::size_t i = 0; i < k; ++i) w.cur[i] = s[features[i]];
  for (std::size_t i = 0; i < k; ++i) {
    double nearest = kPi;
    for (std::size_t j = 0; j < k; ++j)
      if (i != j) nearest = std::min(nearest, arc_length(w.cur[i], w.cur[j]));
    double ring = 0.0;
    for (Index u : rings[i]) ring = std::max(ring, arc_length(w.cur[i], s[u]));
    w.radius[i] = std::min(options.warp_radius, std::max(nearest, 3.0 * ring));
  }
  for (std::size_t i = 0; i < k; ++i) {
    w.next[i] = slerp(start[i], goal[i], t_next);
    const double angle = arc_length(w.cur[i], w.next[i]);
    if (angle > options.max_step * w.radius[i]) w.usable = false;
    const Vec3 axis = w.cur[i].cross(w.next[i]);
    w.omega[i] = axis.norm() > 0.0 ? Vec3(axis.normalized() * angle) : Vec3::Zero();
  }
  Eigen::MatrixXd K(k, k);
  Eigen::MatrixXd W(k, 3);
  for (std::size_t i = 0; i < k; ++i) {
    W.row(i) = w.omega[i].transpose();
    for (std::size_t j = 0; j < k; ++j)
      K(i, j) = bump(arc_length(w.cur[i], w.cur[j]) / w.radius[j]);
  }
  const Eigen::MatrixXd C = K.partialPivLu().solve(W);
  for (std::size_t i = 0; i < k; ++i) w.omega[i] = C.row(i).transpose();
  if (!C.allFinite()) w.usable = false;
  return w;
}

// Applies the field to s, writing trial; true if trial is an embedding, else false with
// `worst` the feature nearest to the first folding triangle.
bool warp_trial(const Mesh& mesh, const std::vector<Vec3>& s, const std::vector<Index>& features,
                const WarpField& w, std::vector<Vec3>& trial, std::size_t& worst) {
  const std::size_t k = features.size();
  for (Index v = 0; v < mesh.n_vertices(); ++v) {
    Vec3 r = Vec3::Zero();
    bool moved = false;
    for (std::size_t i = 0; i < k; ++i) {
      const double b = bump(arc_length(s[v], w.cur[i]) / w.radius[i]);
      if (b > 0.0) r += b * w.omega[i], moved = true;
    }
    trial[v] = moved ? rotate(s[v], r).normalized() : s[v];
  }
  for (std::size_t i = 0; i < k; ++i) trial[features[i]] = w.next[i];
  for (const Face& f : mesh.faces)
    if (!is_positive_spherical_triangle(trial[f[0]], trial[f[1]], trial[f[2]])) {
      double best = 1e300;
      for (std::size_t i = 0; i < k; ++i) {
        const double d = arc_length(trial[f[0]], w.next[i]);
        if (d < best) best = d, worst = i;
      }
      return false;
    }
  return true;
}

// Moves features[i] of the embedding s of `faces` onto goal[i] along great circles; the rest of
// S follows a smooth rotation field; every accepted step keeps the map an embedding and is
// relaxed with the features pinned. Throws naming the feature (by labels[i]) that cannot move.
void homotopy(const Mesh& mesh, std::vector<Vec3>& s, const std::vector<Index>& features,
              const std::vector<Index>& labels, const std::vector<Vec3>& goal,
              const ConstrainOptions& options, const std::string& name, ConstrainResult& result,
              const Progress& progress) {
  const Index nv = mesh.n_vertices();
  const std::size_t k = features.size();
  std::vector<std::uint8_t> fixed(nv, 0);
  for (Index v : features) fixed[v] = 1;
  std::vector<Vec3> start(k);
  for (std::size_t i = 0; i < k; ++i) {
    start[i] = s[features[i]];
    result.max_distance = std::max(result.max_distance, arc_length(start[i], goal[i]));
    // Antipodal targets have no unique great circle.
    if (arc_length(start[i], goal[i]) > kPi - 1e-3)
      throw_unreachable(name, i, labels[i], "its target is antipodal to its image; align first");
  }
  SphereOptimizeOptions relax;
  relax.stretch = options.stretch;
  relax.fixed_vertices = fixed;
  relax.threads = options.threads;
  const std::vector<std::vector<Index>> rings = feature_rings(mesh, features);
  double t = 0.0, dt = 0.25, rescued_at = -1.0;
  std::vector<Vec3> trial(nv);
  while (t < 1.0 && k > 0) {
    const double t_next = std::min(1.0, t + dt);
    const WarpField field = warp_field(s, features, rings, start, goal, t_next, options);
    std::size_t worst = 0;
    if (!field.usable || !warp_trial(mesh, s, features, field, trial, worst)) {
      ++result.rejected_steps;
      dt *= 0.5;
      if (dt < 1e-2 && rescued_at != t) {
        // Short steps mean the neighbourhood ahead of a feature is crowded: relax the whole
        // map (features pinned) thoroughly once at this t, then retry with a longer step.
        rescued_at = t;
        relax.convergence_threshold = 1e-4;
        relax.max_visits_per_vertex = 20.0;
        relax.newton_iterations = 20;
        result.vertex_visits += optimize_sphere_map(mesh, s, relax).vertex_visits;
        relax.newton_iterations = 0;
        dt = 0.05;
        continue;
      }
      if (dt < options.min_step) {
        const double left = arc_length(s[features[worst]], goal[worst]);
        throw_unreachable(name, worst, labels[worst],
                          "stuck " + std::to_string(left) + " rad away on the coarse level");
      }
      continue;
    }
    s.swap(trial);
    t = t_next;
    ++result.steps;
    relax.convergence_threshold = options.step_threshold;
    relax.max_visits_per_vertex = options.step_visits_per_vertex;
    result.vertex_visits += optimize_sphere_map(mesh, s, relax).vertex_visits;
    dt = std::min(0.5, dt * 1.5);
    report_progress(progress, "constrain coarse", t);
  }
  for (std::size_t i = 0; i < k; ++i) s[features[i]] = goal[i];
}

// The checked, normalized targets of constrain_sphere_map; throws for bad input.
std::vector<Vec3> checked_goals(const Mesh& mesh, const std::vector<Vec3>& s,
                                std::span<const Index> vertices, std::span<const Vec3> targets,
                                const ConstrainOptions& options, const std::string& name) {
  const Index nv = mesh.n_vertices();
  const std::size_t k = vertices.size();
  if (static_cast<Index>(s.size()) != nv)
    throw_invalid_input(name + ": " + std::to_string(s.size()) + " sphere points for " +
                        std::to_string(nv) + " vertices");
  if (targets.size() != k)
    throw_invalid_input(name + ": " + std::to_string(k) + " pinned vertices but " +
                        std::to_string(targets.size()) + " targets");
  if (!(options.warp_radius > 0.0 && options.warp_radius <= kPi / 2) ||
      !(options.max_step > 0.0 && options.max_step <= 0.5) ||
      !(options.min_step > 0.0 && options.min_step < 0.1) || !(options.growth > 1.0) ||
      options.coarse_vertices < 8 || options.threads < 0)
    throw_invalid_input(
        "constrain: warp_radius must be in (0, π/2], max_step in (0, 0.5], min_step in (0, 0.1), "
        "growth > 1, coarse_vertices ≥ 8, threads ≥ 0");
  std::vector<std::uint8_t> seen(nv, 0);
  std::vector<Vec3> goal(k);
  for (std::size_t i = 0; i < k; ++i) {
    const Index v = vertices[i];
    if (v < 0 || v >= nv)
      throw_invalid_input(name + ": feature " + std::to_string(i) + ": vertex " +
                          std::to_string(v) + " is out of range (the mesh has " +
                          std::to_string(nv) + " vertices)");
    if (seen[v])
      throw_invalid_input(name + ": feature " + std::to_string(i) + ": vertex " +
                          std::to_string(v) +
                          " is pinned twice; each feature needs its own vertex");
    seen[v] = 1;
    if (!targets[i].allFinite() || targets[i].norm() < 1e-12)
      throw_invalid_input(name + ": feature " + std::to_string(i) + ": bad target point");
    goal[i] = targets[i].normalized();
  }
  for (std::size_t i = 0; i < k; ++i)
    for (std::size_t j = i + 1; j < k; ++j)
      if (arc_length(goal[i], goal[j]) < 1e-6)
        throw_invalid_input(name + ": features " + std::to_string(i) + " and " + std::to_string(j) +
                            " have the same target; targets must differ");
  const Index flipped0 = count_flipped(mesh.faces, s);
  if (flipped0 > 0)
    throw_invalid_input(name + ": the sphere map is not an embedding (" + std::to_string(flipped0) +
                        " flipped triangles) before constraining");
  return goal;
}

// The coarse level's own parametrization (cheap at this size), turned so its features best
// meet the targets (rotations are free). Carrying the given map down the collapses instead
// would start closer, but on thin parts (horse legs) the merged stars fold with no kernel left
// to repair them.
std::vector<Vec3> coarse_map(const Mesh& coarse, const std::vector<Index>& feature_pm,
                             const std::vector<Vec3>& goal, const ConstrainOptions& options) {
  SphereParamOptions po;
  po.effort = options.coarse_effort;
  po.threads = options.threads;
  po.stretch = options.stretch;
  po.canonical_orientation = false;
  std::vector<Vec3> sph = parametrize_sphere(coarse, po).sphere_points;
  std::vector<Vec3> a(feature_pm.size());
  for (std::size_t i = 0; i < feature_pm.size(); ++i) a[i] = sph[feature_pm[i]];
  const Mat3 r = fit_rotation(a, goal);
  for (Vec3& p : sph) p = (r * p).normalized();
  return sph;
}

// The sphere map of the PM's levels from the coarse one up, features (PM numbering) pinned:
// each split's vertex goes inside its ring's kernel, and every level (×options.growth vertices)
// is relaxed.
class PinnedRefinement {
 public:
  PinnedRefinement(const ProgressiveMesh& pm, Index coarse_n, const std::vector<Index>& feature_pm,
                   const ConstrainOptions& options, ConstrainResult& result)
      : pm_(pm),
        ref_(pm),
        coarse_n_(coarse_n),
        feature_pm_(feature_pm),
        options_(options),
        result_(result) {
    ref_.set_n_vertices(coarse_n);
    fixed_.assign(pm.n_vertices(), 0);
    for (Index v : feature_pm) fixed_[v] = 1;
    relax_.stretch = options.stretch;
    relax_.threads = options.threads;
  }

  Mesh mesh() const { return ref_.mesh(); }
  // The sphere points of the PM vertices (the current level's first).
  std::vector<Vec3>& points() { return sph_; }

  // Relaxes the current level with the features pinned.
  void relax_level(int newton, double tolerance, double visits, double threshold) {
    const Mesh level = ref_.mesh();
    std::vector<Vec3> ls(sph_.begin(), sph_.begin() + level.n_vertices());
    relax_.fixed_vertices.assign(fixed_.begin(), fixed_.begin() + level.n_vertices());
    relax_.newton_iterations = newton;
    relax_.newton_tolerance = tolerance;
    relax_.max_visits_per_vertex = visits;
    relax_.convergence_threshold = threshold;
    result_.vertex_visits += optimize_sphere_map(level, ls, relax_).vertex_visits;
    std::copy(ls.begin(), ls.end(), sph_.begin());
    ++result_.levels;
  }
  void relax_step_level() {
    relax_level(options_.level_newton_iterations, options_.level_tolerance,
                options_.level_visits_per_vertex, options_.step_threshold);
  }

  // Applies every split; throws naming the feature nearest to a split that finds no room.
  void refine_all(const std::string& name, std::span<const Index> vertices,
                  const Progress& progress) {
    const Index nv = pm_.n_vertices();
    sph_.resize(nv, Vec3::Zero());
    double next_level = static_cast<double>(coarse_n_) * options_.growth;
    report_progress(progress, "constrain", 0.0);
    while (ref_.refine()) {
      const Index vt = ref_.n_vertices() - 1;
      if (!place(vt)) {
        // Vertices near the split were placed since the last relaxation and crowd the kernel:
        // relax now and place again.
        ref_.coarsen();
        relax_step_level();
        ref_.refine();
        if (!place(vt)) throw_no_room(vt, name, vertices);
      }
      if (ref_.n_vertices() >= next_level && ref_.n_vertices() < nv) {
        const Stopwatch level_clock;
        relax_step_level();
        result_.seconds_levels += level_clock.seconds();
        next_level *= options_.growth;
        report_progress(progress, "constrain",
                        static_cast<double>(ref_.n_vertices()) / static_cast<double>(nv));
      }
    }
  }

 private:
  bool place(Index vt) { return center(vt) || split_near(vt); }

  bool star_ok(Index x) const {
    for (Index f : ref_.vertex_faces(x)) {
      const Face& t = ref_.faces()[f];
      if (!is_positive_spherical_triangle(sph_[t[0]], sph_[t[1]], sph_[t[2]])) return false;
    }
    return true;
  }

  // Moves x to the point deepest inside its ring's kernel; false (x unchanged) if none is found.
  bool center(Index x) {
    normals_.clear();
    for (Index f : ref_.vertex_faces(x)) {
      const Face& t = ref_.faces()[f];
      const int c = t[0] == x ? 0 : (t[1] == x ? 1 : 2);
      const Vec3 n = sph_[t[(c + 1) % 3]].cross(sph_[t[(c + 2) % 3]]);
      normals_.push_back(n.norm() > 0.0 ? Vec3(n.normalized()) : Vec3::Zero());
    }
    const auto [p, depth] = deepest_point(normals_);
    if (!(depth > 0.0)) return false;
    const Vec3 old = sph_[x];
    sph_[x] = p;
    if (!star_ok(x)) {
      sph_[x] = old;
      return false;
    }
    return true;
  }

  // Where the kernel is too thin for its centre to be found (or a crooked ring leaves none),
  // the new vertex goes next to vs instead: at vt = vs + ε d, the faces it took over from vs
  // keep their orientation for small ε, and the two new faces are positive for a direction d
  // with vl on its left and vr on its right, which always exists. The next relaxation moves it.
  bool split_near(Index vt) {
    const Vsplit& split = pm_.vsplits[vt - pm_.n_base_vertices()];
    const Vec3 c = sph_[split.vs];
    auto tangent = [&](const Vec3& q) {
      const Vec3 t = q - q.dot(c) * c;
      return t.norm() > 0.0 ? Vec3(t.normalized()) : Vec3::Zero();
    };
    const Vec3 e1 = tangent(sph_[split.vl]);
    if (e1.squaredNorm() == 0.0) return false;
    const Vec3 e2 = c.cross(e1);
    const Vec3 tr = tangent(sph_[split.vr]);
    const double phi_r = std::atan2(tr.dot(e2), tr.dot(e1));  // φ_l = 0
    double reach = kPi;
    for (Index w : ref_.ring(vt))
      if (w != split.vs) reach = std::min(reach, arc_length(c, sph_[w]));
    std::vector<double> angles = {0.5 * phi_r, 0.5 * phi_r + kPi, 0.5 * (phi_r - kPi),
                                  0.5 * (phi_r + kPi)};
    for (int j = 0; j < 64; ++j) angles.push_back(2.0 * kPi * j / 64.0);
    for (double eps = 0.3 * reach; eps > 1e-9 * reach; eps *= 0.1)
      for (double phi : angles) {
        const Vec3 d = std::cos(phi) * e1 + std::sin(phi) * e2;
        sph_[vt] = (c + std::tan(eps) * d).normalized();
        if (star_ok(vt)) return true;
      }
    return false;
  }

  [[noreturn]] void throw_no_room(Index vt, const std::string& name,
                                  std::span<const Index> vertices) const {
    const Index vs = pm_.vsplits[vt - pm_.n_base_vertices()].vs;
    std::size_t nearest = 0;
    for (std::size_t i = 1; i < feature_pm_.size(); ++i)
      if (arc_length(sph_[feature_pm_[i]], sph_[vs]) <
          arc_length(sph_[feature_pm_[nearest]], sph_[vs]))
        nearest = i;
    throw_unreachable(name, nearest, vertices[nearest],
                      "no room for vertex " + std::to_string(pm_.vertex_to_input[vt]) +
                          " near it at " + std::to_string(vt) + " vertices");
  }

  const ProgressiveMesh& pm_;
  PmRefiner ref_;
  Index coarse_n_;
  const std::vector<Index>& feature_pm_;
  const ConstrainOptions& options_;
  ConstrainResult& result_;
  std::vector<Vec3> sph_;
  std::vector<std::uint8_t> fixed_;  // the features, PM numbering
  SphereOptimizeOptions relax_;
  std::vector<Vec3> normals_;  // scratch of center()
};

}  // namespace

FeatureTargets choose_feature_targets(const std::vector<std::vector<Vec3>>& images) {
  if (images.empty() || images[0].empty())
    throw_invalid_input("feature targets: no models or no features");
  const std::size_t k = images[0].size();
  for (const auto& f : images)
    if (f.size() != k) throw_invalid_input("feature targets: feature lists of different lengths");
  FeatureTargets out;
  out.rotations.assign(images.size(), Mat3::Identity());
  out.targets = images[0];
  std::vector<Vec3> turned(k);
  for (int iteration = 0; iteration < 100; ++iteration) {
    double change = 0.0;
    for (std::size_t m = 0; m < images.size(); ++m) {
      const Mat3 r = fit_rotation(images[m], out.targets);
      change = std::max(change, (r - out.rotations[m]).norm());
      out.rotations[m] = r;
    }
    for (std::size_t i = 0; i < k; ++i) {
      Vec3 sum = Vec3::Zero();
      for (std::size_t m = 0; m < images.size(); ++m) sum += out.rotations[m] * images[m][i];
      if (sum.norm() < 1e-6)
        throw_invalid_input("morph: feature " + std::to_string(i) +
                            " lands on opposite sides of the sphere in the models; check the "
                            "feature files' order");
      out.targets[i] = sum.normalized();
    }
    if (change < 1e-12) break;
  }
  out.max_angle = 0.0;
  for (std::size_t m = 0; m < images.size(); ++m)
    for (std::size_t i = 0; i < k; ++i)
      out.max_angle =
          std::max(out.max_angle, arc_length(out.rotations[m] * images[m][i], out.targets[i]));
  return out;
}

ConstrainResult constrain_sphere_map(const Mesh& mesh, std::vector<Vec3>& s,
                                     std::span<const Index> vertices, std::span<const Vec3> targets,
                                     const ConstrainOptions& options, const Progress& progress) {
  Stopwatch clock;
  const std::string name = mesh.name.empty() ? std::string("mesh") : mesh.name;
  const Index nv = mesh.n_vertices();
  const std::size_t k = vertices.size();
  const std::vector<Vec3> goal = checked_goals(mesh, s, vertices, targets, options, name);
  ConstrainResult result;
  result.stretch_efficiency_before = measure_stretch(mesh, s, options.stretch).stretch_efficiency;
  if (k == 0) {
    result.stretch_efficiency = result.stretch_efficiency_before;
    result.seconds = clock.seconds();
    return result;
  }

  // 1. The features survive simplification to the coarsest levels.
  ProgressiveMeshOptions pmo;
  pmo.protected_vertices.assign(nv, 0);
  for (Index v : vertices) pmo.protected_vertices[v] = 1;
  const ProgressiveMeshResult pmr = build_progressive_mesh(
      mesh, pmo,
      [&](std::string_view, double f) { return !progress || progress("constrain pm", f); });
  const ProgressiveMesh& pm = pmr.pm;
  result.seconds_pm = pmr.seconds;
  std::vector<Index> pm_of(nv);
  for (Index v = 0; v < nv; ++v) pm_of[pm.vertex_to_input[v]] = v;
  std::vector<Index> feature_pm(k);
  Index coarse_n = std::min(options.coarse_vertices, nv);
  for (std::size_t i = 0; i < k; ++i) {
    feature_pm[i] = pm_of[vertices[i]];
    coarse_n = std::max(coarse_n, feature_pm[i] + 1);
  }
  result.coarse_vertices = coarse_n;

  // 2. The coarse level: its own map, turned, then the homotopy moves the features there.
  const Stopwatch coarse_clock;
  PinnedRefinement levels(pm, coarse_n, feature_pm, options, result);
  Mesh coarse = levels.mesh();
  coarse.name = name;
  std::vector<Vec3>& sph = levels.points();
  sph = coarse_map(coarse, feature_pm, goal, options);
  const std::vector<Index> labels(vertices.begin(), vertices.end());
  homotopy(coarse, sph, feature_pm, labels, goal, options, name, result, progress);
  levels.relax_step_level();
  result.seconds_coarse = coarse_clock.seconds();

  // 3. Pinned refinement, then the final relaxation.
  levels.refine_all(name, vertices, progress);
  const Stopwatch final_clock;
  levels.relax_level(options.final_newton_iterations, options.final_tolerance,
                     options.final_visits_per_vertex, options.final_threshold);
  result.seconds_final = final_clock.seconds();
  report_progress(progress, "constrain", 1.0);

  // 4. Statistics, in input numbering.
  for (Index v = 0; v < nv; ++v) s[pm.vertex_to_input[v]] = sph[v];
  for (std::size_t i = 0; i < k; ++i)
    result.max_error = std::max(result.max_error, (s[vertices[i]] - goal[i]).norm());
  const StretchResult st = measure_stretch(mesh, s, options.stretch);
  result.flipped_triangles = st.flipped_triangles;
  result.stretch_efficiency = st.stretch_efficiency;
  result.seconds = clock.seconds();
  return result;
}

}  // namespace globe
