// Rigid alignment of spherical maps: global rotation search + Levenberg–Marquardt refinement.
#include "globe/morph/align.h"

#include <tbb/parallel_for.h>

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "globe/core/error.h"
#include "globe/core/timer.h"

namespace globe {

SurfaceNormalization surface_normalization(const Mesh& mesh) {
  double area = 0.0;
  Vec3 c = Vec3::Zero();
  for (const Face& f : mesh.faces) {
    const Vec3 &p = mesh.positions[f[0]], &q = mesh.positions[f[1]], &r = mesh.positions[f[2]];
    const double a = 0.5 * (q - p).cross(r - p).norm();
    area += a;
    c += a * (p + q + r) / 3.0;
  }
  if (!(area > 0.0)) throw_invalid_input(mesh.name + ": the surface has no area; cannot align");
  c /= area;
  double m2 = 0.0;
  for (const Face& f : mesh.faces) {
    const Vec3 &p = mesh.positions[f[0]], &q = mesh.positions[f[1]], &r = mesh.positions[f[2]];
    const double a = 0.5 * (q - p).cross(r - p).norm();
    m2 += a * ((p + q + r) / 3.0 - c).squaredNorm();
  }
  SurfaceNormalization n;
  n.centroid = c;
  n.scale = std::sqrt(m2 / area);
  if (!(n.scale > 0.0)) n.scale = 1.0;
  return n;
}

SphereMapSurface::SphereMapSurface(const Mesh& mesh, std::span<const Vec3> sphere_points) {
  if (static_cast<Index>(sphere_points.size()) != mesh.n_vertices())
    throw_invalid_input(mesh.name + ": " + std::to_string(sphere_points.size()) +
                        " sphere points for " + std::to_string(mesh.n_vertices()) + " vertices");
  const SurfaceNormalization norm = surface_normalization(mesh);
  const Vec3 c = norm.centroid;
  centroid_ = c;
  scale_ = norm.scale;
  positions_.reserve(mesh.positions.size());
  for (const Vec3& p : mesh.positions) positions_.push_back((p - c) / scale_);
  sphere_.assign(sphere_points.begin(), sphere_points.end());
  faces_ = mesh.faces;
  locator_ = std::make_unique<SphereLocator>(sphere_, faces_);
}

Vec3 SphereMapSurface::at(const Vec3& s) const {
  const SphereLocation loc = locator_->locate(s);
  const Face& f = faces_[loc.face];
  return loc.bary[0] * positions_[f[0]] + loc.bary[1] * positions_[f[1]] +
         loc.bary[2] * positions_[f[2]];
}

std::vector<Eigen::Quaterniond> uniform_rotations(int count) {
  if (count < 1) throw_invalid_input("uniform_rotations: count must be ≥ 1");
  // Super-Fibonacci spiral (Alexa 2022): two irrational turn rates φ = √2 and ψ, the real root
  // of ψ⁴ = ψ + 4, interleave the points on two orthogonal circles of S³.
  double psi = 1.5;
  for (int it = 0; it < 60; ++it)
    psi -= (psi * psi * psi * psi - psi - 4.0) / (4.0 * psi * psi * psi - 1.0);
  const double phi = std::sqrt(2.0);
  std::vector<Eigen::Quaterniond> out;
  out.reserve(count);
  for (int i = 0; i < count; ++i) {
    const double s = i + 0.5;
    const double r = std::sqrt(s / count), R = std::sqrt(1.0 - s / count);
    const double alpha = 2.0 * kPi * i / phi, beta = 2.0 * kPi * i / psi;
    Eigen::Quaterniond q(r * std::cos(alpha), r * std::sin(alpha), R * std::sin(beta),
                         R * std::cos(beta));
    q.normalize();
    if (q.w() < 0.0) q.coeffs() = -q.coeffs();
    out.push_back(q);
  }
  return out;
}

std::vector<Vec3> fibonacci_sphere(int count) {
  if (count < 1) throw_invalid_input("fibonacci_sphere: count must be ≥ 1");
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  std::vector<Vec3> out(count);
  for (int i = 0; i < count; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / count;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    out[i] = Vec3(r * std::cos(golden * i), r * std::sin(golden * i), z);
  }
  return out;
}

namespace {

// The proper rotation Q minimizing Σ |a_i − Q b_i|² (Kabsch): from the SVD of Σ a_i b_iᵀ, with
// the smallest singular direction flipped when the best orthogonal map would be a reflection.
Mat3 kabsch(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  Mat3 H = Mat3::Zero();
  for (size_t i = 0; i < a.size(); ++i) H += a[i] * b[i].transpose();
  const Eigen::JacobiSVD<Mat3> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 D = Mat3::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) D(2, 2) = -1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

// Per-sample residual vectors a(s_i) − Q b(R s_i), laid out 3 per sample; Q is the best surface
// rotation for this R (variable projection: the refinement then searches over R alone) or I.
void residuals(const std::vector<Vec3>& a_values, const SphereMapSurface& b, const Mat3& R,
               std::span<const Vec3> samples, bool rotate, Eigen::VectorXd& out,
               Mat3* Q_out = nullptr) {
  std::vector<Vec3> b_values(samples.size());
  tbb::parallel_for(size_t{0}, samples.size(),
                    [&](size_t i) { b_values[i] = b.at(R * samples[i]); });
  const Mat3 Q = rotate ? kabsch(a_values, b_values) : Mat3::Identity();
  out.resize(3 * static_cast<Eigen::Index>(samples.size()));
  for (size_t i = 0; i < samples.size(); ++i) out.segment<3>(3 * i) = a_values[i] - Q * b_values[i];
  if (Q_out) *Q_out = Q;
}

Mat3 exp_so3(const Vec3& w) {
  const double angle = w.norm();
  if (angle == 0.0) return Mat3::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

Eigen::Quaterniond canonical(const Mat3& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  return q;
}

void check(const AlignOptions& o) {
  if (o.samples < 16 || o.search_samples < 16 || o.search_rotations < 1 || o.candidates < 1 ||
      o.max_iterations < 0)
    throw_invalid_input(
        "align: samples and search_samples must be ≥ 16, search_rotations and candidates ≥ 1, "
        "max_iterations ≥ 0");
}

}  // namespace

double alignment_residual(const SphereMapSurface& a, const SphereMapSurface& b, const Mat3& R,
                          std::span<const Vec3> samples, const Mat3& Q) {
  std::vector<double> d(samples.size());
  tbb::parallel_for(size_t{0}, samples.size(), [&](size_t i) {
    d[i] = (a.at(samples[i]) - Q * b.at(R * samples[i])).squaredNorm();
  });
  return samples.empty() ? 0.0 : std::accumulate(d.begin(), d.end(), 0.0) / samples.size();
}

Mat3 best_surface_rotation(const SphereMapSurface& a, const SphereMapSurface& b, const Mat3& R,
                           std::span<const Vec3> samples) {
  std::vector<Vec3> av(samples.size()), bv(samples.size());
  tbb::parallel_for(size_t{0}, samples.size(), [&](size_t i) {
    av[i] = a.at(samples[i]);
    bv[i] = b.at(R * samples[i]);
  });
  return kabsch(av, bv);
}

AlignResult refine_alignment(const SphereMapSurface& a, const SphereMapSurface& b,
                             const Eigen::Quaterniond& start, const AlignOptions& options) {
  check(options);
  Stopwatch clock;
  const std::vector<Vec3> samples = fibonacci_sphere(options.samples);
  std::vector<Vec3> a_values(samples.size());
  tbb::parallel_for(size_t{0}, samples.size(), [&](size_t i) { a_values[i] = a.at(samples[i]); });
  const double n = static_cast<double>(samples.size());

  AlignResult result;
  Mat3 R = start.normalized().toRotationMatrix();
  const bool rot = options.rotate_surfaces;
  Eigen::VectorXd r, rp, rm;
  residuals(a_values, b, Mat3::Identity(), samples, rot, r);
  result.residual_identity = r.squaredNorm() / n;
  Mat3 Q = Mat3::Identity();
  residuals(a_values, b, R, samples, rot, r, &Q);
  double cost = r.squaredNorm();
  result.evaluations = 2;
  double lambda = 1e-3, h = 1e-3;
  Eigen::Matrix<double, Eigen::Dynamic, 3> J(r.size(), 3);
  for (int it = 0; it < options.max_iterations && cost > 0.0; ++it) {
    // Central differences: B is piecewise linear over its triangles, so the step h shrinks with
    // the updates to measure the local slope near the optimum.
    for (int k = 0; k < 3; ++k) {
      Vec3 e = Vec3::Zero();
      e[k] = h;
      residuals(a_values, b, exp_so3(e) * R, samples, rot, rp);
      residuals(a_values, b, exp_so3(-e) * R, samples, rot, rm);
      J.col(k) = (rp - rm) / (2.0 * h);
    }
    result.evaluations += 6;
    const Mat3 JtJ = J.transpose() * J;
    const Vec3 g = J.transpose() * r;
    bool accepted = false, converged = false;
    Vec3 step = Vec3::Zero();
    while (lambda < 1e12) {
      Mat3 A = JtJ;
      for (int k = 0; k < 3; ++k) A(k, k) += lambda * std::max(JtJ(k, k), 1e-12);
      step = -A.ldlt().solve(g);
      const Mat3 trial = exp_so3(step) * R;
      Mat3 trial_Q;
      residuals(a_values, b, trial, samples, rot, rp, &trial_Q);
      ++result.evaluations;
      const double trial_cost = rp.squaredNorm();
      if (trial_cost < cost) {
        // Converged: the step no longer lowers the residual measurably.
        if (cost - trial_cost < 1e-12 * cost) converged = true;
        R = trial;
        Q = trial_Q;
        cost = trial_cost;
        r = rp;
        lambda = std::max(lambda / 3.0, 1e-9);
        accepted = true;
        break;
      }
      lambda *= 4.0;
    }
    if (!accepted) break;
    ++result.iterations;
    h = std::clamp(step.norm(), 1e-8, 1e-3);
    if (converged || step.norm() < 1e-11 || cost < 1e-30 * n) break;
  }
  result.rotation = canonical(R);
  result.surface_rotation = canonical(Q);
  result.residual = cost / n;
  result.residual_search = result.residual;
  result.seconds = clock.seconds();
  return result;
}

AlignResult align_sphere_maps(const SphereMapSurface& a, const SphereMapSurface& b,
                              const AlignOptions& options, const Progress& progress) {
  check(options);
  Stopwatch clock;
  report_progress(progress, "align", 0.0);
  const std::vector<Eigen::Quaterniond> rotations = uniform_rotations(options.search_rotations);
  const std::vector<Vec3> samples = fibonacci_sphere(options.search_samples);
  std::vector<Vec3> a_values(samples.size());
  for (size_t i = 0; i < samples.size(); ++i) a_values[i] = a.at(samples[i]);
  std::vector<double> energy(rotations.size());
  const size_t chunk = std::max<size_t>(1, rotations.size() / 16);
  for (size_t begin = 0; begin < rotations.size(); begin += chunk) {
    const size_t end = std::min(rotations.size(), begin + chunk);
    tbb::parallel_for(begin, end, [&](size_t r) {
      const Mat3 R = rotations[r].toRotationMatrix();
      std::vector<Vec3> b_values(samples.size());
      for (size_t i = 0; i < samples.size(); ++i) b_values[i] = b.at(R * samples[i]);
      const Mat3 Q = options.rotate_surfaces ? kabsch(a_values, b_values) : Mat3::Identity();
      double e = 0.0;
      for (size_t i = 0; i < samples.size(); ++i)
        e += (a_values[i] - Q * b_values[i]).squaredNorm();
      energy[r] = e / samples.size();
    });
    report_progress(progress, "align", 0.7 * end / rotations.size());
  }
  // The best few rotations at least ~0.35 rad apart: the landscape of similar shapes has
  // several basins (a horse and a camel facing either way) that the coarse grid ranks roughly.
  std::vector<size_t> order(rotations.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t i, size_t j) { return energy[i] < energy[j]; });
  std::vector<size_t> picked;
  for (size_t i : order) {
    if (static_cast<int>(picked.size()) >= options.candidates) break;
    bool distinct = true;
    for (size_t j : picked)
      if (rotations[i].angularDistance(rotations[j]) < 0.35) distinct = false;
    if (distinct) picked.push_back(i);
  }
  AlignResult best;
  bool have = false;
  int evaluations = static_cast<int>(rotations.size());
  int iterations = 0;
  // The maps as they are also start a refinement, so the result is never worse than E(I)
  // (nearly symmetric shapes have basins the coarse search ranks below the identity's).
  std::vector<Eigen::Quaterniond> starts;
  for (size_t i : picked) starts.push_back(rotations[i]);
  starts.push_back(Eigen::Quaterniond::Identity());
  for (size_t c = 0; c < starts.size(); ++c) {
    AlignResult r = refine_alignment(a, b, starts[c], options);
    evaluations += r.evaluations;
    iterations += r.iterations;
    if (!have || r.residual < best.residual) {
      best = r;
      have = true;
    }
    report_progress(progress, "align", 0.7 + 0.3 * (c + 1) / starts.size());
  }
  best.residual_search = energy[order.front()];
  best.evaluations = evaluations;
  best.iterations = iterations;
  best.seconds = clock.seconds();
  return best;
}

std::vector<Vec3> rotate_sphere_points(std::span<const Vec3> sphere_points,
                                       const Eigen::Quaterniond& rotation) {
  const Mat3 Rt = rotation.normalized().toRotationMatrix().transpose();
  std::vector<Vec3> out;
  out.reserve(sphere_points.size());
  for (const Vec3& s : sphere_points) out.push_back((Rt * s).normalized());
  return out;
}

}  // namespace globe
