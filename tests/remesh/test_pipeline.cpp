#include <gtest/gtest.h>

#include <cmath>

#include "globe/core/error.h"
#include "globe/mesh/shapes.h"
#include "globe/gim/image_io.h"
#include "globe/remesh/lod.h"
#include "globe/remesh/remesh.h"
#include "remesh_test_util.h"
#include "support/fixtures.h"

namespace globe {
namespace {

struct Radial {
  Mesh mesh;
  std::vector<Vec3> sphere;
};
Radial ellipsoid() {
  Radial c;
  c.mesh = shapes::icosphere(3);
  for (const Vec3& p : c.mesh.positions) c.sphere.push_back(p.normalized());
  for (Vec3& p : c.mesh.positions) p = Vec3(1.3 * p.x(), 0.9 * p.y(), p.z());
  c.mesh.name = "ellipsoid";
  return c;
}

Index expected_vertices(DomainType t, int n) {
  switch (t) {
    case DomainType::Tetrahedron:
      return 2 * n * n + 2;
    case DomainType::Cube:
      return 6 * n * n + 2;
    default:
      return 4 * n * n + 2;
  }
}

RemeshOptions options(DomainType t, int n) {
  RemeshOptions o;
  o.domain = t;
  o.n = n;
  o.map.kind = DomainMapKind::Gnomonic;
  o.compare.samples = 20000;
  o.stretch_sm = false;
  return o;
}

constexpr DomainType kDomains[] = {DomainType::Tetrahedron, DomainType::Octahedron,
                                   DomainType::Cube, DomainType::FlatOctahedron};

TEST(Remesh, EveryDomainGivesAClosedGenus0RemeshOfTheRightSize) {
  const Radial c = ellipsoid();
  for (DomainType t : kDomains)
    for (int n : {1, 2, 3, 8}) {
      RemeshOptions o = options(t, n);
      o.metrics = false;
      const RemeshResult r = remesh_geometry_image(c.mesh, c.sphere, o);
      const std::string what = domain_name(t) + " n=" + std::to_string(n);
      EXPECT_EQ(r.remesh.mesh.n_vertices(), expected_vertices(t, n)) << what;
      EXPECT_EQ(r.remesh.mesh.n_faces(), 2 * expected_vertices(t, n) - 4) << what;
      EXPECT_EQ(test::closed_genus0_problem(r.remesh.mesh), "") << what;
      EXPECT_EQ(r.samples.unlocated_samples, 0) << what;
      EXPECT_GT(r.stretch_dm.efficiency, 0.2) << what;
      EXPECT_LE(r.stretch_dm.efficiency, 1.0 + 1e-12) << what;
      EXPECT_GT(r.stretch_efficiency_ds, 0.2) << what;
    }
}

TEST(Remesh, AccuracyGrowsWithNOnEveryDomain) {
  const Radial c = ellipsoid();
  for (DomainType t : kDomains) {
    const double coarse = remesh_geometry_image(c.mesh, c.sphere, options(t, 4)).accuracy.psnr_db;
    const double fine = remesh_geometry_image(c.mesh, c.sphere, options(t, 32)).accuracy.psnr_db;
    EXPECT_GT(fine, coarse + 10.0) << domain_name(t);
  }
}

TEST(Remesh, CubeQuadsAreSplitAlongTheShorterDiagonal) {
  const Radial c = ellipsoid();
  RemeshOptions o = options(DomainType::Cube, 6);
  o.split = CellSplit::ShorterDiagonal;
  const RemeshResult r = remesh_geometry_image(c.mesh, c.sphere, o);
  const auto& P = r.samples.positions;
  // Each quad contributes 2 triangles sharing one diagonal; that diagonal is the shorter one.
  std::size_t checked = 0;
  for (const Quad& q : r.grid.quads) {
    const double d02 = (P[q[0]] - P[q[2]]).norm(), d13 = (P[q[1]] - P[q[3]]).norm();
    bool has02 = false;
    for (const Face& f : r.remesh.sample_faces) {
      int hits = 0;
      for (Index v : f) hits += (v == q[0] || v == q[2]);
      bool in_quad = true;
      for (Index v : f) in_quad = in_quad && (v == q[0] || v == q[1] || v == q[2] || v == q[3]);
      if (in_quad && hits == 2) has02 = true;
    }
    EXPECT_EQ(has02, d02 <= d13);
    if (++checked == 40) break;
  }
}

TEST(Remesh, RejectsBadInput) {
  const Radial c = ellipsoid();
  EXPECT_THROW(remesh_geometry_image(c.mesh, c.sphere, options(DomainType::Octahedron, 0)), Error);
  std::vector<Vec3> wrong(c.sphere.begin(), c.sphere.end() - 2);
  EXPECT_THROW(remesh_geometry_image(c.mesh, wrong, options(DomainType::Octahedron, 4)), Error);
}

TEST(Remesh, PreparedDomainAndAccuracyGiveTheSameResult) {
  // prepare_remesh_domain and accuracy_reference done beforehand (as globe remesh does while it
  // parametrizes) change nothing, bit for bit; beside_metrics sees the remesh and its errors
  // surface after the measurements.
  Radial c = ellipsoid();
  c.mesh.hole_faces.assign(c.mesh.faces.size(), 0);
  c.mesh.hole_faces[3] = 1;  // the accuracy is measured on the real surface only
  for (DomainType t : {DomainType::Octahedron, DomainType::Cube}) {
    RemeshOptions o = options(t, 8);
    o.stretch_sm = true;
    const RemeshResult plain = remesh_geometry_image(c.mesh, c.sphere, o);
    const RemeshDomain domain = prepare_remesh_domain(o);
    const AccuracyReference reference = accuracy_reference(c.mesh);
    EXPECT_EQ(reference.surface.n_faces(), c.mesh.n_faces() - 1);
    Index beside_faces = -1;
    RemeshPrepared prepared{.domain = &domain, .accuracy = &reference};
    prepared.beside_metrics = [&](const RemeshResult& r) {
      beside_faces = r.remesh.mesh.n_faces();
    };
    const RemeshResult early = remesh_geometry_image(c.mesh, c.sphere, o, {}, prepared);
    const std::string what = domain_name(t);
    EXPECT_EQ(beside_faces, plain.remesh.mesh.n_faces()) << what;
    EXPECT_EQ(early.remesh.mesh.positions, plain.remesh.mesh.positions) << what;
    EXPECT_EQ(early.remesh.mesh.faces, plain.remesh.mesh.faces) << what;
    EXPECT_EQ(early.accuracy.psnr_db, plain.accuracy.psnr_db) << what;
    EXPECT_GT(early.accuracy.psnr_db, 20.0) << what;
    EXPECT_EQ(early.accuracy.hausdorff, plain.accuracy.hausdorff) << what;
    EXPECT_EQ(early.stretch_dm.efficiency, plain.stretch_dm.efficiency) << what;
    EXPECT_EQ(early.stretch_efficiency_ds, plain.stretch_efficiency_ds) << what;
    EXPECT_EQ(early.stretch_efficiency_sm, plain.stretch_efficiency_sm) << what;
    prepared.beside_metrics = [](const RemeshResult&) { throw_io_error("disk full"); };
    try {
      remesh_geometry_image(c.mesh, c.sphere, o, {}, prepared);
      FAIL() << "expected the beside_metrics error";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("disk full"), std::string::npos) << e.what();
    }
    // A domain prepared for other options is rejected.
    RemeshOptions other = o;
    other.n = 4;
    EXPECT_THROW(remesh_geometry_image(c.mesh, c.sphere, other, {}, {.domain = &domain}), Error);
  }
}

TEST(Lod, EveryLevelIsClosedGenus0AndLevelOneIsThePolyhedron) {
  const Radial c = ellipsoid();
  for (DomainType t : kDomains) {
    RemeshOptions o = options(t, 8);
    o.metrics = false;
    const RemeshResult r = remesh_geometry_image(c.mesh, c.sphere, o);
    const std::vector<LodLevel> levels =
        geometry_image_lod(r.grid, r.samples.positions, r.samples.valid, r.samples.normals);
    ASSERT_EQ(levels.size(), 4u);
    for (const LodLevel& l : levels) {
      EXPECT_EQ(test::closed_genus0_problem(l.remesh.mesh), "") << domain_name(t) << l.n;
      EXPECT_EQ(l.remesh.mesh.n_vertices(), expected_vertices(t, l.n));
    }
    const Mesh& base = levels.back().remesh.mesh;
    if (t == DomainType::Tetrahedron) {
      EXPECT_EQ(base.n_vertices(), 4);
      EXPECT_EQ(base.n_faces(), 4);
    } else if (t == DomainType::Cube) {
      EXPECT_EQ(base.n_vertices(), 8);
      EXPECT_EQ(base.n_faces(), 12);
    } else {
      EXPECT_EQ(base.n_vertices(), 6);
      EXPECT_EQ(base.n_faces(), 8);
    }
    // Level n/2 samples are level-n samples: the same points as a direct remesh at n/2.
    const RemeshResult half = remesh_geometry_image(c.mesh, c.sphere, options(t, 4));
    EXPECT_EQ(levels[1].remesh.mesh.n_vertices(), half.remesh.mesh.n_vertices());
    for (std::size_t s = 0; s < half.samples.positions.size(); ++s)
      EXPECT_LT((levels[1].samples.positions[s] - half.samples.positions[s]).norm(), 1e-12);
  }
  const RemeshResult odd = remesh_geometry_image(c.mesh, c.sphere, options(DomainType::Cube, 6));
  EXPECT_THROW(geometry_image_lod(odd.grid, odd.samples.positions), Error);
}

TEST(RemeshFiles, WritesEveryFileAndTheImagesHoldTheSamples) {
  const Radial c = ellipsoid();
  for (DomainType t : {DomainType::Cube, DomainType::Octahedron}) {
    const RemeshResult r = remesh_geometry_image(c.mesh, c.sphere, options(t, 4));
    const auto dir = test::temp_dir() / domain_name(t);
    write_remesh_files(dir, r);
    for (const char* f :
         {"geometry.exr", "geometry.npy", "normals.exr", "remesh.ply", "remesh.obj", "preview.png"})
      EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
    EXPECT_FALSE(std::filesystem::exists(dir / "mask.png"));  // no invalid samples
    std::vector<std::int64_t> shape;
    const std::vector<float> npy = read_npy(dir / "geometry.npy", shape);
    if (t == DomainType::Cube)
      EXPECT_EQ(shape, (std::vector<std::int64_t>{6, 5, 5, 3}));
    else
      EXPECT_EQ(shape, (std::vector<std::int64_t>{9, 9, 3}));
    const FloatImage exr = read_exr(dir / "geometry.exr");
    EXPECT_EQ(exr.width, r.grid.width * r.grid.charts);
    EXPECT_EQ(exr.height, r.grid.height);
    for (int ch = 0; ch < r.grid.charts; ++ch)
      for (int j = 0; j < r.grid.height; ++j)
        for (int i = 0; i < r.grid.width; ++i) {
          const Index s = r.grid.index(ch, i, j);
          const float* px = &exr.data[(std::size_t(j) * exr.width + ch * r.grid.width + i) * 4];
          for (int k = 0; k < 3; ++k) {
            EXPECT_EQ(px[k], static_cast<float>(r.samples.positions[s][k]));
            EXPECT_EQ(npy[3 * s + k], static_cast<float>(r.samples.positions[s][k]));
          }
        }
  }
}

TEST(RemeshFiles, InvalidSamplesGetAMaskChannelAndMaskPng) {
  Radial c = ellipsoid();
  c.mesh.hole_faces.assign(c.mesh.faces.size(), 0);
  for (Index f = 0; f < c.mesh.n_faces(); ++f) {
    const Face& t = c.mesh.faces[f];
    if (c.sphere[t[0]].z() > 0.8 && c.sphere[t[1]].z() > 0.8 && c.sphere[t[2]].z() > 0.8)
      c.mesh.hole_faces[f] = 1;
  }
  const RemeshResult r =
      remesh_geometry_image(c.mesh, c.sphere, options(DomainType::Octahedron, 8));
  ASSERT_GT(r.samples.invalid_samples, 0);
  EXPECT_GT(r.remesh.dropped_faces, 0);
  EXPECT_LT(r.remesh.mesh.n_vertices(), expected_vertices(DomainType::Octahedron, 8));
  const auto dir = test::temp_dir();
  write_remesh_files(dir, r);
  EXPECT_TRUE(std::filesystem::exists(dir / "mask.png"));
  const FloatImage exr = read_exr(dir / "geometry.exr");
  for (Index s = 0; s < r.grid.n_samples(); ++s)
    EXPECT_EQ(exr.data[4 * s + 3], r.samples.valid[s] ? 1.0f : 0.0f);
  // Accuracy is measured against the input without its hole faces: still a close fit.
  EXPECT_GT(r.accuracy.psnr_db, 30.0);
}

}  // namespace
}  // namespace globe

