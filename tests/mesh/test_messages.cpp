// Messages that quote the input (core/error.h printable_excerpt): bytes that are not printable
// ASCII are escaped and long excerpts cut, so a corrupt file never sends control characters or
// pages of binary to the terminal; exact messages of the readers that quote a token.
#include <gtest/gtest.h>

#include <string>

#include "globe/core/error.h"
#include "globe/mesh/io.h"

namespace globe {
namespace {

using namespace std::string_literals;

std::string parse_error(const std::string& bytes, MeshFormat format) {
  try {
    (void)parse_mesh(bytes, format, "bad");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(PrintableExcerpt, KeepsPrintableAsciiAndEscapesTheRest) {
  EXPECT_EQ(printable_excerpt("face 12"), "face 12");
  EXPECT_EQ(printable_excerpt("a\x01\x1b[2Jb"), "a\\x01\\x1b[2Jb");
  EXPECT_EQ(printable_excerpt("\x7f\xff\\"s), "\\x7f\\xff\\x5c");
  EXPECT_EQ(printable_excerpt("x\0y"s), "x\\x00y");
  EXPECT_EQ(printable_excerpt(""), "");
}

TEST(PrintableExcerpt, CutsLongTextAfterMaxBytes) {
  EXPECT_EQ(printable_excerpt(std::string(100, 'z')), std::string(40, 'z') + "...");
  EXPECT_EQ(printable_excerpt("abcdef", 3), "abc...");
  EXPECT_EQ(printable_excerpt("abc", 3), "abc");
  EXPECT_EQ(printable_excerpt("\x01\x02\x03\x04", 2), "\\x01\\x02...");
}

TEST(ReaderMessages, CorruptOffFaceIndexIsEscaped) {
  const std::string off = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 \x01\x02\xfe\x1b[31m\n"s;
  EXPECT_EQ(parse_error(off, MeshFormat::Off), "bad:6: bad face index '\\x01\\x02\\xfe\\x1b[31m'");
}

TEST(ReaderMessages, LongGarbageIsCut) {
  const std::string off = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 " + std::string(500, 'q') + "\n";
  EXPECT_EQ(parse_error(off, MeshFormat::Off),
            "bad:6: bad face index '" + std::string(40, 'q') + "...'");
}

TEST(ReaderMessages, ObjCornerAndPlyHeaderAreEscaped) {
  EXPECT_EQ(parse_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 \x07x\n", MeshFormat::Obj),
            "bad:4: bad face corner '\\x07x'");
  EXPECT_EQ(parse_error("ply\nformat ascii 1.0\nbogus\x1b\x9b line\nend_header\n", MeshFormat::Ply),
            "bad:3: unknown PLY header line 'bogus\\x1b\\x9b'");
}

template <class F>
std::string error_of(F&& f) {
  try {
    (void)f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(FormatMessages, FormatNameIsEscaped) {
  EXPECT_EQ(error_of([] { return parse_mesh_format("p\x1b[2Jly"); }),
            "unknown mesh format 'p\\x1b[2Jly' (use obj, off, ply, stl or glb)");
}

// Reading and writing accept different extensions (.glb is written, not read), so each names
// its own list.
TEST(FormatMessages, ExtensionListsMatchReadingOrWriting) {
  EXPECT_EQ(error_of([] { return format_from_extension("in.xyz"); }),
            "in.xyz: unknown mesh format '.xyz' (use .obj, .off, .ply or .stl)");
  EXPECT_EQ(error_of([] { return output_mesh_format("out.xyz", MeshFormat::Auto); }),
            "out.xyz: unknown mesh format '.xyz' for writing (use .obj, .off, .ply, .stl or .glb)");
  EXPECT_EQ(error_of([] { return output_mesh_format("out", MeshFormat::Auto); }),
            "out: unknown mesh format '' for writing (use .obj, .off, .ply, .stl or .glb)");
  EXPECT_EQ(output_mesh_format("a/B.GLB", MeshFormat::Auto), MeshFormat::Glb);
  EXPECT_EQ(output_mesh_format("a/b.Off", MeshFormat::Auto), MeshFormat::Off);
  EXPECT_EQ(output_mesh_format("a/b.xyz", MeshFormat::Stl), MeshFormat::Stl);
}

}  // namespace
}  // namespace globe
