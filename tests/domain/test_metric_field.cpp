// The metric a domain map induces on the sphere (domain/metric_field.h; beyond the paper, §7).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <functional>
#include <random>

#include "globe/core/error.h"
#include "globe/domain/metric_field.h"
#include "globe/mesh/shapes.h"

using namespace globe;

namespace {

double spherical_area(const Vec3& a, const Vec3& b, const Vec3& c) {
  return 2.0 * std::atan2(a.dot(b.cross(c)), 1.0 + a.dot(b) + b.dot(c) + c.dot(a));
}

// Σ over a fine icosphere's spherical triangles of f(centroid direction) · area: a quadrature of
// ∫_S f dA_S whose error comes from the cells crossing a discontinuity of a piecewise field.
double integrate_sphere(const std::function<double(const Vec3&)>& f, int levels = 6) {
  const Mesh ico = shapes::icosphere(levels);
  double sum = 0.0;
  for (const Face& t : ico.faces) {
    const Vec3 a = ico.positions[t[0]].normalized();
    const Vec3 b = ico.positions[t[1]].normalized();
    const Vec3 c = ico.positions[t[2]].normalized();
    sum += spherical_area(a, b, c) * f((a + b + c).normalized());
  }
  return sum;
}

std::vector<Vec3> random_directions(int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  std::vector<Vec3> out;
  while (static_cast<int>(out.size()) < count) {
    const Vec3 v(g(rng), g(rng), g(rng));
    if (v.norm() > 1e-3) out.push_back(v.normalized());
  }
  return out;
}

const DomainType kTypes[] = {DomainType::Tetrahedron, DomainType::Octahedron, DomainType::Cube,
                             DomainType::FlatOctahedron};

}  // namespace

// T is symmetric, positive semi-definite, and lives on the tangent plane: T s = 0, and both
// tangent eigenvalues are strictly positive (an embedding has no collapsed direction).
TEST(MetricField, TangentSymmetricPositiveSemidefinite) {
  for (DomainType type : kTypes)
    for (bool smooth : {false, true}) {
      const DomainMetricField field(DomainMap(type), {.smooth = smooth});
      for (const Vec3& s : random_directions(500, 7)) {
        const Mat3 T = field(s);
        EXPECT_LT((T * s).norm(), 1e-12 * (1.0 + T.norm())) << domain_name(type);
        EXPECT_LT((T - T.transpose()).norm(), 1e-12 * (1.0 + T.norm()));
        Eigen::SelfAdjointEigenSolver<Mat3> eig(T);
        EXPECT_GT(eig.eigenvalues()[0], -1e-12);
        EXPECT_GT(eig.eigenvalues()[1], 1e-3) << domain_name(type) << " at " << s.transpose();
        EXPECT_NEAR(tangent_determinant(T), eig.eigenvalues()[1] * eig.eigenvalues()[2],
                    1e-9 * eig.eigenvalues()[2] * eig.eigenvalues()[2]);
      }
    }
}

// The normalization: ∫_S 1/√det T dA_S = ∫_S dA_D = A_D = 4π. The piecewise-constant field is
// normalized per triangle with the exact spherical area, so the only error is the quadrature's
// (icosphere cells, ~0.005 rad wide, crossing a jump of the field across a tessellation edge;
// measured ≤ 3.5e-4 relative, octa). The smooth field blends neighbouring triangles, so 1/√det T
// is no longer the exact per-triangle area ratio: measured ≤ 2.4e-3 relative (tetra, whose map
// varies most), 5.5e-4 octa, 1.3e-4 cube.
TEST(MetricField, InverseRootDeterminantIntegratesToFourPi) {
  for (DomainType type : kTypes)
    for (bool smooth : {false, true}) {
      const DomainMetricField field(DomainMap(type), {.smooth = smooth});
      const double integral = integrate_sphere(
          [&](const Vec3& s) { return 1.0 / std::sqrt(tangent_determinant(field(s))); });
      EXPECT_NEAR(integral / kFourPi, 1.0, smooth ? 5e-3 : 1e-3)
          << domain_name(type) << (smooth ? " smooth" : " piecewise");
    }
  // A map that is far from area-preserving (the gnomonic octahedron, area ratio 1 : 5.2 between
  // face corners and centres) is normalized just as well.
  const DomainMetricField gnomonic(
      DomainMap(DomainType::Octahedron, {.kind = DomainMapKind::Gnomonic}), {.smooth = false});
  EXPECT_NEAR(integrate_sphere([&](const Vec3& s) {
                return 1.0 / std::sqrt(tangent_determinant(gnomonic(s)));
              }) / kFourPi,
              1.0, 5e-4);
}

