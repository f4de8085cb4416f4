// D → I grids (§4.1, Figures 5, 6, 14) and the boundary extension rules.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "globe/core/error.h"
#include "globe/gim/domain_grid.h"
#include "globe/gim/geometry_image.h"

using namespace globe;

namespace {
const DomainType kTypes[] = {DomainType::Tetrahedron, DomainType::Octahedron, DomainType::Cube,
                             DomainType::FlatOctahedron};
}

TEST(DomainGrid, Figure14Sizes) {
  DomainGrid t = make_domain_grid(DomainType::Tetrahedron, 181);
  EXPECT_EQ(t.width, 362);
  EXPECT_EQ(t.height, 182);
  EXPECT_EQ(t.n_unique(), 65524);
  DomainGrid o = make_domain_grid(DomainType::Octahedron, 128);
  EXPECT_EQ(o.width, 257);
  EXPECT_EQ(o.height, 257);
  EXPECT_EQ(o.n_unique(), 65538);
  DomainGrid c = make_domain_grid(DomainType::Cube, 104);
  EXPECT_EQ(c.charts, 6);
  EXPECT_EQ(c.width, 105);
  EXPECT_EQ(c.height, 105);
  EXPECT_EQ(c.n_unique(), 6 * 104 * 104 + 2);
  DomainGrid f = make_domain_grid(DomainType::FlatOctahedron, 128);
  EXPECT_EQ(f.width, 257);
  EXPECT_EQ(f.n_unique(), 65538);
  EXPECT_THROW(make_domain_grid(DomainType::Cube, 0), Error);
}

// 1-to-1 up to the declared duplicates: equal ids ⇔ equal domain points; every tessellation
// vertex (domain sample) has a grid position.
TEST(DomainGrid, UniqueIdsAreExactlyTheDuplicates) {
  for (DomainType t : kTypes) {
    const int n = 9;
    DomainGrid g = make_domain_grid(t, n);
    DomainTessellation tess = tessellate_domain(t, n);
    ASSERT_EQ(g.n_unique(), tess.n_vertices());
    std::set<Index> seen(g.unique_id.begin(), g.unique_id.end());
    EXPECT_EQ(static_cast<Index>(seen.size()), g.n_unique());
    EXPECT_EQ(*seen.rbegin(), g.n_unique() - 1);
    for (Index a = 0; a < g.n_samples(); ++a)
      for (Index b = a + 1; b < g.n_samples(); ++b) {
        bool same = (g.points[a] - g.points[b]).norm() < 1e-9;
        EXPECT_EQ(same, g.unique_id[a] == g.unique_id[b]) << domain_name(t) << " " << a << " " << b;
      }
    for (Index s = 0; s < g.n_samples(); ++s)
      EXPECT_LT((g.points[s] - tess.points[g.unique_id[s]]).norm(), 1e-15);
  }
}

TEST(DomainGrid, DomainToGridNamesTheSamePoint) {
  for (DomainType t : kTypes) {
    DomainGrid g = make_domain_grid(t, 6);
    for (Index s = 0; s < g.n_samples(); ++s) {
      GridCoord c = domain_to_grid(g, g.points[s]);
      int i =
          static_cast<int>(std::lround(c.x)) % (t == DomainType::Tetrahedron ? g.width : 1 << 30);
      int j = static_cast<int>(std::lround(c.y));
      EXPECT_EQ(g.unique_id[g.index(c.chart, i, j)], g.unique_id[s]);
    }
  }
}

TEST(DomainGrid, ConnectivityIsAClosedOrientedSphere) {
  for (DomainType t : kTypes) {
    DomainGrid g = make_domain_grid(t, 8);
    std::vector<Vec3> s = grid_sphere_points(g, DomainMap(t, {.kind = DomainMapKind::Gnomonic}));
    std::vector<Face> tris = grid_triangles(g);
    EXPECT_EQ(static_cast<Index>(tris.size()), 2 * (g.n_unique() - 2)) << domain_name(t);
    double area = 0;
    for (const Face& f : tris) {
      EXPECT_GT(s[f[0]].dot(s[f[1]].cross(s[f[2]])), 0);
      area += spherical_triangle_area(s[f[0]], s[f[1]], s[f[2]]);
    }
    EXPECT_NEAR(area, kFourPi, 1e-9);
  }
}

TEST(DomainGrid, DuplicatesGetIdenticalSpherePoints) {
  for (DomainType t : kTypes) {
    DomainGrid g = make_domain_grid(t, 16);
    std::vector<Vec3> s = grid_sphere_points(g, DomainMap(t));
    std::vector<Vec3> by_id(g.n_unique(), Vec3::Constant(99));
    for (Index k = 0; k < g.n_samples(); ++k) {
      EXPECT_NEAR(s[k].norm(), 1.0, 1e-14);
      if (by_id[g.unique_id[k]].x() == 99)
        by_id[g.unique_id[k]] = s[k];
      else
        EXPECT_EQ(by_id[g.unique_id[k]], s[k]);
    }
  }
}

