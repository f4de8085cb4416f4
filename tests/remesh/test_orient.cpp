#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "globe/core/error.h"
#include "globe/mesh/shapes.h"
#include "globe/remesh/orient.h"
#include "globe/remesh/remesh.h"

namespace globe {
namespace {

// An ellipsoid parametrized radially, its sphere turned by `q` away from the axis-aligned frame.
struct Turned {
  Mesh mesh;
  std::vector<Vec3> sphere;
};
Turned turned_ellipsoid(const Mat3& q) {
  Turned c;
  c.mesh = shapes::icosphere(4);
  for (const Vec3& p : c.mesh.positions) c.sphere.push_back(q * p.normalized());
  for (Vec3& p : c.mesh.positions) p = Vec3(1.0 * p.x(), 2.0 * p.y(), 4.0 * p.z());
  return c;
}

double coarse_efficiency(const Turned& c, const DomainMap& map, const Mat3& r) {
  std::vector<Vec3> s;
  for (const Vec3& p : c.sphere) s.push_back(r * p);
  const SphereLocator loc(s, c.mesh.faces);
  // max_evaluations = 1 measures the starting rotation only.
  return optimize_orientation(c.mesh, s, loc, map, {.max_evaluations = 1}).efficiency_before;
}

TEST(Orientation, RecoversTheAlignedFrameOfATurnedEllipsoid) {
  const Mat3 q = Eigen::AngleAxisd(0.6, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const Turned c = turned_ellipsoid(q);
  for (DomainType t : {DomainType::Octahedron, DomainType::Cube, DomainType::Tetrahedron}) {
    SCOPED_TRACE(domain_name(t));
    const DomainMap map(t, {.kind = DomainMapKind::Gnomonic});
    const SphereLocator loc(c.sphere, c.mesh.faces);
    const OrientResult r = optimize_orientation(c.mesh, c.sphere, loc, map);
    const double aligned = coarse_efficiency(c, map, q.transpose());
    EXPECT_GT(r.efficiency_after, r.efficiency_before + 5e-4);
    // At least as good as undoing the turn (the axis-aligned ellipsoid), up to the final step.
    EXPECT_GT(r.efficiency_after, aligned - 1e-3);
    EXPECT_NEAR((r.rotation * r.rotation.transpose() - Mat3::Identity()).norm(), 0.0, 1e-12);
    EXPECT_NEAR(r.rotation.determinant(), 1.0, 1e-12);
    EXPECT_LE(r.evaluations, OrientOptions{}.max_evaluations);
    // The reported efficiency is that of the returned rotation.
    EXPECT_NEAR(coarse_efficiency(c, map, r.rotation), r.efficiency_after, 1e-9);
  }
}

TEST(Orientation, RemeshUsesTheRotationAndGainsDmStretch) {
  const Mat3 q = Eigen::AngleAxisd(0.5, Vec3(-2, 1, 1).normalized()).toRotationMatrix();
  const Turned c = turned_ellipsoid(q);
  RemeshOptions o;
  o.n = 32;
  o.map.kind = DomainMapKind::Gnomonic;
  o.metrics = false;
  o.stretch_sm = false;
  o.optimize_orientation = false;
  const RemeshResult plain = remesh_geometry_image(c.mesh, c.sphere, o);
  o.optimize_orientation = true;
  const RemeshResult turned = remesh_geometry_image(c.mesh, c.sphere, o);
  EXPECT_TRUE(plain.orientation.rotation.isIdentity(0.0));
  EXPECT_GT(turned.orientation.angle, 0.1);
  EXPECT_GT(turned.stretch_dm.efficiency, plain.stretch_dm.efficiency + 5e-4);
  // Sample sphere points are the domain's rotated back onto the given parametrization.
  const DomainGrid grid = make_domain_grid(o.domain, o.n);
  const std::vector<Vec3> dq = grid_sphere_points(grid, DomainMap(o.domain, o.map));
  ASSERT_EQ(turned.sphere_points.size(), dq.size());
  for (std::size_t s = 0; s < dq.size(); s += 97)
    EXPECT_NEAR((turned.orientation.rotation * turned.sphere_points[s] - dq[s]).norm(), 0.0, 1e-12);
  // Deterministic.
  const RemeshResult again = remesh_geometry_image(c.mesh, c.sphere, o);
  EXPECT_EQ(again.orientation.rotation, turned.orientation.rotation);
  EXPECT_EQ(again.stretch_dm.efficiency, turned.stretch_dm.efficiency);
}

TEST(Orientation, RejectsBadOptions) {
  const Turned c = turned_ellipsoid(Mat3::Identity());
  const DomainMap map(DomainType::Octahedron, {.kind = DomainMapKind::Gnomonic});
  const SphereLocator loc(c.sphere, c.mesh.faces);
  EXPECT_THROW(optimize_orientation(c.mesh, c.sphere, loc, map, {.final_step = 0.0}), Error);
  EXPECT_THROW(optimize_orientation(c.mesh, c.sphere, loc, map, {.initial_step = 0.001}), Error);
  EXPECT_THROW(optimize_orientation(c.mesh, std::span<const Vec3>(c.sphere).first(3), loc, map),
               Error);
}

}  // namespace
}  // namespace globe

namespace globe {
namespace {

TEST(Orientation, StartsAreFixedRotationsAndMoreStartsNeverLose) {
  const std::vector<Mat3> s = orientation_starts(6);
  ASSERT_EQ(s.size(), 6u);
  EXPECT_TRUE(s[0].isIdentity(0.0));
  EXPECT_EQ(orientation_starts(6), s);        // fixed
  EXPECT_EQ(orientation_starts(3)[2], s[2]);  // a prefix of the same sequence
  for (std::size_t k = 1; k < s.size(); ++k) {
    EXPECT_NEAR((s[k] * s[k].transpose() - Mat3::Identity()).norm(), 0.0, 1e-12);
    EXPECT_NEAR(s[k].determinant(), 1.0, 1e-12);
    EXPECT_GT(Eigen::AngleAxisd(s[k]).angle(), 0.1);
  }
  EXPECT_THROW(orientation_starts(0), Error);

  // A frame turned far from the aligned one: more starts find at least as good a rotation.
  const Mat3 q = Eigen::AngleAxisd(2.2, Vec3(1, -1, 2).normalized()).toRotationMatrix();
  const Turned c = turned_ellipsoid(q);
  const DomainMap map(DomainType::Octahedron, {.kind = DomainMapKind::Gnomonic});
  const SphereLocator loc(c.sphere, c.mesh.faces);
  const OrientResult one =
      optimize_orientation(c.mesh, c.sphere, loc, map, {.max_evaluations = 30});
  const OrientResult many =
      optimize_orientation(c.mesh, c.sphere, loc, map, {.max_evaluations = 30, .starts = 8});
  EXPECT_EQ(one.start, 0);
  EXPECT_GE(many.efficiency_after, one.efficiency_after);
  EXPECT_LE(many.evaluations, 8 * 30);
  EXPECT_GT(many.evaluations, 30);
  EXPECT_NEAR(coarse_efficiency(c, map, many.rotation), many.efficiency_after, 1e-9);
  const OrientResult again =
      optimize_orientation(c.mesh, c.sphere, loc, map, {.max_evaluations = 30, .starts = 8});
  EXPECT_EQ(again.rotation, many.rotation);
  EXPECT_EQ(again.start, many.start);
  EXPECT_THROW(optimize_orientation(c.mesh, c.sphere, loc, map, {.starts = 0}), Error);
}

}  // namespace
}  // namespace globe
