#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "globe/core/error.h"
#include "globe/gim/image_io.h"
#include "globe/mesh/shapes.h"
#include "globe/metrics/compare.h"
#include "globe/remesh/remesh.h"
#include "globe/remesh/sample.h"
#include "remesh_test_util.h"
#include "support/fixtures.h"

namespace globe {
namespace {

// An ellipsoid-like closed mesh with a radial parametrization (sphere point = direction of the
// unscaled icosphere vertex): an embedding by construction.
struct RadialCase {
  Mesh mesh;
  std::vector<Vec3> sphere;
};
RadialCase radial_ellipsoid(int levels) {
  RadialCase c;
  c.mesh = shapes::icosphere(levels);
  for (const Vec3& p : c.mesh.positions) c.sphere.push_back(p.normalized());
  for (Vec3& p : c.mesh.positions) p = Vec3(1.5 * p.x(), 0.8 * p.y(), p.z());
  c.mesh.name = "ellipsoid";
  return c;
}

std::vector<Vec3> gnomonic(const DomainGrid& g) {
  std::vector<Vec3> q;
  for (const Vec3& p : g.points) q.push_back(p.normalized());
  return q;
}

TEST(SampleSurface, RadialParametrizationReproducesTheEllipsoid) {
  const RadialCase c = radial_ellipsoid(4);
  const DomainGrid g = test::hand_made_octa_grid(16);
  const std::vector<Vec3> q = gnomonic(g);
  const SurfaceSamples s = sample_surface(c.mesh, c.sphere, q);
  ASSERT_EQ(s.positions.size(), q.size());
  EXPECT_EQ(s.unlocated_samples, 0);
  EXPECT_EQ(s.invalid_samples, 0);
  for (std::size_t k = 0; k < q.size(); ++k) {
    // The sample lies on the mesh in the direction of its sphere point (radial map).
    const Vec3& p = s.positions[k];
    const Vec3 unscaled(p.x() / 1.5, p.y() / 0.8, p.z());
    EXPECT_LT((unscaled.normalized() - q[k]).norm(), 1e-9);
    EXPECT_NEAR(unscaled.norm(), 1.0, 0.01);  // on the faceted sphere of radius ≤ 1
    EXPECT_NEAR(s.normals[k].norm(), 1.0, 1e-12);
  }
}

TEST(SampleSurface, ResamplesColorsAndMarksHoleSamples) {
  RadialCase c = radial_ellipsoid(3);
  for (const Vec3& p : c.mesh.positions)
    c.mesh.colors.push_back(Vec3f(p.z() > 0 ? 1.0f : 0.0f, 0.5f, 0.25f));
  c.mesh.hole_faces.assign(c.mesh.faces.size(), 0);
  for (Index f = 0; f < c.mesh.n_faces(); ++f) {
    const Face& t = c.mesh.faces[f];
    if (c.sphere[t[0]].x() > 0.9 && c.sphere[t[1]].x() > 0.9 && c.sphere[t[2]].x() > 0.9)
      c.mesh.hole_faces[f] = 1;
  }
  const std::vector<Vec3> q = gnomonic(test::hand_made_octa_grid(20));
  const SurfaceSamples s = sample_surface(c.mesh, c.sphere, q);
  ASSERT_EQ(s.colors.size(), q.size());
  EXPECT_GT(s.invalid_samples, 0);
  for (std::size_t k = 0; k < q.size(); ++k) {
    EXPECT_NEAR(s.colors[k].y(), 0.5f, 1e-6);
    if (q[k].z() > 0.3) {
      EXPECT_NEAR(s.colors[k].x(), 1.0f, 1e-6);
    }
    if (q[k].x() > 0.99) {
      EXPECT_EQ(s.valid[k], 0);
    }
    if (q[k].x() < 0.8) {
      EXPECT_EQ(s.valid[k], 1);
    }
  }
}

TEST(SampleSurface, RejectsAParametrizationOfAnotherMesh) {
  const RadialCase c = radial_ellipsoid(2);
  std::vector<Vec3> wrong(c.sphere.begin(), c.sphere.end() - 1);
  const std::vector<Vec3> q{Vec3::UnitX()};
  EXPECT_THROW(sample_surface(c.mesh, wrong, q), Error);
}

TEST(BuildRemesh, OctahedronGridGivesAClosedGenus0Remesh) {
  const RadialCase c = radial_ellipsoid(4);
  for (int n : {1, 2, 5, 16}) {
    const DomainGrid g = test::hand_made_octa_grid(n);
    const SurfaceSamples s = sample_surface(c.mesh, c.sphere, gnomonic(g));
    const GridRemesh r = build_remesh(g, s);
    EXPECT_EQ(r.mesh.n_vertices(), 4 * n * n + 2) << n;
    EXPECT_EQ(r.mesh.n_faces(), 8 * n * n) << n;
    EXPECT_EQ(test::closed_genus0_problem(r.mesh), "") << n;
    EXPECT_EQ(r.mesh.normals.size(), r.mesh.positions.size());
    for (std::size_t k = 0; k < s.positions.size(); ++k)
      EXPECT_EQ(r.mesh.positions[r.sample_to_vertex[k]], s.positions[k]);
  }
}

TEST(BuildRemesh, AccuracyAndStretchImproveWithN) {
  const RadialCase c = radial_ellipsoid(4);
  double last_psnr = 0;
  for (int n : {4, 16, 48}) {
    const DomainGrid g = test::hand_made_octa_grid(n);
    const SurfaceSamples s = sample_surface(c.mesh, c.sphere, gnomonic(g));
    const GridRemesh r = build_remesh(g, s);
    const CompareResult acc = compare_meshes(c.mesh, r.mesh, {.samples = 50000});
    EXPECT_GT(acc.psnr_db, last_psnr + 6.0) << n;  // ~12 dB per doubling twice
    last_psnr = acc.psnr_db;
    const StretchDmResult st =
        stretch_efficiency_dm(stretch_domain_points(g), s.positions, r.sample_faces);
    EXPECT_GT(st.efficiency, 0.6);
    EXPECT_LE(st.efficiency, 1.0);
    EXPECT_NEAR(st.domain_area, 8 * std::sqrt(3.0) / 2, 1e-9);  // octahedron |x|+|y|+|z| = 1
  }
  EXPECT_GT(last_psnr, 50.0);
}

TEST(BuildRemesh, InvalidSamplesDropTheirFaces) {
  const RadialCase c = radial_ellipsoid(3);
  const DomainGrid g = test::hand_made_octa_grid(8);
  SurfaceSamples s = sample_surface(c.mesh, c.sphere, gnomonic(g));
  s.valid[g.index(0, 8, 8)] = 0;  // the +z pole (an octahedron vertex, valence 4): 4 faces go
  const GridRemesh r = build_remesh(g, s);
  EXPECT_EQ(r.dropped_faces, 4);
  EXPECT_EQ(r.mesh.n_faces(), 8 * 64 - 4);
  EXPECT_EQ(r.mesh.n_vertices(), 4 * 64 + 2 - 1);
  EXPECT_EQ(r.sample_to_vertex[g.index(0, 8, 8)], -1);
  SurfaceSamples bad = s;
  bad.positions.pop_back();
  EXPECT_THROW(build_remesh(g, bad), Error);
}

TEST(ImageIo, ExrNpyAndPngRoundTrip) {
  const auto dir = test::temp_dir();
  FloatImage img;
  img.width = 5;
  img.height = 3;
  img.channels = 4;
  for (int k = 0; k < 60; ++k) img.data.push_back(0.1f * k - 2.0f);
  write_exr(dir / "a.exr", img);
  const FloatImage back = read_exr(dir / "a.exr");
  ASSERT_EQ(back.width, 5);
  ASSERT_EQ(back.height, 3);
  for (int k = 0; k < 60; ++k) EXPECT_EQ(back.data[k], img.data[k]) << k;  // float32, lossless
  img.channels = 3;
  img.data.resize(45);
  write_exr(dir / "b.exr", img);
  const FloatImage rgb = read_exr(dir / "b.exr");
  EXPECT_EQ(rgb.data[4 * 7 + 2], img.data[3 * 7 + 2]);
  EXPECT_EQ(rgb.data[4 * 7 + 3], 1.0f);
  img.channels = 2;
  EXPECT_THROW(write_exr(dir / "c.exr", img), Error);
  EXPECT_FALSE(std::filesystem::exists(dir / "c.exr"));

  std::vector<float> v(6 * 4 * 5 * 3);
  for (std::size_t k = 0; k < v.size(); ++k) v[k] = float(k) * 0.5f;
  write_npy(dir / "a.npy", v, {6, 4, 5, 3});
  std::vector<std::int64_t> shape;
  EXPECT_EQ(read_npy(dir / "a.npy", shape), v);
  EXPECT_EQ(shape, (std::vector<std::int64_t>{6, 4, 5, 3}));
  EXPECT_EQ(std::filesystem::file_size(dir / "a.npy") % 64, (v.size() * 4) % 64);
  EXPECT_THROW(write_npy(dir / "b.npy", v, {2, 2}), Error);

  std::vector<std::uint8_t> px(4 * 3 * 3, 200);
  write_png(dir / "a.png", px, 4, 3, 3);
  std::ifstream in(dir / "a.png", std::ios::binary);
  char sig[8];
  in.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
}

TEST(ImageIo, PreviewShadesWithAntipodalLightsAndMarksInvalidSamples) {
  const RadialCase c = radial_ellipsoid(3);
  const DomainGrid g = test::hand_made_octa_grid(8);
  SurfaceSamples s = sample_surface(c.mesh, c.sphere, gnomonic(g));
  s.valid[0] = 0;
  const auto rgb = shade_geometry_image(s.positions, s.valid, g.width, g.height, 1);
  ASSERT_EQ(rgb.size(), std::size_t(g.width * g.height * 3));
  EXPECT_EQ(rgb[0], 240);  // yellow
  EXPECT_EQ(rgb[2], 40);
  int lit = 0;
  for (std::size_t k = 3; k < rgb.size(); k += 3) lit += rgb[k] > 60 || rgb[k + 2] > 60;
  EXPECT_GT(lit, g.width * g.height / 2);  // both lights together light most samples
}

}  // namespace
}  // namespace globe
