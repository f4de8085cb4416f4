// Feature points, pin files and the feature-constraining homotopy on the sphere.
#include "globe/morph/features.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "globe/core/error.h"
#include "globe/core/timer.h"
#include "globe/sphere/optimize.h"

namespace globe {

namespace {

std::string strip_comment(const std::string& line) {
  const auto hash = line.find('#');
  return hash == std::string::npos ? line : line.substr(0, hash);
}

bool blank(const std::string& s) {
  return std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isspace(c); });
}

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

Index count_flipped(const Mesh& mesh, const std::vector<Vec3>& s) {
  Index n = 0;
  for (const Face& f : mesh.faces)
    if (!is_positive_spherical_triangle(s[f[0]], s[f[1]], s[f[2]])) ++n;
  return n;
}

}  // namespace

std::vector<FeaturePoint> read_feature_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw_io_error(path.string() + ": cannot open the feature file");
  std::vector<FeaturePoint> out;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string text = strip_comment(line);
    if (blank(text)) continue;
    std::istringstream ss(text);
    std::string head;
    ss >> head;
    FeaturePoint p;
    auto bad = [&](const std::string& why) {
      throw_io_error(path.string() + ":" + std::to_string(number) + ": " + why +
                     " (expected \"v INDEX\", \"INDEX\" or \"f FACE b0 b1 b2\")");
    };
    auto parse_index = [&](const std::string& s) {
      try {
        size_t used = 0;
        const long long v = std::stoll(s, &used);
        if (used != s.size() || v < 0 || v > 2147483647) bad("bad index \"" + s + "\"");
        return static_cast<Index>(v);
      } catch (const std::logic_error&) {
        bad("bad index \"" + s + "\"");
      }
      return Index{-1};
    };
    if (head == "f") {
      std::string f;
      if (!(ss >> f)) bad("missing face index");
      p.face = parse_index(f);
      for (double& b : p.bary)
        if (!(ss >> b) || !std::isfinite(b)) bad("missing or bad barycentric coordinate");
    } else if (head == "v") {
      std::string v;
      if (!(ss >> v)) bad("missing vertex index");
      p.vertex = parse_index(v);
    } else {
      p.vertex = parse_index(head);
    }
    std::string extra;
    if (ss >> extra) bad("unexpected \"" + extra + "\"");
    out.push_back(p);
  }
  if (out.empty()) throw_io_error(path.string() + ": no feature points in the file");
  return out;
}

void read_pin_file(const std::filesystem::path& path, std::vector<Index>& vertices,
                   std::vector<Vec3>& targets) {
  std::ifstream in(path);
  if (!in) throw_io_error(path.string() + ": cannot open the pin file");
  vertices.clear();
  targets.clear();
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string text = strip_comment(line);
    if (blank(text)) continue;
    std::istringstream ss(text);
    long long v = -1;
    Vec3 t;
    std::string extra;
    if (!(ss >> v >> t.x() >> t.y() >> t.z()) || (ss >> extra) || v < 0 || v > 2147483647 ||
        !t.allFinite() || t.norm() < 1e-12)
      throw_io_error(path.string() + ":" + std::to_string(number) +
                     ": expected \"VERTEX x y z\" (a vertex index and a non-zero target point)");
    vertices.push_back(static_cast<Index>(v));
    targets.push_back(t.normalized());
  }
  if (vertices.empty()) throw_io_error(path.string() + ": no pinned vertices in the file");
}

