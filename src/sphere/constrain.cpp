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

double angle_between(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// The point a fraction t along the great circle from a to b (unit vectors, not antipodal).
Vec3 slerp(const Vec3& a, const Vec3& b, double t) {
  const double theta = angle_between(a, b);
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
    result.max_distance = std::max(result.max_distance, angle_between(start[i], goal[i]));
    // Antipodal targets have no unique great circle.
    if (angle_between(start[i], goal[i]) > kPi - 1e-3)
      throw_unreachable(name, i, labels[i], "its target is antipodal to its image; align first");
  }
  SphereOptimizeOptions relax;
  relax.stretch = options.stretch;
  relax.fixed_vertices = fixed;
  relax.threads = options.threads;
  std::vector<std::vector<Index>> rings(k);
  {
    std::map<Index, std::size_t> feature_of;
    for (std::size_t i = 0; i < k; ++i) feature_of[features[i]] = i;
    for (const Face& f : mesh.faces)
      for (int c = 0; c < 3; ++c)
        if (const auto it = feature_of.find(f[c]); it != feature_of.end()) {
          rings[it->second].push_back(f[(c + 1) % 3]);
          rings[it->second].push_back(f[(c + 2) % 3]);
        }
  }
  double t = 0.0, dt = 0.25, rescued_at = -1.0;
  std::vector<Vec3> trial(nv);
  while (t < 1.0 && k > 0) {
    const double t_next = std::min(1.0, t + dt);
    // Bump radii: out to the nearest other feature, but at least a few of its rings wide so that
    // its neighbours follow it; overlapping bumps are made to interpolate by solving K c = ω.
    std::vector<double> radius(k, options.warp_radius);
    std::vector<Vec3> cur(k), next(k), omega(k);
    for (std::size_t i = 0; i < k; ++i) cur[i] = s[features[i]];
    for (std::size_t i = 0; i < k; ++i) {
      double nearest = kPi;
      for (std::size_t j = 0; j < k; ++j)
        if (i != j) nearest = std::min(nearest, angle_between(cur[i], cur[j]));
      double ring = 0.0;
      for (Index u : rings[i]) ring = std::max(ring, angle_between(cur[i], s[u]));
      radius[i] = std::min(options.warp_radius, std::max(nearest, 3.0 * ring));
    }
    bool too_long = false;
    for (std::size_t i = 0; i < k; ++i) {
      next[i] = slerp(start[i], goal[i], t_next);
      const double angle = angle_between(cur[i], next[i]);
      if (angle > options.max_step * radius[i]) too_long = true;
      const Vec3 axis = cur[i].cross(next[i]);
      omega[i] = axis.norm() > 0.0 ? Vec3(axis.normalized() * angle) : Vec3::Zero();
    }
    Eigen::MatrixXd K(k, k);
    Eigen::MatrixXd W(k, 3);
    for (std::size_t i = 0; i < k; ++i) {
      W.row(i) = omega[i].transpose();
      for (std::size_t j = 0; j < k; ++j) K(i, j) = bump(angle_between(cur[i], cur[j]) / radius[j]);
    }
    const Eigen::MatrixXd C = K.partialPivLu().solve(W);
    for (std::size_t i = 0; i < k; ++i) omega[i] = C.row(i).transpose();
    if (!C.allFinite()) too_long = true;
    std::size_t worst = 0;
    bool ok = !too_long;
    if (ok) {
      for (Index v = 0; v < nv; ++v) {
        Vec3 w = Vec3::Zero();
        bool moved = false;
        for (std::size_t i = 0; i < k; ++i) {
          const double b = bump(angle_between(s[v], cur[i]) / radius[i]);
          if (b > 0.0) w += b * omega[i], moved = true;
        }
        trial[v] = moved ? rotate(s[v], w).normalized() : s[v];
      }
      for (std::size_t i = 0; i < k; ++i) trial[features[i]] = next[i];
      for (const Face& f : mesh.faces)
        if (!is_positive_spherical_triangle(trial[f[0]], trial[f[1]], trial[f[2]])) {
          ok = false;
          // Blame the feature nearest to the folding triangle.
          double best = 1e300;
          for (std::size_t i = 0; i < k; ++i) {
            const double d = angle_between(trial[f[0]], next[i]);
            if (d < best) best = d, worst = i;
          }
          break;
        }
    }
    if (!ok) {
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
        const double left = angle_between(s[features[worst]], goal[worst]);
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
          std::max(out.max_angle, angle_between(out.rotations[m] * images[m][i], out.targets[i]));
  return out;
}

ConstrainResult constrain_sphere_map(const Mesh& mesh, std::vector<Vec3>& s,
                                     std::span<const Index> vertices, std::span<const Vec3> targets,
                                     const ConstrainOptions& options, const Progress& progress) {
  Stopwatch clock;
  const std::string name = mesh.name.empty() ? std::string("mesh") : mesh.name;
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
  std::vector<std::uint8_t> protect(nv, 0);
  std::vector<Vec3> goal(k);
  for (std::size_t i = 0; i < k; ++i) {
    const Index v = vertices[i];
    if (v < 0 || v >= nv)
      throw_invalid_input(name + ": feature " + std::to_string(i) + ": vertex " +
                          std::to_string(v) + " is out of range (the mesh has " +
                          std::to_string(nv) + " vertices)");
    if (protect[v])
      throw_invalid_input(name + ": feature " + std::to_string(i) + ": vertex " +
                          std::to_string(v) +
                          " is pinned twice; each feature needs its own vertex");
    protect[v] = 1;
    if (!targets[i].allFinite() || targets[i].norm() < 1e-12)
      throw_invalid_input(name + ": feature " + std::to_string(i) + ": bad target point");
    goal[i] = targets[i].normalized();
  }
  for (std::size_t i = 0; i < k; ++i)
    for (std::size_t j = i + 1; j < k; ++j)
      if (angle_between(goal[i], goal[j]) < 1e-6)
        throw_invalid_input(name + ": features " + std::to_string(i) + " and " + std::to_string(j) +
                            " have the same target; targets must differ");
  const Index flipped0 = count_flipped(mesh.faces, s);
  if (flipped0 > 0)
    throw_invalid_input(name + ": the sphere map is not an embedding (" + std::to_string(flipped0) +
                        " flipped triangles) before constraining");
  ConstrainResult result;
  result.stretch_efficiency_before = measure_stretch(mesh, s, options.stretch).stretch_efficiency;
  if (k == 0) {
    result.stretch_efficiency = result.stretch_efficiency_before;
    result.seconds = clock.seconds();
    return result;
  }

  // 1. The features survive simplification to the coarsest levels.
  ProgressiveMeshOptions pmo;
  pmo.protected_vertices = protect;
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

  // 2. The coarse level: parametrized on its own (cheap at this size), turned so its features
  // best meet the targets (rotations are free), then the homotopy moves them there. Carrying the
  // given map down the collapses instead would start closer, but on thin parts (horse legs) the
  // merged stars fold with no kernel left to repair them.
  const Stopwatch coarse_clock;
  PmRefiner ref(pm);
  ref.set_n_vertices(coarse_n);
  Mesh coarse = ref.mesh();
  coarse.name = name;
  SphereParamOptions po;
  po.effort = options.coarse_effort;
  po.threads = options.threads;
  po.stretch = options.stretch;
  po.canonical_orientation = false;
  std::vector<Vec3> sph = parametrize_sphere(coarse, po).sphere_points;
  {
    std::vector<Vec3> a(k);
    for (std::size_t i = 0; i < k; ++i) a[i] = sph[feature_pm[i]];
    const Mat3 r = fit_rotation(a, goal);
    for (Vec3& p : sph) p = (r * p).normalized();
  }
  std::vector<Vec3> normals;
  // Moves x to the point deepest inside its ring's kernel; false (x unchanged) if none is found.
  auto center = [&](Index x) {
    normals.clear();
    for (Index f : ref.vertex_faces(x)) {
      const Face& t = ref.faces()[f];
      const int c = t[0] == x ? 0 : (t[1] == x ? 1 : 2);
      const Vec3 n = sph[t[(c + 1) % 3]].cross(sph[t[(c + 2) % 3]]);
      normals.push_back(n.norm() > 0.0 ? Vec3(n.normalized()) : Vec3::Zero());
    }
    const auto [p, depth] = deepest_point(normals);
    if (!(depth > 0.0)) return false;
    const Vec3 old = sph[x];
    sph[x] = p;
    for (Index f : ref.vertex_faces(x)) {
      const Face& t = ref.faces()[f];
      if (!is_positive_spherical_triangle(sph[t[0]], sph[t[1]], sph[t[2]])) {
        sph[x] = old;
        return false;
      }
    }
    return true;
  };
  auto star_ok = [&](Index x) {
    for (Index f : ref.vertex_faces(x)) {
      const Face& t = ref.faces()[f];
      if (!is_positive_spherical_triangle(sph[t[0]], sph[t[1]], sph[t[2]])) return false;
    }
    return true;
  };
  std::vector<Index> labels(vertices.begin(), vertices.end());
  homotopy(coarse, sph, feature_pm, labels, goal, options, name, result, progress);
  std::vector<std::uint8_t> fixed(nv, 0);
  for (Index v : feature_pm) fixed[v] = 1;
  SphereOptimizeOptions relax;
  relax.stretch = options.stretch;
  relax.threads = options.threads;
  auto relax_level = [&](int newton, double tolerance, double visits, double threshold) {
    const Mesh level = ref.mesh();
    std::vector<Vec3> ls(sph.begin(), sph.begin() + level.n_vertices());
    relax.fixed_vertices.assign(fixed.begin(), fixed.begin() + level.n_vertices());
    relax.newton_iterations = newton;
    relax.newton_tolerance = tolerance;
    relax.max_visits_per_vertex = visits;
    relax.convergence_threshold = threshold;
    result.vertex_visits += optimize_sphere_map(level, ls, relax).vertex_visits;
    std::copy(ls.begin(), ls.end(), sph.begin());
    ++result.levels;
  };
  relax_level(options.level_newton_iterations, options.level_tolerance,
              options.level_visits_per_vertex, options.step_threshold);
  result.seconds_coarse = coarse_clock.seconds();
  {
    const Mesh level = ref.mesh();
    std::vector<Vec3> ls(sph.begin(), sph.begin() + level.n_vertices());
  }

  // 3. Pinned refinement.
  sph.resize(nv, Vec3::Zero());
  double next_level = static_cast<double>(coarse_n) * options.growth;
  // Where the kernel is too thin for its centre to be found (or a crooked ring leaves none),
  // the new vertex goes next to vs instead: at vt = vs + ε d, the faces it took over from vs
  // keep their orientation for small ε, and the two new faces are positive for a direction d
  // with vl on its left and vr on its right, which always exists. The next relaxation moves it.
  auto split_near = [&](Index vt) {
    const Vsplit& split = pm.vsplits[vt - pm.n_base_vertices()];
    const Vec3 c = sph[split.vs];
    auto tangent = [&](const Vec3& q) {
      const Vec3 t = q - q.dot(c) * c;
      return t.norm() > 0.0 ? Vec3(t.normalized()) : Vec3::Zero();
    };
    const Vec3 e1 = tangent(sph[split.vl]);
    if (e1.squaredNorm() == 0.0) return false;
    const Vec3 e2 = c.cross(e1);
    const Vec3 tr = tangent(sph[split.vr]);
    const double phi_r = std::atan2(tr.dot(e2), tr.dot(e1));  // φ_l = 0
    double reach = kPi;
    for (Index w : ref.ring(vt))
      if (w != split.vs) reach = std::min(reach, angle_between(c, sph[w]));
    std::vector<double> angles = {0.5 * phi_r, 0.5 * phi_r + kPi, 0.5 * (phi_r - kPi),
                                  0.5 * (phi_r + kPi)};
    for (int j = 0; j < 64; ++j) angles.push_back(2.0 * kPi * j / 64.0);
    for (double eps = 0.3 * reach; eps > 1e-9 * reach; eps *= 0.1)
      for (double phi : angles) {
        const Vec3 d = std::cos(phi) * e1 + std::sin(phi) * e2;
        sph[vt] = (c + std::tan(eps) * d).normalized();
        if (star_ok(vt)) return true;
      }
    return false;
  };
  auto place = [&](Index vt) { return center(vt) || split_near(vt); };
  report_progress(progress, "constrain", 0.0);
  while (ref.refine()) {
    const Index vt = ref.n_vertices() - 1;
    if (!place(vt)) {
      // Vertices near the split were placed since the last relaxation and crowd the kernel:
      // relax now and place again.
      ref.coarsen();
      relax_level(options.level_newton_iterations, options.level_tolerance,
                  options.level_visits_per_vertex, options.step_threshold);
      ref.refine();
      if (!place(vt)) {
        const Index vs = pm.vsplits[vt - pm.n_base_vertices()].vs;
        std::size_t nearest = 0;
        for (std::size_t i = 1; i < k; ++i)
          if (angle_between(sph[feature_pm[i]], sph[vs]) <
              angle_between(sph[feature_pm[nearest]], sph[vs]))
            nearest = i;
        throw_unreachable(name, nearest, vertices[nearest],
                          "no room for vertex " + std::to_string(pm.vertex_to_input[vt]) +
                              " near it at " + std::to_string(vt) + " vertices");
      }
    }
    if (ref.n_vertices() >= next_level && ref.n_vertices() < nv) {
      const Stopwatch level_clock;
      relax_level(options.level_newton_iterations, options.level_tolerance,
                  options.level_visits_per_vertex, options.step_threshold);
      result.seconds_levels += level_clock.seconds();
      next_level *= options.growth;
      report_progress(progress, "constrain",
                      static_cast<double>(ref.n_vertices()) / static_cast<double>(nv));
    }
  }
  const Stopwatch final_clock;
  relax_level(options.final_newton_iterations, options.final_tolerance,
              options.final_visits_per_vertex, options.final_threshold);
  result.seconds_final = final_clock.seconds();
  report_progress(progress, "constrain", 1.0);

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
