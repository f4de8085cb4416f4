// The default hole weight (kDefaultHoleWeight, mesh/holes.h) keeps holes open disks on the sphere
// (issue 6). With the paper's example weight 1e-6 the optimizer keeps each boundary's
// length but folds the hole into a slit of near-zero spherical area; the geometry image then
// samples both rims of the slit as neighbours and the remesh bridges the hole (demosthenes at the
// default effort: 72.8 dB and 2 remesh loops for its 1 hole, 77.9 dB and 1 loop at 3e-2).
// Measured here: the spherical isoperimetric quotient of the hole on the sphere (1 = a cap,
// → 0 = a slit) and its share of the sphere's area.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

#include "globe/mesh/holes.h"
#include "globe/mesh/io.h"
#include "globe/sphere/parametrize.h"
#include "globe/sphere/stretch.h"
#include "support/fixtures.h"
#include "support/procedural_bad_meshes.h"

namespace globe {
namespace {

// Shape of one closed hole on the sphere: spherical area a of its faces, length L of its boundary
// loop (great-circle arcs) and the spherical isoperimetric quotient q = (4πa − a²) / L², which is
// 1 for a spherical cap (the disk) and → 0 for a slit.
struct HoleOnSphere {
  double area = 0.0, length = 0.0, quotient = 0.0;
  double surface_share = 0.0;  ///< the hole faces' share of the closed mesh's 3D area
  double sphere_share = 0.0;   ///< their share of the sphere's area (a / 4π)
};

HoleOnSphere hole_on_sphere(const Mesh& closed, const BoundaryLoop& loop,
                            const std::vector<Vec3>& s) {
  HoleOnSphere h;
  double hole_area = 0.0, total_area = 0.0;
  for (Index f = 0; f < closed.n_faces(); ++f) {
    const Face& t = closed.faces[f];
    const double a3 = 0.5 * (closed.positions[t[1]] - closed.positions[t[0]])
                                .cross(closed.positions[t[2]] - closed.positions[t[0]])
                                .norm();
    total_area += a3;
    if (!closed.is_hole_face(f)) continue;
    hole_area += a3;
    h.area += spherical_triangle_area(s[t[0]], s[t[1]], s[t[2]]);
  }
  for (std::size_t k = 0; k < loop.size(); ++k) {
    const Vec3& a = s[loop[k]];
    const Vec3& b = s[loop[(k + 1) % loop.size()]];
    h.length += std::atan2(a.cross(b).norm(), a.dot(b));
  }
  h.quotient = (4.0 * kPi * h.area - h.area * h.area) / (h.length * h.length);
  h.surface_share = hole_area / total_area;
  h.sphere_share = h.area / kFourPi;
  return h;
}

HoleOnSphere parametrize_hole(const Mesh& open, double weight, int effort) {
  const auto loops = find_boundary_loops(open);
  EXPECT_EQ(loops.size(), 1u);
  const HoleFillResult filled = fill_holes(open);
  SphereParamOptions o;
  o.effort = effort;
  o.threads = 1;
  o.stretch.hole_face_weight = weight;
  const SphereParamResult r = parametrize_sphere(filled.mesh, o);
  EXPECT_EQ(r.flipped_triangles, 0);
  return hole_on_sphere(filled.mesh, loops.at(0), r.sphere_points);
}

// An elongated ellipsoid (icosphere(3) stretched along x) with an elliptic hole around +z.
Mesh ellipsoid_with_hole() {
  Mesh m = test::icosphere_with_holes(3, [](const Vec3& c) { return c.z() > 0.6; });
  for (Vec3& p : m.positions) p.x() *= 3.0;
  return m;
}

TEST(HoleWeight, DefaultIsAboveThePapersExample) {
  EXPECT_GT(kDefaultHoleWeight, 1e-6);
  EXPECT_LT(kDefaultHoleWeight, 1.0);
}

TEST(HoleWeight, ProceduralHoleStaysADisk) {
  const Mesh open = ellipsoid_with_hole();
  const HoleOnSphere def = parametrize_hole(open, kDefaultHoleWeight, 0);
  const HoleOnSphere paper = parametrize_hole(open, 1e-6, 0);
  // Measured: q 0.426 and 0.136 of the sphere for 0.199 of the area at the default; q 0.100 and
  // 0.034 at 1e-6 (the hole folds into an elongated slit).
  EXPECT_GT(def.quotient, 0.3);
  EXPECT_GT(def.sphere_share, 0.4 * def.surface_share);
  EXPECT_LT(def.sphere_share, def.surface_share);  // still down-weighted: it gives area away
  EXPECT_LT(paper.quotient, 0.5 * def.quotient);   // what the default is for
}

TEST(HoleWeight, DemosthenesHoleStaysADisk) {
  GLOBE_REQUIRE_SHARED_MODELS();
  const Mesh open = read_mesh(test::shared_models_dir() / "with-holes" / "demosthenes.obj");
  const HoleOnSphere def = parametrize_hole(open, kDefaultHoleWeight, 2);
  // Measured at the default effort: q 0.418, 0.0077 of the sphere for 0.030 of the area; at 1e-6
  // q 0.017 and 0.0005 (a star-shaped slit the remesh bridged).
  EXPECT_GT(def.quotient, 0.25);
  EXPECT_GT(def.sphere_share, 0.1 * def.surface_share);
}

// End to end at the default effort, as a user runs it: the one hole stays one hole in the remesh,
// no grid cell has to be opened around a shrunken hole face, and the PSNR is the weight's
// (77.9 dB measured; 72.8 dB with the paper's 1e-6).
TEST(HoleWeight, DemosthenesRemeshAtTheDefaults) {
  GLOBE_REQUIRE_SHARED_MODELS();
  const auto dir = test::temp_dir();
  std::string args = "remesh '";
  args.append((test::shared_models_dir() / "with-holes" / "demosthenes.obj").string());
  args.append("' --domain octa -n 128 --quiet --json --samples 200000 -o '");
  args.append((dir / "out").string());
  args.append("'");
  const auto r = test::run_cli(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["boundary_loops"], 1);
  EXPECT_EQ(j["remesh_boundary_loops"], 1);
  EXPECT_EQ(j["hole_cell_samples"], 0);
  EXPECT_EQ(j["flipped_triangles"], 0);
  EXPECT_GT(j["psnr_db"].get<double>(), 76.5);
}

}  // namespace
}  // namespace globe