// The construction against the analytic field of the gnomonic octahedron: x ↦ x/|x| has
// derivative (I − ŝŝᵀ)/|x| on the face plane (normal m), and the domain (area 4√3) is scaled by
// λ = √(π/√3) to area 4π, so T(s) = P_s (I − m mᵀ) P_s / (λ²|x|²) with x the domain point of s.
// At a face centre (|x| = 1/√3) that is (3√3/π) P_s: isotropic but not the identity — the
// identity is reached only where the map is locally an isometry. The piecewise-linear n = 64
// field matches to O(h) (measured worst 2.6 % at n = 64, 0.6 % at n = 256); the smooth field to
// O(h²) (0.2 %, 0.01 %).
TEST(MetricField, MatchesTheAnalyticGnomonicField) {
  const DomainMap map(DomainType::Octahedron, {.kind = DomainMapKind::Gnomonic});
  const double lambda = std::sqrt(kPi / std::sqrt(3.0));
  const std::vector<Vec3> dirs = random_directions(400, 11);
  for (bool smooth : {false, true}) {
    double worst[2] = {0.0, 0.0};
    for (int level = 0; level < 2; ++level) {
      const DomainMetricField field(map, {.n = level == 0 ? 64 : 256, .smooth = smooth});
      EXPECT_NEAR(field.domain_scale(), lambda, 1e-10);  // summed over 8·n² triangles
      for (const Vec3& s : dirs) {
        const Vec3 x = project_to_domain(DomainType::Octahedron, s);
        if (std::min({std::abs(x.x()), std::abs(x.y()), std::abs(x.z())}) < 0.03) continue;
        const Vec3 m =
            Vec3(x.x() >= 0 ? 1 : -1, x.y() >= 0 ? 1 : -1, x.z() >= 0 ? 1 : -1) / std::sqrt(3.0);
        const Mat3 P = Mat3::Identity() - s * s.transpose();
        const Mat3 expected =
            P * (Mat3::Identity() - m * m.transpose()) * P / (lambda * lambda * x.squaredNorm());
        worst[level] = std::max(worst[level], (field(s) - expected).norm() / expected.norm());
      }
      const Vec3 c = Vec3(1, 1, 1).normalized();
      const Mat3 Pc = Mat3::Identity() - c * c.transpose();
      EXPECT_LT((field(c) - (3.0 * std::sqrt(3.0) / kPi) * Pc).norm(), 0.01);
    }
    EXPECT_LT(worst[0], smooth ? 0.01 : 0.04);
    EXPECT_LT(worst[1], 0.35 * worst[0]);  // at least first-order convergence in h
  }
}

// Every symmetric map is conformal at a face centre (3-fold symmetry): T = μ P there.
TEST(MetricField, IsotropicAtFaceCentres) {
  for (DomainType type : {DomainType::Tetrahedron, DomainType::Octahedron})
    for (DomainMapKind kind :
         {DomainMapKind::Optimized, DomainMapKind::TwoSlerp, DomainMapKind::BussFillmore}) {
      const DomainMap map(type, {.kind = kind});
      const DomainMetricField field(map, {.smooth = false});
      const DomainPolyhedron poly = domain_polyhedron(type);
      for (Index f = 0; f < poly.n_faces(); ++f) {
        const Vec3 centre = (poly.vertices[poly.faces[f][0]] + poly.vertices[poly.faces[f][1]] +
                             poly.vertices[poly.faces[f][2]]) /
                            3.0;
        const Vec3 s = map.to_sphere(centre);
        const Mat3 T = field(s);
        const Mat3 P = Mat3::Identity() - s * s.transpose();
        const double mu = std::sqrt(tangent_determinant(T));
        EXPECT_LT((T - mu * P).norm(), 0.02 * mu)
            << domain_name(type) << " " << domain_map_kind_name(kind) << " face " << f;
      }
    }
}

// ½ tr T = ½‖K‖²_F is the D → S stretch density, so its mean over the sphere is the D → S L²²
// and its inverse the D → S efficiency of Table 2 (stretch_efficiency_d2s on the same
// tessellation; chord vs spherical triangle areas differ by < 1e-3 at n = 64).
TEST(MetricField, MeanTraceIsTheDomainMapStretch) {
  for (DomainType type : {DomainType::Tetrahedron, DomainType::Octahedron, DomainType::Cube}) {
    const DomainMap map(type);
    const DomainMetricField field(map, {.smooth = false});
    const DomainTessellation tess = tessellate_domain(type, field.n());
    const double eff = stretch_efficiency_d2s(tess, map_tessellation(tess, map));
    const double l2 =
        integrate_sphere([&](const Vec3& s) { return 0.5 * field(s).trace(); }) / kFourPi;
    EXPECT_NEAR(1.0 / l2, eff, 2e-3) << domain_name(type);
    EXPECT_LT(1.0 / l2, 1.0);
  }
}

// fill_normal adds μ s sᵀ (μ the tangent part's geometric-mean eigenvalue): the tangent part is
// untouched and T becomes positive definite.
TEST(MetricField, FillNormalKeepsTheTangentPart) {
  const DomainMap map(DomainType::Tetrahedron);
  const DomainMetricField plain(map), filled(map, {.fill_normal = true});
  for (const Vec3& s : random_directions(200, 5)) {
    const Mat3 T = plain(s), F = filled(s);
    const Mat3 P = Mat3::Identity() - s * s.transpose();
    EXPECT_LT((P * F * P - T).norm(), 1e-12 * T.norm());
    EXPECT_LT((F * s - std::sqrt(tangent_determinant(T)) * s).norm(), 1e-12 * T.norm());
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Mat3>(F).eigenvalues()[0], 1e-3);
  }
}

TEST(MetricField, UsableAsSphereMetricAndRejectsBadN) {
  const DomainMetricField field(DomainMap(DomainType::Cube));
  EXPECT_EQ(field.n(), DomainMap(DomainType::Cube).stored_n());
  const std::function<Mat3(const Vec3&)> metric = field;  // copies share the data
  const Vec3 s = Vec3(0.3, -0.2, 0.9).normalized();
  EXPECT_EQ(metric(s), field(s));
  EXPECT_LT((field(3.0 * s) - field(s)).norm(), 1e-12);
  EXPECT_THROW(DomainMetricField(DomainMap(DomainType::Octahedron), {.n = 5000}), Error);
}
