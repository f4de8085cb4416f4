// remesh_param_options (beyond the paper, §7): the remesh pipeline hands the sphere optimizer the
// metric of the chosen domain's D → S map, so that S → M minimizes the stretch of D → M.
#include <gtest/gtest.h>

#include <cmath>

#include "globe/domain/metric_field.h"
#include "globe/remesh/remesh.h"

namespace globe {
namespace {

TEST(ModulateMetric, OffLeavesTheParamOptionsAlone) {
  SphereParamOptions base;
  base.effort = 1;
  const SphereParamOptions o = remesh_param_options(RemeshOptions{}, base);
  EXPECT_FALSE(o.sphere_metric);
  EXPECT_TRUE(o.canonical_orientation);
  EXPECT_EQ(o.effort, 1);
}

TEST(ModulateMetric, OnSetsTheDomainMapMetric) {
  for (DomainType type : {DomainType::Tetrahedron, DomainType::Octahedron, DomainType::Cube,
                          DomainType::FlatOctahedron}) {
    RemeshOptions r;
    r.domain = type;
    r.modulate_metric = true;
    SphereParamOptions base;
    base.seed = 7;
    const SphereParamOptions o = remesh_param_options(r, base);
    ASSERT_TRUE(o.sphere_metric) << domain_name(type);
    EXPECT_FALSE(o.canonical_orientation);  // the sphere must stay aligned with the domain map
    EXPECT_EQ(o.seed, 7u);
    // The domain map's field, with the normal direction filled (see DomainMetricFieldOptions).
    const DomainMetricField field(DomainMap(type, r.map), {.fill_normal = true});
    for (const Vec3& s : {Vec3(0.2, 0.5, -0.8).normalized(), Vec3(-1, 0, 0)}) {
      const Mat3 T = o.sphere_metric(s);
      EXPECT_LT((T - field(s)).norm(), 1e-12);
      const Mat3 P = Mat3::Identity() - s * s.transpose();
      EXPECT_NEAR(s.dot(T * s), std::sqrt(tangent_determinant(P * T * P)), 1e-12);
    }
  }
  // The flat octahedron's metric (the square's) differs from the octahedron's.
  RemeshOptions octa, flat;
  octa.modulate_metric = flat.modulate_metric = true;
  flat.domain = DomainType::FlatOctahedron;
  const Vec3 s = Vec3(0.3, 0.3, 0.9).normalized();
  EXPECT_GT(
      (remesh_param_options(octa).sphere_metric(s) - remesh_param_options(flat).sphere_metric(s))
          .norm(),
      1e-3);
}

}  // namespace
}  // namespace globe
