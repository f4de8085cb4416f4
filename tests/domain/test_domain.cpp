// Domains, tessellations, unfolding formulas, D → S maps and Table 2 (§4.1, §4.2).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <random>

#include "globe/core/error.h"
#include "globe/domain/domain.h"
#include "globe/domain/domain_map.h"
#include "support/fixtures.h"

using namespace globe;

namespace {
const DomainType kTypes[] = {DomainType::Tetrahedron, DomainType::Octahedron, DomainType::Cube,
                             DomainType::FlatOctahedron};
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
}  // namespace

TEST(Domain, ParseNames) {
  for (DomainType t : kTypes) EXPECT_EQ(parse_domain_type(domain_name(t)), t);
  EXPECT_THROW(parse_domain_type("icosa"), Error);
  EXPECT_THROW(domain_polyhedron(DomainType::Cube, 3), Error);
  EXPECT_THROW(tessellate_domain(DomainType::Octahedron, 0), Error);
}

TEST(Domain, PolyhedraAreClosedAndOutwardOriented) {
  for (DomainType t : kTypes)
    for (int split : {2, 4, 8}) {
      DomainPolyhedron p = domain_polyhedron(t, split);
      double area = 0;
      for (const Face& f : p.faces) {
        const Vec3 &a = p.sphere_corners[f[0]], &b = p.sphere_corners[f[1]],
                   &c = p.sphere_corners[f[2]];
        EXPECT_GT(a.dot(b.cross(c)), 0);
        area += spherical_triangle_area(a, b, c);
      }
      EXPECT_NEAR(area, kFourPi, 1e-12) << domain_name(t);
    }
}

TEST(Domain, TessellationCountsOrientationAndArea) {
  for (DomainType t : kTypes)
    for (int n : {1, 2, 5, 16}) {
      DomainTessellation tess = tessellate_domain(t, n);
      EXPECT_EQ(tess.n_vertices(), expected_vertices(t, n)) << domain_name(t) << " n=" << n;
      EXPECT_EQ(static_cast<Index>(tess.triangles.size()), 2 * (tess.n_vertices() - 2));
      // Each undirected edge used by exactly two triangles in opposite directions.
      std::map<std::pair<Index, Index>, int> edges;
      double area = 0;
      for (const Face& f : tess.triangles) {
        for (int k = 0; k < 3; ++k) ++edges[{f[k], f[(k + 1) % 3]}];
        Vec3 a = tess.points[f[0]].normalized(), b = tess.points[f[1]].normalized(),
             c = tess.points[f[2]].normalized();
        EXPECT_GT(a.dot(b.cross(c)), 0);
        area += spherical_triangle_area(a, b, c);
      }
      for (const auto& [e, count] : edges) {
        EXPECT_EQ(count, 1);
        EXPECT_EQ(edges.count({e.second, e.first}), 1u);
      }
      EXPECT_NEAR(area, kFourPi, 1e-9);
    }
}

TEST(Domain, UnfoldingRoundTrip) {
  for (DomainType t : kTypes) {
    const int n = 7;
    GridShape g = unfolded_grid_shape(t, n);
    for (int c = 0; c < g.charts; ++c)
      for (int j = 0; j < g.height; ++j)
        for (int i = 0; i < g.width; ++i) {
          Vec3 p = unfold_domain_point(t, n, c, i, j);
          GridCoord gc = domain_point_to_grid(t, n, p);
          // The coordinate may name a duplicate; it must name the same domain point.
          int ii = static_cast<int>(std::lround(gc.x)), jj = static_cast<int>(std::lround(gc.y));
          EXPECT_NEAR(gc.x, ii, 1e-9);
          EXPECT_NEAR(gc.y, jj, 1e-9);
          if (t == DomainType::Tetrahedron && ii == 2 * n) ii = 0;
          Vec3 q = unfold_domain_point(t, n, gc.chart, ii, jj);
          EXPECT_LT((p - q).norm(), 1e-12) << domain_name(t) << " " << c << " " << i << " " << j;
        }
  }
  EXPECT_THROW(unfold_domain_point(DomainType::Octahedron, 4, 0, 9, 0), Error);
}

