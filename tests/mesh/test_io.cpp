// Readers and writers: round trips through every format, attributes and extra PLY channels,
// exact error messages for broken files, and reading the shared models.
#include <gtest/gtest.h>

#include <fstream>

#include "globe/core/error.h"
#include "globe/mesh/io.h"
#include "globe/mesh/shapes.h"
#include "support/fixtures.h"

namespace globe {
namespace {

namespace fs = std::filesystem;

/// The error message of reading `text` as a file called `name` in a temp dir.
std::string read_error(const std::string& name, const std::string& text) {
  try {
    parse_mesh(text, format_from_extension(name), name);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::IoError) << e.what();
    return e.what();
  }
  return "<no error>";
}

Mesh decorated_cube() {
  Mesh m = shapes::cube();
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    m.normals.push_back(m.positions[v].normalized());
    m.colors.push_back(Vec3f(static_cast<float>(v) / 8.0f, 0.5f, 1.0f));
    m.texcoords.push_back(Vec2(0.125 * static_cast<double>(v), 0.25));
  }
  return m;
}

void expect_same_mesh(const Mesh& a, const Mesh& b, double tol) {
  ASSERT_EQ(a.positions.size(), b.positions.size());
  ASSERT_EQ(a.faces.size(), b.faces.size());
  for (std::size_t f = 0; f < a.faces.size(); ++f) EXPECT_EQ(a.faces[f], b.faces[f]) << f;
  for (std::size_t v = 0; v < a.positions.size(); ++v)
    EXPECT_LE((a.positions[v] - b.positions[v]).norm(), tol) << v;
}

TEST(MeshIo, RoundTripEveryFormatExactPositions) {
  auto dir = test::temp_dir();
  Mesh m = shapes::icosphere(2);
  m.positions[3] = Vec3(0.1, 1.0 / 3.0, -1e-300);
  for (const char* ext : {".obj", ".off", ".ply"}) {
    for (bool binary : {false, true}) {
      if (binary && std::string(ext) != ".ply") continue;
      fs::path path = dir / (std::string("m") + (binary ? "b" : "a") + ext);
      write_mesh(m, path, {.binary = binary});
      ReadReport rep;
      Mesh r = read_mesh(path, {}, &rep);
      SCOPED_TRACE(path.string());
      expect_same_mesh(m, r, 0.0);  // doubles written with round-trip precision
      EXPECT_EQ(r.name, path.string());
      EXPECT_FALSE(r.has_normals());
    }
  }
}

TEST(MeshIo, StlRoundTripWeldsVertices) {
  auto dir = test::temp_dir();
  Mesh m = shapes::icosphere(1);
  write_mesh(m, dir / "s.stl");
  ReadReport rep;
  Mesh r = read_mesh(dir / "s.stl", {}, &rep);
  EXPECT_EQ(rep.format, "stl-binary");
  EXPECT_EQ(r.n_vertices(), m.n_vertices());
  EXPECT_EQ(r.n_faces(), m.n_faces());
  EXPECT_EQ(rep.welded_vertices, 3 * m.n_faces() - m.n_vertices());
  Mesh unwelded = read_mesh(dir / "s.stl", {.weld_stl = false});
  EXPECT_EQ(unwelded.n_vertices(), 3 * m.n_faces());
}

TEST(MeshIo, AsciiStl) {
  std::string stl =
      "solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 "
      "0\n"
      "  endloop\n endfacet\n facet normal 0 0 1\n  outer loop\n   vertex 1 0 0\n   vertex 1 1 0\n"
      "   vertex 0 1 0\n  endloop\n endfacet\nendsolid t\n";
  ReadReport rep;
  Mesh m = parse_mesh(stl, MeshFormat::Stl, "t.stl", {}, &rep);
  EXPECT_EQ(rep.format, "stl-ascii");
  EXPECT_EQ(m.n_vertices(), 4);
  EXPECT_EQ(m.n_faces(), 2);
  EXPECT_EQ(rep.welded_vertices, 2);
  EXPECT_NE(read_error("t.stl", "solid t\n facet normal 0 0 1\n outer loop\n vertex 0 0 0\n"),
            "<no error>");
}

TEST(MeshIo, AttributesCarriedThroughEveryFormat) {
  auto dir = test::temp_dir();
  Mesh m = decorated_cube();
  for (const char* file : {"a.obj", "a.off", "a.ply", "b.ply"}) {
    SCOPED_TRACE(file);
    write_mesh(m, dir / file, {.binary = std::string(file) == "b.ply"});
    Mesh r = read_mesh(dir / file);
    expect_same_mesh(m, r, 0.0);
    ASSERT_TRUE(r.has_normals());
    ASSERT_TRUE(r.has_colors());
    ASSERT_TRUE(r.has_texcoords());
    for (std::size_t v = 0; v < m.positions.size(); ++v) {
      EXPECT_NEAR((r.normals[v] - m.normals[v]).norm(), 0.0, 1e-6);
      EXPECT_NEAR((r.colors[v] - m.colors[v]).norm(), 0.0, 0.003);  // PLY stores uchar colors
      EXPECT_NEAR((r.texcoords[v] - m.texcoords[v]).norm(), 0.0, 1e-6);
    }
  }
}