TEST(DomainGrid, QuadDiagonalHook) {
  DomainGrid g = make_domain_grid(DomainType::Cube, 4);
  auto all02 = triangulate_quads(g, [](Index) { return true; });
  ASSERT_EQ(all02.size(), 2 * g.quads.size());
  EXPECT_EQ(all02[0][2], g.quads[0][2]);
  auto all13 = triangulate_quads(g, [](Index) { return false; });
  EXPECT_EQ(all13[0][2], g.quads[0][3]);
  // Shorter diagonal on the given positions: squash a quad so that 1–3 is shorter.
  std::vector<Vec3> pos(g.points);
  pos[g.quads[0][1]] = pos[g.quads[0][3]] + Vec3(1e-3, 0, 0);
  auto tris = grid_triangles(g, pos);
  EXPECT_EQ(tris[0][2], g.quads[0][3]);
}

TEST(Extension, InteriorIsIdentity) {
  for (DomainType t : kTypes) {
    const int n = 5;
    GridShape s = unfolded_grid_shape(t, n);
    for (int c = 0; c < s.charts; ++c)
      for (int j = 0; j < s.height; ++j)
        for (int i = 0; i < s.width; ++i)
          EXPECT_EQ(extended_index(t, n, c, i, j), (c * s.height + j) * s.width + i);
  }
}

// An outside lattice neighbour of a boundary sample is a domain neighbour of that sample: the
// extended lattice continues the domain tessellation across the cuts.
TEST(Extension, OutsideNeighboursAreDomainNeighbours) {
  for (DomainType t : kTypes) {
    const int n = 6;
    DomainGrid g = make_domain_grid(t, n);
    std::set<std::pair<Index, Index>> edges;
    for (const Face& f : grid_triangles(g))
      for (int k = 0; k < 3; ++k) edges.insert({g.unique_id[f[k]], g.unique_id[f[(k + 1) % 3]]});
    const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
    int checked = 0;
    for (int c = 0; c < g.charts; ++c)
      for (int j = 0; j < g.height; ++j)
        for (int i = 0; i < g.width; ++i)
          for (int d = 0; d < 4; ++d) {
            int ii = i + di[d], jj = j + dj[d];
            bool inside = ii >= 0 && jj >= 0 && ii < g.width && jj < g.height;
            if (inside) continue;
            if (t == DomainType::Cube) {
              // Skip the non-developable corner neighbourhoods.
              bool corner = (i == 0 || i == n) && (j == 0 || j == n);
              if (corner) continue;
            }
            Index a = g.unique_id[g.index(c, i, j)];
            Index b = g.unique_id[extended_index(t, n, c, ii, jj)];
            ++checked;
            EXPECT_TRUE(a == b || edges.count({a, b}) || edges.count({b, a}))
                << domain_name(t) << " (" << c << "," << i << "," << j << ") -> (" << ii << ","
                << jj << ")";
          }
    EXPECT_GT(checked, 0);
  }
}

// A position reached by rotating about a boundary midpoint names the same sample as the
// rotated position of any other representative of the same domain point.
TEST(Extension, FarPositionsWrapConsistently) {
  const int n = 4;
  DomainGrid o = make_domain_grid(DomainType::Octahedron, n);
  DomainGrid t = make_domain_grid(DomainType::Tetrahedron, n);
  auto oid = [&](int i, int j) { return o.unique_id[extended_index(o.type, n, 0, i, j)]; };
  auto tid = [&](int i, int j) { return t.unique_id[extended_index(t.type, n, 0, i, j)]; };
  // Octahedron: translation by 2·(2n) in either axis is a symmetry of the extended lattice.
  for (int j = -3; j < 12; ++j)
    for (int i = -3; i < 12; ++i) {
      EXPECT_EQ(oid(i, j), oid(i + 4 * n, j));
      EXPECT_EQ(oid(i, j), oid(i, j + 4 * n));
    }
  // Tetrahedron: period 2n horizontally, 2n vertically (two rotations).
  for (int j = -3; j < 8; ++j)
    for (int i = -3; i < 12; ++i) {
      EXPECT_EQ(tid(i, j), tid(i + 2 * n, j));
      EXPECT_EQ(tid(i, j), tid(i, j + 2 * n));
    }
}

