// .pm file format: exact round trip (records, attributes, maps), and every kind of corruption
// (bad magic, version, truncation at every length, flipped bytes, inconsistent records) is
// rejected with a one-line IoError that names the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "globe/core/error.h"
#include "globe/mesh/shapes.h"
#include "globe/pm/pm_file.h"
#include "globe/pm/progressive_mesh.h"
#include "support/fixtures.h"

namespace globe {
namespace {

ProgressiveMesh sample_pm(bool attributes) {
  Mesh m = shapes::icosphere(2);
  if (attributes) {
    for (Index v = 0; v < m.n_vertices(); ++v) {
      m.normals.push_back(m.positions[v]);
      m.colors.push_back(Vec3f(0.25f, 0.5f, v * 0.001f));
      m.texcoords.push_back(Vec2(v, 2.0 * v));
    }
    for (Index f = 0; f < m.n_faces(); ++f) m.hole_faces.push_back(f % 5 == 0);
  }
  return build_progressive_mesh(m).pm;
}

void expect_same(const ProgressiveMesh& a, const ProgressiveMesh& b) {
  EXPECT_EQ(a.base.positions, b.base.positions);
  EXPECT_EQ(a.base.faces, b.base.faces);
  ASSERT_EQ(a.n_vsplits(), b.n_vsplits());
  for (Index i = 0; i < a.n_vsplits(); ++i) {
    EXPECT_EQ(a.vsplits[i].vs, b.vsplits[i].vs);
    EXPECT_EQ(a.vsplits[i].vl, b.vsplits[i].vl);
    EXPECT_EQ(a.vsplits[i].vr, b.vsplits[i].vr);
    EXPECT_EQ(a.vsplits[i].position, b.vsplits[i].position);
  }
  EXPECT_EQ(a.base.normals, b.base.normals);
  EXPECT_EQ(a.base.colors, b.base.colors);
  EXPECT_EQ(a.base.texcoords, b.base.texcoords);
  EXPECT_EQ(a.vsplit_normals, b.vsplit_normals);
  EXPECT_EQ(a.vsplit_colors, b.vsplit_colors);
  EXPECT_EQ(a.vsplit_texcoords, b.vsplit_texcoords);
  EXPECT_EQ(a.hole_faces, b.hole_faces);
  EXPECT_EQ(a.vertex_to_input, b.vertex_to_input);
  EXPECT_EQ(a.face_to_input, b.face_to_input);
  EXPECT_EQ(a.face_rotation, b.face_rotation);
}

std::string decode_error(const std::string& bytes) {
  try {
    decode_progressive_mesh(bytes, "x.pm");
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::IoError);
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    EXPECT_EQ(what.rfind("x.pm: ", 0), 0u) << what;
    return what;
  }
  return "accepted";
}

TEST(PmFile, RoundTripWithAndWithoutAttributes) {
  for (bool attributes : {false, true}) {
    const ProgressiveMesh pm = sample_pm(attributes);
    const auto path = test::temp_dir() / "a.pm";
    write_progressive_mesh(pm, path);
    expect_same(pm, read_progressive_mesh(path));
  }
}

TEST(PmFile, HeaderIsDocumentedLayout) {
  const ProgressiveMesh pm = sample_pm(false);
  const std::string bytes = encode_progressive_mesh(pm);
  ASSERT_GE(bytes.size(), 24u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("GLOBEPM\0", 8));
  auto u32 = [&](std::size_t at) {
    return static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at])) |
           static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + 1])) << 8 |
           static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + 2])) << 16 |
           static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + 3])) << 24;
  };
  EXPECT_EQ(u32(8), kPmFormatVersion);
  EXPECT_EQ(u32(12), 0u);  // no attributes
  EXPECT_EQ(u32(16), 4u);
  EXPECT_EQ(u32(20), static_cast<std::uint32_t>(pm.n_vsplits()));
  const std::size_t nv = pm.n_vertices(), nf = pm.n_faces();
  EXPECT_EQ(bytes.size(), 24 + 4 * 24 + 4 * 12 + pm.n_vsplits() * 36 + nv * 4 + nf * 5 + 8);
}

TEST(PmFile, RejectsCorruptFiles) {
  const std::string good = encode_progressive_mesh(sample_pm(true));
  EXPECT_EQ(decode_error(good), "accepted");
  EXPECT_NE(decode_error("").find("signature"), std::string::npos);
  EXPECT_NE(decode_error("GLOBEPX" + good.substr(7)).find("signature"), std::string::npos);
  std::string v2 = good;
  v2[8] = 2;
  EXPECT_NE(decode_error(v2).find("version 2"), std::string::npos);
  // Truncation at many lengths and trailing garbage.
  for (std::size_t n = 0; n < good.size(); n += 1 + n / 7)
    EXPECT_NE(decode_error(good.substr(0, n)), "accepted") << n;
  EXPECT_NE(decode_error(good + "x").find("trailing"), std::string::npos);
  // Any flipped byte is caught (checksum, or the header checks).
  for (std::size_t at = 0; at < good.size(); at += 1 + at / 5) {
    std::string bad = good;
    bad[at] = static_cast<char>(bad[at] ^ 0x5a);
    EXPECT_NE(decode_error(bad), "accepted") << "byte " << at;
  }
}

TEST(PmFile, RejectsInconsistentRecordsEvenWithAValidChecksum) {
  ProgressiveMesh pm = sample_pm(false);
  ProgressiveMesh bad = pm;
  bad.vsplits[10].vs = 4 + 10;  // the vertex that this very split creates
  EXPECT_NE(decode_error(encode_progressive_mesh(bad)).find("vsplit 10"), std::string::npos);
  bad = pm;
  std::swap(bad.vsplits[20].vl, bad.vsplits[20].vr);
  EXPECT_NE(decode_error(encode_progressive_mesh(bad)), "accepted");
  bad = pm;
  bad.face_to_input[3] = bad.face_to_input[4];
  EXPECT_NE(decode_error(encode_progressive_mesh(bad)).find("permutation"), std::string::npos);
  bad = pm;
  bad.face_rotation[7] = 3;
  EXPECT_NE(decode_error(encode_progressive_mesh(bad)), "accepted");
}

TEST(PmFile, MissingFileAndAtomicWrite) {
  const auto dir = test::temp_dir();
  EXPECT_THROW(read_progressive_mesh(dir / "missing.pm"), Error);
  // A write into a directory that does not exist fails and leaves nothing behind.
  EXPECT_THROW(write_progressive_mesh(sample_pm(false), dir / "no" / "such" / "dir.pm"), Error);
  EXPECT_FALSE(std::filesystem::exists(dir / "no"));
}

}  // namespace
}  // namespace globe
