// The geometry-image folder (gim/folder.h): what write_geometry_image_folder writes,
// read_geometry_image_folder returns sample for sample (as float32), for a single-chart domain
// and the cube's six charts; and the reader's one-line errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "globe/core/error.h"
#include "globe/gim/folder.h"
#include "globe/gim/image_io.h"
#include "support/fixtures.h"

namespace globe {
namespace {

namespace fs = std::filesystem;

struct Channels {
  std::vector<Vec3> positions, normals;
  std::vector<Vec3f> colors;
  std::vector<Vec2> texcoords;
  std::vector<std::uint8_t> valid, diagonals;
};

Channels random_channels(const DomainGrid& g, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  Channels c;
  for (Index s = 0; s < g.n_samples(); ++s) {
    c.positions.emplace_back(u(rng), u(rng), u(rng));
    c.normals.push_back(Vec3(u(rng), u(rng), u(rng)).normalized());
    c.colors.emplace_back(float(u(rng)), float(u(rng)), float(u(rng)));
    c.texcoords.emplace_back(u(rng), u(rng));
    c.valid.push_back(rng() % 7 == 0 ? 0 : 1);
  }
  for (std::size_t k = 0; k < grid_cells(g).size(); ++k) c.diagonals.push_back(rng() % 2);
  return c;
}

void round_trip(DomainType type, int n) {
  SCOPED_TRACE(domain_name(type) + " n=" + std::to_string(n));
  const DomainGrid g = make_domain_grid(type, n);
  const Channels c = random_channels(g, 7 + n);
  const fs::path dir = test::temp_dir() / ("folder-" + domain_name(type));
  fs::remove_all(dir);
  write_geometry_image_folder(dir, g,
                              {.positions = c.positions,
                               .valid = c.valid,
                               .normals = c.normals,
                               .colors = c.colors,
                               .texcoords = c.texcoords,
                               .cell_diagonal_02 = c.diagonals});
  write_geometry_image_report(dir, {{"domain", domain_name(type)}, {"n", n}, {"extra", 3}});
  for (const char* file : {"geometry.exr", "geometry.npy", "normals.exr", "colors.exr",
                           "texcoords.exr", "mask.png", "preview.png", "diagonals.npy"})
    EXPECT_TRUE(fs::exists(dir / file)) << file;
  EXPECT_FALSE(fs::exists(dir / "remesh.ply"));  // no remesh given

  const GeometryImageFolder f = read_geometry_image_folder(dir);
  EXPECT_EQ(f.domain, type);
  EXPECT_EQ(f.n, n);
  EXPECT_EQ(f.grid.n_samples(), g.n_samples());
  EXPECT_EQ(f.report["extra"], 3);
  ASSERT_EQ(f.positions.size(), c.positions.size());
  // Every channel comes back as the float32 of what was written, bit for bit.
  for (Index s = 0; s < g.n_samples(); ++s) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(f.positions[s][k], double(float(c.positions[s][k]))) << s;
      ASSERT_EQ(f.normals[s][k], double(float(c.normals[s][k]))) << s;
      ASSERT_EQ(f.colors[s][k], c.colors[s][k]) << s;
    }
    for (int k = 0; k < 2; ++k) ASSERT_EQ(f.texcoords[s][k], double(float(c.texcoords[s][k]))) << s;
    ASSERT_EQ(f.valid[s], c.valid[s]) << s;
  }
  EXPECT_EQ(f.cell_diagonal_02, c.diagonals);
  EXPECT_EQ(f.invalid_samples(), std::count(c.valid.begin(), c.valid.end(), 0));

  // geometry.npy holds the same float32 values, [charts ×] H × W × 3 in sample order.
  std::vector<std::int64_t> shape;
  const std::vector<float> npy = read_npy(dir / "geometry.npy", shape);
  std::vector<std::int64_t> want{g.height, g.width, 3};
  if (g.charts > 1) want.insert(want.begin(), g.charts);
  EXPECT_EQ(shape, want);
  for (Index s = 0; s < g.n_samples(); ++s)
    for (int k = 0; k < 3; ++k) ASSERT_EQ(npy[3 * s + k], float(c.positions[s][k]));

