#include "sphere/detail/global_newton.h"
#include "sphere/detail/tangent_basis.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <limits>

namespace globe::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

template <class F>
void parallel_faces(Index n, int threads, const F& body) {
  if (threads <= 1 || n < 2048) {
    for (Index f = 0; f < n; ++f) body(f);
    return;
  }
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<Index>(0, n, 512),
        [&](const tbb::blocked_range<Index>& r) {
          for (Index f = r.begin(); f < r.end(); ++f) body(f);
        },
        tbb::simple_partitioner());
  });
}

}  // namespace

GlobalNewtonStats global_newton(const GlobalNewtonProblem& pr, const StretchOptions& stretch,
                                int max_iterations, double relative_tolerance, int threads) {
  GlobalNewtonStats st;
  const std::vector<Face>& faces = *pr.faces;
  const Index nf = pr.n_faces, nv = pr.n_vertices;
  std::vector<int> var(nv, -1);
  int n_free = 0;
  for (Index v = 0; v < nv; ++v)
    if (!(pr.fixed && pr.fixed[v])) var[v] = n_free++;
  if (n_free == 0) return st;

  std::vector<double> fe(nf);
  auto face_energy = [&](Index f, const Vec3* s) {
    const Face& t = faces[f];
    return pr.face_weight[f] * face_stretch(pr.positions[t[0]], pr.positions[t[1]],
                                            pr.positions[t[2]], s[t[0]], s[t[1]], s[t[2]], stretch)
                                   .energy;
  };
  auto total = [&](const Vec3* s) {
    parallel_faces(nf, threads, [&](Index f) { fe[f] = face_energy(f, s); });
    double e = 0.0;
    for (double x : fe) e += x;
    return std::isfinite(e) ? e : kInf;
  };

  std::vector<Vec3> U(nv), W(nv), cand(nv);
  std::vector<Vec6> grad(nf);
  std::vector<Mat6> hess(nf);
  Eigen::VectorXd G(2 * n_free), D(2 * n_free);
  std::vector<Eigen::Triplet<double>> trip;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
  bool analyzed = false;
  double ecur = total(pr.sphere);
  st.energy_before = st.energy_after = ecur;
  if (!std::isfinite(ecur)) return st;

  for (int it = 0; it < max_iterations; ++it) {
    for (Index v = 0; v < nv; ++v) tangent_basis(pr.sphere[v], U[v], W[v]);
    parallel_faces(nf, threads, [&](Index f) {
      const Face& t = faces[f];
      const Vec3 s[3] = {pr.sphere[t[0]], pr.sphere[t[1]], pr.sphere[t[2]]};
      const Vec3 u[3] = {U[t[0]], U[t[1]], U[t[2]]};
      const Vec3 w[3] = {W[t[0]], W[t[1]], W[t[2]]};
      const double c2 = std::min(
          {(s[1] - s[0]).squaredNorm(), (s[2] - s[1]).squaredNorm(), (s[0] - s[2]).squaredNorm()});
      const double h = 1e-4 * std::sqrt(c2);
      auto eval = [&](const Vec6& x) {
        Vec3 q[3];
        for (int i = 0; i < 3; ++i)
          q[i] = (s[i] + x[2 * i] * u[i] + x[2 * i + 1] * w[i]).normalized();
        return pr.face_weight[f] * face_stretch(pr.positions[t[0]], pr.positions[t[1]],
                                                pr.positions[t[2]], q[0], q[1], q[2], stretch)
                                       .energy;
      };
      const double f0 = eval(Vec6::Zero());
      double fp[6], fm[6];
      Vec6 g;
      Mat6 H;
      bool ok = std::isfinite(f0);
      for (int k = 0; k < 6 && ok; ++k) {
        Vec6 x = Vec6::Zero();
        x[k] = h;
        fp[k] = eval(x);
        x[k] = -h;
        fm[k] = eval(x);
        ok = std::isfinite(fp[k]) && std::isfinite(fm[k]);
        g[k] = (fp[k] - fm[k]) / (2 * h);
        H(k, k) = (fp[k] - 2 * f0 + fm[k]) / (h * h);
      }
      for (int k = 0; k < 6 && ok; ++k)
        for (int l = k + 1; l < 6; ++l) {
          Vec6 x = Vec6::Zero();
          x[k] = h;
          x[l] = h;
          const double fpp = eval(x);
          ok = ok && std::isfinite(fpp);
          H(k, l) = H(l, k) = (fpp - fp[k] - fp[l] + f0) / (h * h);
        }
      if (!ok) {
        grad[f].setZero();
        hess[f].setZero();
        return;
      }
      Eigen::SelfAdjointEigenSolver<Mat6> es(H);
      Vec6 lam = es.eigenvalues();
      const double lmax = std::max(lam.cwiseAbs().maxCoeff(), 1e-300);
      for (int k = 0; k < 6; ++k) lam[k] = std::max(lam[k], 1e-8 * lmax);
      hess[f] = es.eigenvectors() * lam.asDiagonal() * es.eigenvectors().transpose();
      grad[f] = g;
    });
    G.setZero();
    trip.clear();
    Eigen::VectorXd diag = Eigen::VectorXd::Zero(2 * n_free);
    for (Index f = 0; f < nf; ++f) {
      const Face& t = faces[f];
      for (int a = 0; a < 3; ++a) {
        const int va = var[t[a]];
        if (va < 0) continue;
        G[2 * va] += grad[f][2 * a];
        G[2 * va + 1] += grad[f][2 * a + 1];
        for (int b = 0; b < 3; ++b) {
          const int vb = var[t[b]];
          if (vb < 0) continue;
          for (int i = 0; i < 2; ++i)
            for (int j = 0; j < 2; ++j)
              trip.emplace_back(2 * va + i, 2 * vb + j, hess[f](2 * a + i, 2 * b + j));
        }
      }
    }
    for (const auto& tr : trip)
      if (tr.row() == tr.col()) diag[tr.row()] += tr.value();
    const double dmax = std::max(diag.maxCoeff(), 1e-300);
    for (int i = 0; i < 2 * n_free; ++i) trip.emplace_back(i, i, 1e-9 * dmax + 1e-12 * diag[i]);
    Eigen::SparseMatrix<double> Hs(2 * n_free, 2 * n_free);
    Hs.setFromTriplets(trip.begin(), trip.end());
    if (!analyzed) {
      solver.analyzePattern(Hs);
      analyzed = true;
    }
    solver.factorize(Hs);
    if (solver.info() != Eigen::Success) break;
    D = -solver.solve(G);
    if (!D.allFinite()) break;
    const double slope = G.dot(D);
    if (!(slope < 0.0)) break;
    bool accepted = false;
    double t = 1.0;
    for (int ls = 0; ls < 30; ++ls, t *= 0.5) {
      for (Index v = 0; v < nv; ++v) {
        const int k = var[v];
        cand[v] =
            k < 0 ? pr.sphere[v]
                  : Vec3((pr.sphere[v] + t * (D[2 * k] * U[v] + D[2 * k + 1] * W[v])).normalized());
      }
      bool feasible = true;
      for (Index f = 0; f < nf && feasible; ++f) {
        const Face& tf = faces[f];
        feasible = is_positive_spherical_triangle(cand[tf[0]], cand[tf[1]], cand[tf[2]]);
      }
      if (!feasible) continue;
      double area = 0.0;
      for (Index f = 0; f < nf; ++f) {
        const Face& tf = faces[f];
        area += spherical_triangle_area(cand[tf[0]], cand[tf[1]], cand[tf[2]]);
      }
      if (std::abs(area - kFourPi) > 1e-6 * kFourPi) continue;
      const double enew = total(cand.data());
      if (enew <= ecur + 1e-4 * t * slope) {
        const double rel = (ecur - enew) / ecur;
        std::copy(cand.begin(), cand.end(), pr.sphere);
        ecur = enew;
        accepted = true;
        ++st.iterations;
        if (rel < relative_tolerance) it = max_iterations;
        break;
      }
    }
    if (!accepted) break;
  }
  st.energy_after = ecur;
  return st;
}

}  // namespace globe::detail