TEST(MeshIo, PlyExtraVertexPropertiesRoundTrip) {
  auto dir = test::temp_dir();
  Mesh m = shapes::octahedron();
  VertexProperties props;
  for (const char* k : {"sx", "sy", "sz"}) {
    for (Index v = 0; v < m.n_vertices(); ++v) props[k].push_back(0.1 * v + (k[1] - 'x'));
  }
  for (bool binary : {false, true}) {
    write_mesh(m, dir / "p.ply", {.binary = binary, .vertex_properties = props});
    ReadReport rep;
    Mesh r = read_mesh(dir / "p.ply", {}, &rep);
    ASSERT_EQ(rep.vertex_properties.size(), 3u);
    for (const auto& [k, values] : props) {
      ASSERT_EQ(rep.vertex_properties[k].size(), values.size());
      for (std::size_t v = 0; v < values.size(); ++v)
        EXPECT_EQ(rep.vertex_properties[k][v], static_cast<double>(static_cast<float>(values[v])));
    }
  }
  EXPECT_THROW(write_mesh(m, dir / "p.obj", {.vertex_properties = props}), Error);
  props["sx"].pop_back();
  EXPECT_THROW(write_mesh(m, dir / "q.ply", {.vertex_properties = props}), Error);
  EXPECT_FALSE(fs::exists(dir / "q.ply"));
}

TEST(MeshIo, BigEndianPly) {
  // Hand-built: one triangle, float coordinates, big endian.
  std::string s =
      "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  auto put_float = [&](float f) {
    unsigned char b[4];
    std::memcpy(b, &f, 4);
    for (int i = 3; i >= 0; --i) s.push_back(static_cast<char>(b[i]));
  };
  auto put_int = [&](std::int32_t x) {
    for (int i = 3; i >= 0; --i) s.push_back(static_cast<char>((x >> (8 * i)) & 0xff));
  };
  float coords[9] = {0, 0, 0, 1, 0, 0, 0, 2.5f, 0};
  for (float c : coords) put_float(c);
  s.push_back(3);
  put_int(0);
  put_int(1);
  put_int(2);
  ReadReport rep;
  Mesh m = parse_mesh(s, MeshFormat::Ply, "be.ply", {}, &rep);
  EXPECT_EQ(rep.format, "ply-binary-be");
  ASSERT_EQ(m.n_faces(), 1);
  EXPECT_EQ(m.positions[2].y(), 2.5);
  EXPECT_EQ(m.faces[0], (Face{0, 1, 2}));
  // Truncated: cut in the face.
  std::string cut = s.substr(0, s.size() - 5);
  EXPECT_EQ(read_error("be.ply", cut), "be.ply: truncated binary PLY (expected 1 faces, got 0)");
}

TEST(MeshIo, PolygonsAreFanTriangulatedWithANote) {
  std::string obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nf 1 2 3 4\nf 1 2 5\n";
  ReadReport rep;
  Mesh m = parse_mesh(obj, MeshFormat::Obj, "q.obj", {}, &rep);
  ASSERT_EQ(m.n_faces(), 3);
  EXPECT_EQ(m.faces[0], (Face{0, 1, 2}));
  EXPECT_EQ(m.faces[1], (Face{0, 2, 3}));
  EXPECT_EQ(rep.polygons_triangulated, 1);
  ASSERT_FALSE(rep.notes.empty());
  EXPECT_NE(rep.notes[0].find("fan-triangulated"), std::string::npos);
  std::string off = "OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n4 0 1 2 3\n3 0 1 4\n";
  EXPECT_EQ(parse_mesh(off, MeshFormat::Off, "q.off").n_faces(), 3);
}

TEST(MeshIo, ObjFeatures) {
  // Negative (relative) indices, v/vt/vn corners, groups and comments, colors on v lines.
  std::string obj =
      "# comment\nmtllib x.mtl\no thing\nv 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\n"
      "vt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\ng g1\nusemtl m\ns off\nf -3/1/1 -2/2/1 -1/3/1\n";
  ReadReport rep;
  Mesh m = parse_mesh(obj, MeshFormat::Obj, "f.obj", {}, &rep);
  ASSERT_EQ(m.n_faces(), 1);
  EXPECT_EQ(m.faces[0], (Face{0, 1, 2}));
  ASSERT_TRUE(m.has_colors());
  EXPECT_EQ(m.colors[1], Vec3f(0, 1, 0));
  ASSERT_TRUE(m.has_texcoords());
  EXPECT_EQ(m.texcoords[2], Vec2(0, 1));
  ASSERT_TRUE(m.has_normals());
  EXPECT_EQ(m.normals[0], Vec3(0, 0, 1));
}