TEST(DomainMap, ProceduralInverseOfForward) {
  std::mt19937 rng(3);
  std::normal_distribution<double> N;
  for (DomainType t : kTypes)
    for (int k = 1; k <= 6; ++k) {
      DomainMap map(t, {.kind = static_cast<DomainMapKind>(k), .cube_split = 8});
      for (int s = 0; s < 30; ++s) {
        Vec3 q = Vec3(N(rng), N(rng), N(rng)).normalized();
        Vec3 p = map.to_domain(q);
        EXPECT_LT((map.to_sphere(p) - q).norm(), 1e-11)
            << domain_name(t) << " " << domain_map_kind_name(map.kind());
        EXPECT_LT((project_to_domain(t, p) - p).norm(), 1e-12);  // p is on the polyhedron
      }
    }
}

TEST(DomainMap, OptimizedMapsLoadAndInvert) {
  std::mt19937 rng(5);
  std::normal_distribution<double> N;
  for (DomainType t : kTypes) {
    DomainMap map(t);
    EXPECT_GE(map.stored_n(), 32);
    for (int s = 0; s < 50; ++s) {
      Vec3 q = Vec3(N(rng), N(rng), N(rng)).normalized();
      Vec3 p = map.to_domain(q);
      EXPECT_LT((map.to_sphere(p) - q).norm(), 1e-12) << domain_name(t);
    }
  }
  EXPECT_THROW(DomainMap(DomainType::Octahedron, {.data_dir = "/nonexistent"}), Error);
}

// Table 2, procedural maps: the paper's values within ±0.01 (measured on the 128-tessellation;
// the values move by < 0.001 between m = 64 and m = 256).
TEST(DomainMap, Table2ProceduralMaps) {
  struct Row {
    DomainType type;
    int split;
    double v[6];  // gnomonic, 2-slerp, arvo-turk, buss-fillmore, area, subdivision
  };
  const Row rows[] = {
      {DomainType::Tetrahedron, 4, {0.628, 0.871, 0.846, 0.889, 0.849, 0.645}},
      {DomainType::Octahedron, 4, {0.893, 0.954, 0.943, 0.958, 0.958, 0.902}},
      {DomainType::Cube, 2, {0.859, 0.945, 0.967, 0.953, 0.932, 0.924}},
      {DomainType::Cube, 4, {0.956, 0.965, 0.966, 0.966, 0.978, 0.959}},
      {DomainType::Cube, 8, {0.961, 0.966, 0.966, 0.966, 0.965, 0.964}},
  };
  for (const Row& r : rows)
    for (int k = 0; k < 6; ++k) {
      DomainMap map(r.type, {.kind = static_cast<DomainMapKind>(k + 1), .cube_split = r.split});
      double e = domain_map_efficiency(map, 96);
      EXPECT_NEAR(e, r.v[k], 0.01)
          << domain_name(r.type) << r.split << " " << domain_map_kind_name(map.kind());
      if (k == 0) {
        EXPECT_NEAR(e, r.v[k], 0.002);  // gnomonic pins the metric down
      }
    }
}

// Table 2, optimized maps: at least the paper's values minus 0.002.
TEST(DomainMap, Table2OptimizedMaps) {
  const std::pair<DomainType, double> rows[] = {{DomainType::Tetrahedron, 0.910},
                                                {DomainType::Octahedron, 0.969},
                                                {DomainType::Cube, 0.983},
                                                {DomainType::FlatOctahedron, 0.896}};
  for (auto [t, paper] : rows) {
    DomainMap map(t);
    EXPECT_GT(domain_map_efficiency(map, 128), paper - 0.002) << domain_name(t);
  }
}

TEST(DomainMap, OptimizerImprovesAndKeepsEmbedding) {
  auto r = optimize_domain_map(DomainType::Octahedron, {.n = 16, .sweeps = 200});
  EXPECT_GT(r.efficiency, r.start_efficiency + 0.05);
  EXPECT_GT(r.efficiency, 0.96);
  double area = 0;
  for (const Face& f : r.tessellation.triangles) {
    const Vec3 &a = r.sphere_points[f[0]], &b = r.sphere_points[f[1]], &c = r.sphere_points[f[2]];
    EXPECT_GT(a.dot(b.cross(c)), 0);
    area += spherical_triangle_area(a, b, c);
  }
  EXPECT_NEAR(area, kFourPi, 1e-9);
}

