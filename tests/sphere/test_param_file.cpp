// The parametrization file (sphere/param_file.h): PREFIX.ply round trip, the reader's rejections
// and the consistency checks against the input it is used with, with their exact messages.
#include <gtest/gtest.h>

#include <filesystem>

#include "globe/core/error.h"
#include "globe/mesh/io.h"
#include "globe/mesh/prepare.h"
#include "globe/mesh/shapes.h"
#include "globe/sphere/param_file.h"
#include "support/fixtures.h"

namespace globe {
namespace {

namespace fs = std::filesystem;

std::vector<Vec3> normalized_positions(const Mesh& m) {
  std::vector<Vec3> s;
  for (const Vec3& p : m.positions) s.push_back(p.normalized());
  return s;
}

template <class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::InvalidInput) << e.what();
    return e.what();
  }
  return "no error";
}

// An icosphere without its cap z > 0.7: one boundary loop that the hole filling closes with
// added vertices.
Mesh one_hole() {
  Mesh m = shapes::icosphere(3);
  m.name = "one-hole";
  std::erase_if(m.faces, [&](const Face& f) {
    return m.positions[f[0]].z() > 0.7 && m.positions[f[1]].z() > 0.7 &&
           m.positions[f[2]].z() > 0.7;
  });
  return m;
}

TEST(ParamFile, PathGetsPlyAppendedOnce) {
  EXPECT_EQ(param_file_path("out/bunny"), fs::path("out/bunny.ply"));
  EXPECT_EQ(param_file_path("out/bunny.ply"), fs::path("out/bunny.ply"));
}

TEST(ParamFile, RoundTripKeepsMeshAndSpherePoints) {
  const Mesh m = shapes::icosphere(2);
  std::vector<Vec3> s = normalized_positions(m);
  const fs::path file = test::temp_dir() / "param-roundtrip.ply";
  write_param_file(file, m, s);
  const ParamFile f = read_param_file(file);
  EXPECT_EQ(f.mesh.faces, m.faces);
  ASSERT_EQ(f.sphere_points.size(), s.size());
  // Stored as float: within float rounding, then normalized.
  for (std::size_t v = 0; v < s.size(); ++v) {
    EXPECT_NEAR((f.sphere_points[v] - s[v]).norm(), 0.0, 1e-7) << v;
    EXPECT_NEAR(f.sphere_points[v].norm(), 1.0, 1e-15) << v;
  }
}

TEST(ParamFile, ReaderRejectsFilesWithoutOrWithBadSpherePoints) {
  const Mesh m = shapes::octahedron();
  const fs::path dir = test::temp_dir();
  const fs::path plain = dir / "param-plain.ply";
  write_mesh(m, plain, {.binary = true});
  EXPECT_EQ(
      message_of([&] { (void)read_param_file(plain); }),
      plain.string() +
          ": no per-vertex sx sy sz properties; pass the PREFIX.ply written by `globe param`");
  std::vector<Vec3> s = normalized_positions(m);
  s[3] *= 3.0;
  const fs::path bad = dir / "param-bad.ply";
  write_param_file(bad, m, s);
  EXPECT_EQ(message_of([&] { (void)read_param_file(bad); }),
            bad.string() + ": sphere point of vertex 3 is not a unit vector; re-run `globe param`");
  EXPECT_EQ(message_of([&] { write_param_file(bad, m, std::vector<Vec3>(2)); }),
            bad.string() + ": 2 sphere points for a mesh of 6 vertices");
}

TEST(ParamFile, ClosedInputUsesItsOwnAttributesAndTheFilesFaces) {
  Mesh raw = shapes::icosphere(1);
  raw.normals = normalized_positions(raw);
  const PreparedInput in = prepare_input(raw);
  const fs::path prefix = test::temp_dir() / "param-closed";
  const auto outputs =
      write_parametrization_files(prefix.string(), raw, in, normalized_positions(in.mesh));
  EXPECT_EQ(outputs,
            (std::vector<std::string>{prefix.string() + ".sphere.obj", prefix.string() + ".ply"}));
  const ParamFile f = read_param_file(outputs[1]);
  std::vector<std::string> notes;
  const Mesh m = match_param_file(f, outputs[1], raw, "in.obj", in, notes);
  EXPECT_TRUE(notes.empty());
  EXPECT_EQ(m.faces, raw.faces);
  EXPECT_EQ(m.normals, raw.normals);
  // The sphere OBJ: the input's faces over the sphere points.
  const Mesh sphere = read_mesh(outputs[0]);
  EXPECT_EQ(sphere.faces, raw.faces);
  for (const Vec3& p : sphere.positions) EXPECT_NEAR(p.norm(), 1.0, 1e-9);
}