  // Writing what was read gives the same files.
  const fs::path again = dir.string() + "-again";
  write_geometry_image_folder(again, f.grid, f.channels());
  for (const char* file : {"geometry.exr", "geometry.npy", "normals.exr", "diagonals.npy"}) {
    std::ifstream a(dir / file, std::ios::binary), b(again / file, std::ios::binary);
    EXPECT_TRUE(
        std::equal(std::istreambuf_iterator<char>(a), {}, std::istreambuf_iterator<char>(b), {}))
        << file;
  }
}

TEST(GeometryImageFolder, RoundTripOctahedron) {
  round_trip(DomainType::Octahedron, 4);
}
TEST(GeometryImageFolder, RoundTripCubeCharts) {
  round_trip(DomainType::Cube, 3);
}
TEST(GeometryImageFolder, RoundTripTetrahedron) {
  round_trip(DomainType::Tetrahedron, 5);
}

TEST(GeometryImageFolder, AllValidWritesNoMaskAndReadsAllValid) {
  const DomainGrid g = make_domain_grid(DomainType::FlatOctahedron, 2);
  Channels c = random_channels(g, 1);
  const fs::path dir = test::temp_dir() / "folder-valid";
  fs::remove_all(dir);
  write_geometry_image_folder(dir, g, {.positions = c.positions});
  write_geometry_image_report(dir, {{"domain", "flat-octa"}, {"n", 2}});
  EXPECT_FALSE(fs::exists(dir / "mask.png"));
  EXPECT_FALSE(fs::exists(dir / "normals.exr"));
  const GeometryImageFolder f = read_geometry_image_folder(dir);
  EXPECT_EQ(f.invalid_samples(), 0);
  EXPECT_EQ(f.valid.size(), c.positions.size());
  EXPECT_TRUE(f.normals.empty());
  EXPECT_TRUE(f.cell_diagonal_02.empty());
}

std::string message_of(const fs::path& dir) {
  try {
    (void)read_geometry_image_folder(dir);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(GeometryImageFolder, ReaderErrorsNameTheFileAndTheMismatch) {
  const fs::path dir = test::temp_dir() / "folder-bad";
  fs::remove_all(dir);
  fs::create_directories(dir);
  EXPECT_EQ(message_of(dir), (dir / "report.json").string() +
                                 ": not found; DIR must be the output directory of `globe remesh`");
  write_geometry_image_report(dir, {{"domain", "octa"}});
  EXPECT_EQ(message_of(dir), (dir / "report.json").string() + ": has no 'domain' or 'n'");
  const DomainGrid g = make_domain_grid(DomainType::Octahedron, 4);
  const Channels c = random_channels(g, 2);
  write_geometry_image_folder(dir, g, {.positions = c.positions});
  write_geometry_image_report(dir, {{"domain", "octa"}, {"n", 8}});
  EXPECT_EQ(message_of(dir), (dir / "geometry.exr").string() +
                                 ": image is 9x9 but the report's domain and n need 17x17");
  std::ofstream(dir / "report.json") << "{ not json";
  EXPECT_TRUE(message_of(dir).starts_with((dir / "report.json").string() + ": not valid JSON ("));
}

TEST(GeometryImageFolder, WriterRejectsChannelsOfTheWrongSize) {
  const DomainGrid g = make_domain_grid(DomainType::Octahedron, 2);
  const Channels c = random_channels(g, 3);
  const std::vector<Vec3> short_normals(c.positions.begin(), c.positions.end() - 1);
  try {
    write_geometry_image_folder(test::temp_dir() / "folder-short", g,
                                {.positions = c.positions, .normals = short_normals});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "write_geometry_image_folder: normals has 24 entries but the grid needs 25");
  }
}

}  // namespace
}  // namespace globe
