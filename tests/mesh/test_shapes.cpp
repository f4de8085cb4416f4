#include <gtest/gtest.h>

#include "globe/core/atomic_file.h"
#include "globe/core/error.h"
#include "globe/mesh/shapes.h"
#include "support/fixtures.h"

namespace globe {
namespace {

TEST(Shapes, PlatonicSolidsHaveEulerCharacteristicTwoAndOutwardOrientation) {
  for (const Mesh& m : {shapes::tetrahedron(), shapes::octahedron(), shapes::cube(),
                        shapes::icosahedron(), shapes::icosphere(2), shapes::uv_sphere(8, 12)}) {
    Index e = 3 * m.n_faces() / 2;
    EXPECT_EQ(m.n_vertices() - e + m.n_faces(), 2) << m.name;
    EXPECT_GT(signed_volume(m), 0.0) << m.name;
  }
  EXPECT_EQ(shapes::icosphere(3).n_vertices(), 10 * 64 + 2);
}

TEST(AtomicFile, FailedWriteLeavesNoFile) {
  auto dir = test::temp_dir();
  auto path = dir / "out.txt";
  EXPECT_THROW(write_file_atomically(path,
                                     [](const std::filesystem::path& temp) {
                                       write_string_atomically(temp, "partial");
                                       throw_io_error("simulated failure");
                                     }),
               Error);
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  write_string_atomically(path, "complete");
  EXPECT_TRUE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace globe