TEST(ParamFile, ADifferentMeshIsUsedWithANoteAndBoundariesAreRejected) {
  const Mesh raw = shapes::icosphere(1);
  const PreparedInput in = prepare_input(raw);
  const Mesh other = shapes::octahedron();
  const fs::path file = test::temp_dir() / "param-other.ply";
  write_param_file(file, other, normalized_positions(other));
  std::vector<std::string> notes;
  const Mesh m = match_param_file(read_param_file(file), file, raw, "in.obj", in, notes);
  EXPECT_EQ(m.faces, other.faces);
  EXPECT_EQ(notes, (std::vector<std::string>{
                       "the parametrization's mesh differs from in.obj (cleaned by globe param); "
                       "remeshed the mesh stored in " +
                       file.string()}));
  const Mesh open = one_hole();
  write_param_file(file, open, normalized_positions(open));
  EXPECT_EQ(
      message_of([&] { match_param_file(read_param_file(file), file, raw, "in.obj", in, notes); }),
      file.string() +
          ": has boundary loops but in.obj is closed; pass the PREFIX.ply that `globe "
          "param` wrote for it");
}

TEST(ParamFile, OpenInputNeedsTheClosedMeshOfItsHoleFilling) {
  const Mesh raw = one_hole();
  const PreparedInput in = prepare_input(raw);
  ASSERT_EQ(in.boundary_loops, 1);
  ASSERT_GT(in.added_vertices, 0);
  const fs::path dir = test::temp_dir();
  const fs::path prefix = dir / "param-open";
  const auto outputs =
      write_parametrization_files(prefix.string(), raw, in, normalized_positions(in.mesh));
  std::vector<std::string> notes;
  const Mesh m = match_param_file(read_param_file(outputs[1]), outputs[1], raw, "h.obj", in, notes);
  EXPECT_EQ(m.faces, in.output_mesh().faces);
  EXPECT_EQ(m.n_vertices(), in.mesh.n_vertices());

  // A file of the open surface only (an older globe param).
  const fs::path file = dir / "param-open-only.ply";
  write_param_file(file, in.prepared.mesh, normalized_positions(in.prepared.mesh));
  EXPECT_EQ(
      message_of([&] { match_param_file(read_param_file(file), file, raw, "h.obj", in, notes); }),
      file.string() + ": holds only the " + std::to_string(in.prepared.mesh.n_vertices()) +
          " vertices of the open surface, not the " + std::to_string(in.mesh.n_vertices()) +
          " of the closed one (written by an older globe param); re-run `globe param` on "
          "h.obj");
  // Another closed mesh.
  const Mesh other = shapes::octahedron();
  write_param_file(file, other, normalized_positions(other));
  EXPECT_EQ(
      message_of([&] { match_param_file(read_param_file(file), file, raw, "h.obj", in, notes); }),
      file.string() + ": is not the parametrization of h.obj with its 1 hole(s) closed (6 " +
          "vertices, 8 faces; expected " + std::to_string(in.mesh.n_vertices()) + ", " +
          std::to_string(in.mesh.n_faces()) +
          "); re-run `globe param` on it with the same "
          "--hole-weight/--largest-component/--repair-degenerate flags");
  // --save-param's file matches too.
  write_closed_param_file((dir / "param-saved").string(), in, normalized_positions(in.mesh));
  const fs::path saved = dir / "param-saved.ply";
  EXPECT_EQ(match_param_file(read_param_file(saved), saved, raw, "h.obj", in, notes).faces,
            in.output_mesh().faces);
}

}  // namespace
}  // namespace globe