namespace globe {
namespace {

constexpr CellSplit kSplits[] = {CellSplit::Domain, CellSplit::ShorterDiagonal,
                                 CellSplit::CenterSample};

// A bumpy closed surface (radially parametrized), where the splits differ.
Radial bumpy() {
  Radial c;
  c.mesh = shapes::icosphere(4);
  for (const Vec3& p : c.mesh.positions) c.sphere.push_back(p.normalized());
  for (Vec3& p : c.mesh.positions) {
    const double r =
        1.0 + 0.15 * std::sin(5 * p.x()) * std::cos(4 * p.y() + 1) + 0.1 * p.z() * p.z();
    p = Vec3(1.8 * p.x(), 0.7 * p.y(), p.z()) * r;
  }
  c.mesh.name = "bumpy";
  return c;
}

TEST(RemeshSplit, EverySplitGivesAClosedGenus0RemeshAndLodDownToOne) {
  const Radial c = bumpy();
  for (DomainType t : kDomains)
    for (CellSplit split : kSplits) {
      for (int n : {1, 2, 3, 8}) {
        RemeshOptions o = options(t, n);
        o.metrics = false;
        o.split = split;
        const RemeshResult r = remesh_geometry_image(c.mesh, c.sphere, o);
        const std::string what =
            domain_name(t) + " " + cell_split_name(split) + " n=" + std::to_string(n);
        EXPECT_EQ(r.remesh.mesh.n_vertices(), expected_vertices(t, n)) << what;
        EXPECT_EQ(r.remesh.mesh.n_faces(), 2 * expected_vertices(t, n) - 4) << what;
        EXPECT_EQ(test::closed_genus0_problem(r.remesh.mesh), "") << what;
        EXPECT_EQ(r.cell_centers.empty(), split != CellSplit::CenterSample) << what;
        if (n != 8) continue;
        BuildRemeshOptions bo{.split = split,
                              .cell_centers = r.cell_centers,
                              .cell_center_valid = r.cell_center_valid};
        const std::vector<LodLevel> levels =
            geometry_image_lod(r.grid, r.samples.positions, r.samples.valid, r.samples.normals, bo);
        ASSERT_EQ(levels.size(), 4u) << what;
        // Level n is the remesh itself.
        EXPECT_EQ(levels[0].remesh.mesh.faces, r.remesh.mesh.faces) << what;
        for (const LodLevel& l : levels) {
          EXPECT_EQ(test::closed_genus0_problem(l.remesh.mesh), "") << what << " level " << l.n;
          EXPECT_EQ(l.remesh.mesh.n_vertices(), expected_vertices(t, l.n)) << what;
        }
        const Index base_v = levels.back().remesh.mesh.n_vertices();
        EXPECT_EQ(base_v, t == DomainType::Tetrahedron ? 4 : t == DomainType::Cube ? 8 : 6) << what;
      }
    }
}

TEST(RemeshSplit, ShorterAndCenterSplitsChooseTheirDiagonalPerCell) {
  const Radial c = bumpy();
  for (DomainType t : {DomainType::Tetrahedron, DomainType::Octahedron}) {
    RemeshOptions o = options(t, 12);
    o.metrics = false;
    o.split = CellSplit::Domain;
    const RemeshResult dom = remesh_geometry_image(c.mesh, c.sphere, o);
    o.split = CellSplit::ShorterDiagonal;
    const RemeshResult sh = remesh_geometry_image(c.mesh, c.sphere, o);
    o.split = CellSplit::CenterSample;
    const RemeshResult ce = remesh_geometry_image(c.mesh, c.sphere, o);
    const std::vector<GridCell> cells = grid_cells(dom.grid);
    const auto& P = dom.samples.positions;
    int flipped_short = 0, flipped_centre = 0;
    for (std::size_t k = 0; k < cells.size(); ++k) {
      const Quad& q = cells[k].corners;
      // Each remesh lists cell k's two triangles at 2k, 2k + 1; the diagonal they share.
      auto uses02 = [&](const GridRemesh& g) {
        const Face& f = g.sample_faces[2 * k];
        int hits = 0;
        for (Index v : f) hits += (v == q[0] || v == q[2]);
        return hits == 2;
      };
      EXPECT_EQ(uses02(dom.remesh), cells[k].default_diagonal_02);
      if (!cells[k].inside_face) {
        EXPECT_EQ(uses02(sh.remesh), cells[k].default_diagonal_02);
        EXPECT_EQ(uses02(ce.remesh), cells[k].default_diagonal_02);
        EXPECT_FALSE(ce.cell_center_valid[k]);
        continue;
      }
      const double d02 = (P[q[0]] - P[q[2]]).norm(), d13 = (P[q[1]] - P[q[3]]).norm();
      EXPECT_EQ(uses02(sh.remesh), d02 <= d13);
      ASSERT_TRUE(ce.cell_center_valid[k]);
      const Vec3& m = ce.cell_centers[k];
      EXPECT_EQ(uses02(ce.remesh),
                (0.5 * (P[q[0]] + P[q[2]]) - m).norm() <= (0.5 * (P[q[1]] + P[q[3]]) - m).norm());
      flipped_short += uses02(sh.remesh) != cells[k].default_diagonal_02;
      flipped_centre += uses02(ce.remesh) != cells[k].default_diagonal_02;
    }
    // On this stretched, bumpy surface both rules leave the domain's pattern somewhere.
    EXPECT_GT(flipped_short, 0) << domain_name(t);
    EXPECT_GT(flipped_centre, 0) << domain_name(t);
  }
}

TEST(RemeshSplit, CenterSplitIsCloserToTheSurfaceAndDeterministic) {
  const Radial c = bumpy();
  for (DomainType t : kDomains) {
    RemeshOptions o = options(t, 16);
    o.compare.samples = 100000;
    o.split = CellSplit::Domain;
    const RemeshResult dom = remesh_geometry_image(c.mesh, c.sphere, o);
    o.split = CellSplit::CenterSample;
    const RemeshResult ce = remesh_geometry_image(c.mesh, c.sphere, o);
    EXPECT_LT(ce.accuracy.rms_symmetric, dom.accuracy.rms_symmetric) << domain_name(t);
    const RemeshResult again = remesh_geometry_image(c.mesh, c.sphere, o);
    EXPECT_EQ(again.remesh.mesh.faces, ce.remesh.mesh.faces) << domain_name(t);
    EXPECT_EQ(again.accuracy.rms_symmetric, ce.accuracy.rms_symmetric) << domain_name(t);
  }
  EXPECT_EQ(parse_cell_split("center"), CellSplit::CenterSample);
  EXPECT_EQ(parse_cell_split(cell_split_name(CellSplit::ShorterDiagonal)),
            CellSplit::ShorterDiagonal);
  EXPECT_THROW(parse_cell_split("longer"), Error);
}

TEST(RemeshSplit, DiagonalsFileRebuildsTheCenterSplitRemesh) {
  const Radial c = bumpy();
  for (DomainType t : {DomainType::Tetrahedron, DomainType::Cube}) {
    RemeshOptions o = options(t, 8);
    o.metrics = false;
    const RemeshResult r = remesh_geometry_image(c.mesh, c.sphere, o);
    ASSERT_EQ(r.split, CellSplit::CenterSample);
    const auto dir = test::temp_dir() / ("diagonals_" + domain_name(t));
    write_remesh_files(dir, r);
    std::vector<std::int64_t> shape;
    const std::vector<float> d = read_npy(dir / "diagonals.npy", shape);
    ASSERT_EQ(d.size(), r.remesh.cell_diagonal_02.size());
    EXPECT_EQ(shape.size(), t == DomainType::Cube ? 3u : 2u);
    std::vector<std::uint8_t> bits;
    for (float v : d) bits.push_back(v > 0.5f ? 1 : 0);
    EXPECT_EQ(bits, r.remesh.cell_diagonal_02);
    // The stored diagonals give the same remesh without the centre samples, and LOD level n too.
    const GridRemesh again = build_remesh(r.grid, r.samples, {.cell_diagonal_02 = bits});
    EXPECT_EQ(again.mesh.faces, r.remesh.mesh.faces);
    const std::vector<LodLevel> levels =
        geometry_image_lod(r.grid, r.samples.positions, {}, {},
                           {.split = CellSplit::CenterSample, .cell_diagonal_02 = bits});
    EXPECT_EQ(levels[0].remesh.mesh.faces, r.remesh.mesh.faces);
    std::filesystem::remove_all(dir);
  }
}

}  // namespace
}  // namespace globe