TEST(MeshIo, ErrorMessagesNameFileLineAndReason) {
  std::string cube8 = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n";
  EXPECT_EQ(read_error("c.obj", cube8 + "f 1 2 3\nf 1 9 2\n"),
            "c.obj:10: face index 9 out of range (8 vertices)");
  // A forward reference with texture/normal indices (the fuzzer's 4 GB allocation).
  EXPECT_EQ(read_error("c.obj",
                       "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n"
                       "f 1/1/1 2/1/1 2000000000/1/1\n"),
            "c.obj:6: face index 2000000000 out of range (3 vertices)");
  EXPECT_EQ(read_error("c.obj", cube8 + "f 1 -20 2\n"),
            "c.obj:9: face index -20 out of range (8 vertices defined so far)");
  EXPECT_EQ(read_error("c.obj", cube8 + "f 1 0 2\n"),
            "c.obj:9: face index 0 is invalid (OBJ indices start at 1)");
  EXPECT_EQ(read_error("c.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n"),
            "c.obj:2: NaN or infinite coordinate");
  EXPECT_EQ(read_error("c.obj", "v 0 0 0\nv 1 inf 0\nv 0 1 0\nf 1 2 3\n"),
            "c.obj:2: NaN or infinite coordinate");
  EXPECT_EQ(read_error("c.obj", ""), "c.obj: empty file");
  EXPECT_EQ(read_error("c.obj", "  \n\n"), "c.obj: empty file");
  EXPECT_EQ(read_error("c.obj", cube8),
            "c.obj: no faces (8 vertices but no triangles; a point cloud is not a mesh)");
  EXPECT_EQ(read_error("c.obj", std::string("\x7f"
                                            "ELF\x02\x01\x01\0\0\0",
                                            10)),
            "c.obj: not a mesh file (binary data)");
  EXPECT_EQ(read_error("c.obj", "<html><body>hello</body></html>\n"),
            "c.obj: not a mesh file (not an OBJ: line 1)");
  EXPECT_EQ(read_error("c.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"),
            "c.off:6: face index 3 out of range (3 vertices)");
  EXPECT_EQ(read_error("c.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n"),
            "c.off:6: face index -1 out of range (3 vertices)");
  EXPECT_EQ(read_error("c.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
            "c.off: truncated OFF (expected 2 faces, got 1)");
  EXPECT_EQ(read_error("c.off", "hello world\n"), "c.off: not a mesh file (no OFF header)");
  EXPECT_EQ(read_error("c.ply", "hello world\n"), "c.ply: not a mesh file (no 'ply' header)");
  EXPECT_EQ(
      read_error("c.ply",
                 "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                 "property float z\nelement face 2\nproperty list uchar int vertex_indices\n"
                 "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
      "c.ply: truncated PLY (expected 2 faces, got 1)");
  EXPECT_EQ(
      read_error("c.ply",
                 "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                 "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                 "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"),
      "c.ply:13: face index 7 out of range (3 vertices)");
  EXPECT_EQ(read_error("c.stl", "hi"),
            "c.stl: truncated binary STL (shorter than its 84-byte header)");
}

TEST(MeshIo, HugeHeaderCountsAreRejectedWithoutAllocating) {
  EXPECT_NE(read_error("c.off", "OFF\n999999999999 1 0\n0 0 0\n").find("too many"),
            std::string::npos);
  EXPECT_NE(read_error("c.off", "OFF\n100000000 1 0\n0 0 0\n").find("truncated"),
            std::string::npos);
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n";
  EXPECT_NE(
      read_error("c.ply", ply).find("truncated binary PLY (expected 1000000000 vertices, got 0)"),
      std::string::npos);
  std::string stl(84, ' ');
  stl[80] = '\xff';
  stl[81] = '\xff';
  stl[82] = '\xff';
  stl[83] = '\x7f';
  EXPECT_NE(read_error("c.stl", stl).find("truncated binary STL"), std::string::npos);
}

TEST(MeshIo, WriteIsAtomicAndValidatesInput) {
  auto dir = test::temp_dir();
  Mesh m = shapes::tetrahedron();
  m.faces[2][1] = 17;
  EXPECT_THROW(write_mesh(m, dir / "bad.obj"), Error);
  EXPECT_TRUE(fs::is_empty(dir));
  EXPECT_THROW(write_mesh(shapes::tetrahedron(), dir / "x.xyz"), Error);
  EXPECT_THROW(write_mesh(shapes::tetrahedron(), dir / "no-such-dir" / "x.obj"), Error);
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(MeshIo, ReadsSharedBunny) {
  GLOBE_REQUIRE_SHARED_MODELS();
  ReadReport rep;
  Mesh m = read_mesh(test::shared_models_dir() / "bunny.obj", {}, &rep);
  EXPECT_EQ(m.n_vertices(), 34817);
  EXPECT_EQ(m.n_faces(), 69630);
  EXPECT_EQ(rep.format, "obj");
  EXPECT_TRUE(rep.notes.empty());
}

}  // namespace
}  // namespace globe