TEST(DomainMap, EfficiencyOfIdentityLikeMapIsOne) {
  // A tiny patch: efficiency is scale invariant and 1 for a similarity; check via a flat
  // tessellation mapped to itself scaled (not on the sphere: stretch_efficiency_d2s is generic).
  DomainTessellation t = tessellate_domain(DomainType::Octahedron, 4);
  std::vector<Vec3> s;
  for (const Vec3& p : t.points) s.push_back(2.5 * p);
  EXPECT_NEAR(stretch_efficiency_d2s(t, s), 1.0, 1e-12);
}

TEST(DomainMap, FileRoundTripAndErrors) {
  auto dir = std::filesystem::temp_directory_path() / "globe_domain_test";
  std::filesystem::create_directories(dir);
  DomainTessellation t = tessellate_domain(DomainType::Cube, 3);
  std::vector<Vec3> s;
  for (const Vec3& p : t.points) s.push_back(p.normalized());
  write_domain_map_file(dir / "cube.gdm", DomainType::Cube, 3, s);
  int n = 0;
  auto back = read_domain_map_file(dir / "cube.gdm", DomainType::Cube, n);
  EXPECT_EQ(n, 3);
  ASSERT_EQ(back.size(), s.size());
  EXPECT_EQ(back[5], s[5]);
  EXPECT_THROW(read_domain_map_file(dir / "cube.gdm", DomainType::Tetrahedron, n), Error);
  DomainMap m(DomainType::Cube, {.data_dir = dir});
  EXPECT_EQ(m.stored_n(), 3);
  std::filesystem::remove_all(dir);
}

namespace {
std::string file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
}  // namespace

// The maps compiled into the library are data/domain_maps/*.gdm byte for byte, and DomainMap
// reads the same numbers from either (a remesh is then identical with or without data_dir).
TEST(DomainMap, EmbeddedMapsAreTheDataFiles) {
  const auto dir = test::data_dir() / "domain_maps";
  std::mt19937 rng(11);
  std::normal_distribution<double> N;
  for (DomainType t : kTypes) {
    const std::string file = file_bytes(dir / (domain_name(t) + ".gdm"));
    ASSERT_GT(file.size(), 16u) << domain_name(t);
    EXPECT_EQ(embedded_domain_map(t), file) << domain_name(t);
    DomainMap embedded(t), from_file(t, {.data_dir = dir});
    EXPECT_EQ(embedded.stored_n(), from_file.stored_n());
    for (int s = 0; s < 20; ++s) {
      Vec3 q = Vec3(N(rng), N(rng), N(rng)).normalized();
      Vec3 p = embedded.to_domain(q);
      EXPECT_EQ(embedded.to_sphere(p), from_file.to_sphere(p)) << domain_name(t);
    }
  }
}

TEST(DomainMap, CorruptFilesAreRejectedWithTheFix) {
  const auto dir = test::temp_dir();
  const std::string good = std::string(embedded_domain_map(DomainType::Octahedron));
  auto expect_error = [&](const std::string& bytes, const std::string& what) {
    std::ofstream(dir / "octa.gdm", std::ios::binary) << bytes;
    try {
      DomainMap m(DomainType::Octahedron, {.data_dir = dir});
      ADD_FAILURE() << what << ": accepted";
    } catch (const Error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("octa.gdm"), std::string::npos) << msg;
      EXPECT_NE(msg.find(what), std::string::npos) << msg;
      EXPECT_NE(msg.find("scripts/make-domain-maps"), std::string::npos) << msg;
    }
  };
  expect_error(good.substr(0, good.size() - 8), "bytes where");  // truncated
  expect_error(good + "x", "bytes where");                       // trailing garbage
  expect_error("GDM1", "bad header");
  std::string wrong_domain = good;
  wrong_domain[4] = static_cast<char>(static_cast<int>(DomainType::Cube));
  expect_error(wrong_domain, "bad header");
}