std::vector<Index> make_feature_vertices(Mesh& mesh, std::span<const FeaturePoint> features) {
  const Index nf = mesh.n_faces();
  std::vector<Index> out;
  std::set<Index> split_faces;
  for (size_t i = 0; i < features.size(); ++i) {
    const FeaturePoint& p = features[i];
    const std::string what = mesh.name + ": feature " + std::to_string(i);
    if (p.vertex >= 0) {
      if (p.vertex >= mesh.n_vertices())
        throw_invalid_input(what + ": vertex " + std::to_string(p.vertex) +
                            " is out of range (the mesh has " + std::to_string(mesh.n_vertices()) +
                            " vertices)");
      out.push_back(p.vertex);
      continue;
    }
    if (p.face < 0 || p.face >= nf)
      throw_invalid_input(what + ": face " + std::to_string(p.face) +
                          " is out of range (the mesh has " + std::to_string(nf) + " faces)");
    const double sum = p.bary[0] + p.bary[1] + p.bary[2];
    if (std::abs(sum - 1.0) > 1e-6 || *std::min_element(p.bary.begin(), p.bary.end()) < 0.0)
      throw_invalid_input(what + ": barycentrics must be ≥ 0 and sum to 1");
    if (*std::min_element(p.bary.begin(), p.bary.end()) < 1e-6)
      throw_invalid_input(what + ": the point is on an edge of face " + std::to_string(p.face) +
                          "; give the nearest vertex or a point inside the face");
    if (!split_faces.insert(p.face).second)
      throw_invalid_input(what + ": a second feature in face " + std::to_string(p.face) +
                          "; give one of them as a vertex");
    const Face f = mesh.faces[p.face];
    const Index v = mesh.n_vertices();
    auto blend3 = [&](const auto& a) {
      return (p.bary[0] * a[f[0]] + p.bary[1] * a[f[1]] + p.bary[2] * a[f[2]]).eval();
    };
    mesh.positions.push_back(blend3(mesh.positions));
    if (mesh.has_normals()) mesh.normals.push_back(blend3(mesh.normals).normalized());
    if (mesh.has_colors()) {
      const Vec3f c = static_cast<float>(p.bary[0]) * mesh.colors[f[0]] +
                      static_cast<float>(p.bary[1]) * mesh.colors[f[1]] +
                      static_cast<float>(p.bary[2]) * mesh.colors[f[2]];
      mesh.colors.push_back(c);
    }
    if (mesh.has_texcoords()) mesh.texcoords.push_back(blend3(mesh.texcoords));
    mesh.faces[p.face] = {f[0], f[1], v};
    mesh.faces.push_back({f[1], f[2], v});
    mesh.faces.push_back({f[2], f[0], v});
    if (!mesh.hole_faces.empty()) {
      const std::uint8_t h = mesh.hole_faces[p.face];
      mesh.hole_faces.push_back(h);
      mesh.hole_faces.push_back(h);
    }
    out.push_back(v);
  }
  std::map<Index, size_t> seen;
  for (size_t i = 0; i < out.size(); ++i) {
    const auto [it, fresh] = seen.emplace(out[i], i);
    if (!fresh)
      throw_invalid_input(mesh.name + ": features " + std::to_string(it->second) + " and " +
                          std::to_string(i) + " are both on vertex " + std::to_string(out[i]) +
                          "; each feature needs its own vertex");
  }
  return out;
}