// §4.1: a separable symmetric filter on the extended lattice keeps the symmetries, i.e. the
// filtered image still has equal values at duplicate samples (what §6's compression relies on).
TEST(Extension, SeparableSymmetricFilterKeepsSymmetries) {
  const double h[5] = {1 / 16., 4 / 16., 6 / 16., 4 / 16., 1 / 16.};
  for (DomainType t :
       {DomainType::Tetrahedron, DomainType::Octahedron, DomainType::FlatOctahedron}) {
    const int n = 8;
    DomainGrid g = make_domain_grid(t, n);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> U(0, 1);
    std::vector<double> value(g.n_unique());
    for (double& v : value) v = U(rng);
    Grid<double> img(g.width, g.height, g.charts);
    for (Index s = 0; s < g.n_samples(); ++s) img.data[s] = value[g.unique_id[s]];
    for (int pass = 0; pass < 2; ++pass) {
      Grid<double> out = img;
      for (int j = 0; j < g.height; ++j)
        for (int i = 0; i < g.width; ++i) {
          double acc = 0;
          for (int k = -2; k <= 2; ++k)
            acc += h[k + 2] * (pass == 0 ? extended_at(img, t, n, 0, i + k, j)
                                         : extended_at(img, t, n, 0, i, j + k));
          out.at(0, i, j) = acc;
        }
      img = out;
    }
    std::vector<double> first(g.n_unique(), -1);
    int dup = 0;
    for (Index s = 0; s < g.n_samples(); ++s) {
      Index u = g.unique_id[s];
      if (first[u] < 0)
        first[u] = img.data[s];
      else {
        EXPECT_NEAR(img.data[s], first[u], 1e-14) << domain_name(t);
        ++dup;
      }
    }
    EXPECT_GT(dup, 0);
    // And a non-symmetric kernel would break them (the test can fail).
    Grid<double> skew = img;
    for (int j = 0; j < g.height; ++j)
      for (int i = 0; i < g.width; ++i) skew.at(0, i, j) = extended_at(img, t, n, 0, i + 1, j);
    double worst = 0;
    std::vector<double> f2(g.n_unique(), -1);
    for (Index s = 0; s < g.n_samples(); ++s) {
      Index u = g.unique_id[s];
      if (f2[u] < 0)
        f2[u] = skew.data[s];
      else
        worst = std::max(worst, std::abs(skew.data[s] - f2[u]));
    }
    EXPECT_GT(worst, 1e-6) << domain_name(t);
  }
}

// grid_cells: one cell per image cell; the default diagonal is the grid's own split; a cell
// "inside a face" has its four domain points on one face of the polyhedron (so both diagonals
// give triangles of that face), the other tetra / octa cells straddle a domain edge.
TEST(DomainGrid, CellsKnowTheirFaceAndDefaultDiagonal) {
  auto coplanar = [](const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    const Vec3 nrm = (b - a).cross(c - a);
    return std::abs(nrm.normalized().dot(d - a)) < 1e-12;
  };
  for (DomainType t : kTypes)
    for (int n : {1, 2, 3, 8}) {
      const DomainGrid g = make_domain_grid(t, n);
      const std::vector<GridCell> cells = grid_cells(g);
      const std::string what = domain_name(t) + " n=" + std::to_string(n);
      int inside = 0;
      if (g.quads.empty()) {
        ASSERT_EQ(2 * cells.size(), g.triangles.size()) << what;
      } else {
        ASSERT_EQ(cells.size(), g.quads.size()) << what;
      }
      for (std::size_t k = 0; k < cells.size(); ++k) {
        const GridCell& c = cells[k];
        const Quad& q = c.corners;
        inside += c.inside_face;
        if (g.quads.empty()) {
          // The default triangles are the grid's pair for this cell.
          const Face a = g.triangles[2 * k], b = g.triangles[2 * k + 1];
          const Face ea = c.default_diagonal_02 ? Face{q[0], q[1], q[2]} : Face{q[0], q[1], q[3]};
          const Face eb = c.default_diagonal_02 ? Face{q[0], q[2], q[3]} : Face{q[1], q[2], q[3]};
          EXPECT_EQ(a, ea) << what << " cell " << k;
          EXPECT_EQ(b, eb) << what << " cell " << k;
        } else {
          EXPECT_EQ(q, g.quads[k]) << what;
        }
        if (t == DomainType::FlatOctahedron) continue;  // its domain is the square
        const Vec3 &p0 = g.points[q[0]], &p1 = g.points[q[1]], &p2 = g.points[q[2]],
                   &p3 = g.points[q[3]];
        EXPECT_EQ(coplanar(p0, p1, p2, p3), c.inside_face) << what << " cell " << k;
      }
      if (t == DomainType::Cube || (t == DomainType::FlatOctahedron && n > 1)) {
        EXPECT_EQ(inside, static_cast<int>(cells.size())) << what;
      } else if (t == DomainType::Octahedron) {
        EXPECT_EQ(inside, 4 * n * n - 4 * n) << what;  // 4n cells centred on the diamond
      } else if (t == DomainType::Tetrahedron) {
        EXPECT_EQ(inside, 2 * n * n - 2 * n) << what;  // 2n on the two anti-diagonals
      } else {
        EXPECT_EQ(inside, 0) << what;
      }
    }
}