ConstrainResult constrain_sphere_map(const Mesh& mesh, std::vector<Vec3>& s,
                                     std::span<const Index> vertices, std::span<const Vec3> targets,
                                     const ConstrainOptions& options, const Progress& progress) {
  Stopwatch clock;
  const Index nv = mesh.n_vertices();
  const size_t k = vertices.size();
  if (static_cast<Index>(s.size()) != nv)
    throw_invalid_input(mesh.name + ": " + std::to_string(s.size()) + " sphere points for " +
                        std::to_string(nv) + " vertices");
  if (targets.size() != k)
    throw_invalid_input(mesh.name + ": " + std::to_string(k) + " pinned vertices but " +
                        std::to_string(targets.size()) + " targets");
  if (!(options.warp_radius > 0.0 && options.warp_radius <= kPi / 2) ||
      !(options.max_step > 0.0 && options.max_step <= 0.5) ||
      !(options.min_step > 0.0 && options.min_step < 0.1))
    throw_invalid_input(
        "constrain: warp_radius must be in (0, π/2], max_step in (0, 0.5], "
        "min_step in (0, 0.1)");
  std::vector<std::uint8_t> fixed(nv, 0);
  std::vector<Vec3> goal(k), start(k);
  for (size_t i = 0; i < k; ++i) {
    const Index v = vertices[i];
    if (v < 0 || v >= nv)
      throw_invalid_input(mesh.name + ": feature " + std::to_string(i) + ": vertex " +
                          std::to_string(v) + " is out of range (the mesh has " +
                          std::to_string(nv) + " vertices)");
    if (fixed[v])
      throw_invalid_input(mesh.name + ": feature " + std::to_string(i) + ": vertex " +
                          std::to_string(v) +
                          " is pinned twice; each feature needs its own vertex");
    fixed[v] = 1;
    if (!targets[i].allFinite() || targets[i].norm() < 1e-12)
      throw_invalid_input(mesh.name + ": feature " + std::to_string(i) + ": bad target point");
    goal[i] = targets[i].normalized();
    start[i] = s[v];
  }
  for (size_t i = 0; i < k; ++i)
    for (size_t j = i + 1; j < k; ++j)
      if (angle_between(goal[i], goal[j]) < 1e-6)
        throw_invalid_input(mesh.name + ": features " + std::to_string(i) + " and " +
                            std::to_string(j) + " have the same target; targets must differ");
  const Index flipped0 = count_flipped(mesh, s);
  if (flipped0 > 0)
    throw_invalid_input(mesh.name + ": the sphere map is not an embedding (" +
                        std::to_string(flipped0) + " flipped triangles) before constraining");

  ConstrainResult result;
  result.stretch_efficiency_before = measure_stretch(mesh, s, options.stretch).stretch_efficiency;
  for (size_t i = 0; i < k; ++i)
    result.max_distance = std::max(result.max_distance, angle_between(start[i], goal[i]));
  // Antipodal targets have no unique great circle; go a quarter of the way around first.
  for (size_t i = 0; i < k; ++i)
    if (angle_between(start[i], goal[i]) > kPi - 1e-3)
      throw_invalid_input(mesh.name + ": feature " + std::to_string(i) +
                          ": the target is antipodal to the feature's image; align the maps first");

  SphereOptimizeOptions relax;
  relax.stretch = options.stretch;
  relax.fixed_vertices = fixed;
  std::vector<std::vector<Index>> rings(k);
  {
    std::map<Index, size_t> feature_of;
    for (size_t i = 0; i < k; ++i) feature_of[vertices[i]] = i;
    for (const Face& f : mesh.faces)
      for (int c = 0; c < 3; ++c)
        if (const auto it = feature_of.find(f[c]); it != feature_of.end()) {
          rings[it->second].push_back(f[(c + 1) % 3]);
          rings[it->second].push_back(f[(c + 2) % 3]);
        }
  }
  double t = 0.0, dt = 0.25, rescued_at = -1.0;
  std::vector<Vec3> trial(nv);
  report_progress(progress, "constrain", 0.0);
  while (t < 1.0 && k > 0) {
    const double t_next = std::min(1.0, t + dt);
    // Bump radii: out to the nearest other feature (where the bump vanishes, so each feature
    // moves exactly as told), but at least a few of its rings wide so that its neighbours
    // follow it; overlapping bumps are made to interpolate by solving K c = ω.
    std::vector<double> radius(k, options.warp_radius);
    std::vector<Vec3> cur(k), next(k), omega(k);
    for (size_t i = 0; i < k; ++i) cur[i] = s[vertices[i]];
    for (size_t i = 0; i < k; ++i) {
      double nearest = kPi;
      for (size_t j = 0; j < k; ++j)
        if (i != j) nearest = std::min(nearest, angle_between(cur[i], cur[j]));
      double ring = 0.0;
      for (Index u : rings[i]) ring = std::max(ring, angle_between(cur[i], s[u]));
      radius[i] = std::min(options.warp_radius, std::max(nearest, 3.0 * ring));
    }
    bool too_long = false;
    for (size_t i = 0; i < k; ++i) {
      next[i] = slerp(start[i], goal[i], t_next);
      const double angle = angle_between(cur[i], next[i]);
      if (angle > options.max_step * radius[i]) too_long = true;
      const Vec3 axis = cur[i].cross(next[i]);
      omega[i] = axis.norm() > 0.0 ? Vec3(axis.normalized() * angle) : Vec3::Zero();
    }
    Eigen::MatrixXd K(k, k);
    Eigen::MatrixXd W(k, 3);
    for (size_t i = 0; i < k; ++i) {
      W.row(i) = omega[i].transpose();
      for (size_t j = 0; j < k; ++j) K(i, j) = bump(angle_between(cur[i], cur[j]) / radius[j]);
    }
    const Eigen::MatrixXd C = K.partialPivLu().solve(W);
    for (size_t i = 0; i < k; ++i) omega[i] = C.row(i).transpose();
    if (!C.allFinite()) too_long = true;
    size_t worst = 0;
    bool ok = !too_long;
    if (ok) {
      for (Index v = 0; v < nv; ++v) {
        Vec3 w = Vec3::Zero();
        bool moved = false;
        for (size_t i = 0; i < k; ++i) {
          const double b = bump(angle_between(s[v], cur[i]) / radius[i]);
          if (b > 0.0) w += b * omega[i], moved = true;
        }
        trial[v] = moved ? rotate(s[v], w).normalized() : s[v];
        // Only what the warp touched is relaxed after the step (the rest did not change).
        relax.fixed_vertices[v] = moved && !fixed[v] ? 0 : 1;
      }
      for (size_t i = 0; i < k; ++i) trial[vertices[i]] = next[i];
      for (const Face& f : mesh.faces)
        if (!is_positive_spherical_triangle(trial[f[0]], trial[f[1]], trial[f[2]])) {
          ok = false;
          // Blame the feature nearest to the folding triangle.
          double best = 1e300;
          for (size_t i = 0; i < k; ++i) {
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
        // map (features pinned) more thoroughly once at this t, then retry with a longer step.
        rescued_at = t;
        relax.fixed_vertices = fixed;
        relax.convergence_threshold = options.final_threshold;
        relax.max_visits_per_vertex = 2.0;
        result.vertex_visits += optimize_sphere_map(mesh, s, relax).vertex_visits;
        dt = 0.05;
        continue;
      }
      if (dt < options.min_step) {
        const double left = angle_between(s[vertices[worst]], goal[worst]);
        throw_invalid_input(mesh.name + ": feature " + std::to_string(worst) + " (vertex " +
                            std::to_string(vertices[worst]) +
                            ") cannot reach its target without folding the map (stuck " +
                            std::to_string(left) +
                            " rad away); check that the features correspond and are in the "
                            "same order in every file");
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
    report_progress(progress, "constrain", 0.9 * t);
  }
  for (size_t i = 0; i < k; ++i) s[vertices[i]] = goal[i];
  relax.fixed_vertices = fixed;
  relax.newton_iterations = options.final_newton_iterations;
  relax.convergence_threshold = options.final_threshold;
  relax.max_visits_per_vertex = options.final_visits_per_vertex;
  result.vertex_visits += optimize_sphere_map(mesh, s, relax).vertex_visits;
  report_progress(progress, "constrain", 1.0);
  for (size_t i = 0; i < k; ++i)
    result.max_error = std::max(result.max_error, (s[vertices[i]] - goal[i]).norm());
  const StretchResult st = measure_stretch(mesh, s, options.stretch);
  result.flipped_triangles = st.flipped_triangles;
  result.stretch_efficiency = st.stretch_efficiency;
  result.seconds = clock.seconds();
  return result;
}

}  // namespace globe
