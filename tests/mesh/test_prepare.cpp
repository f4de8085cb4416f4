// Input preparation (mesh/prepare.h): holes closed after the input's faces and vertices, the
// hole report and note, the output numbering, and rejection when hole filling is off.
#include <gtest/gtest.h>

#include "globe/core/error.h"
#include "globe/mesh/analysis.h"
#include "globe/mesh/prepare.h"
#include "globe/mesh/shapes.h"

namespace globe {
namespace {

// An icosphere with two faces removed far apart: two boundary loops of 3 edges.
Mesh two_holes() {
  Mesh m = shapes::icosphere(2);
  m.name = "two-holes";
  m.faces.erase(m.faces.begin() + 100);
  m.faces.erase(m.faces.begin());
  return m;
}

TEST(PrepareInput, ClosedInputIsUnchanged) {
  const Mesh raw = shapes::icosphere(1);
  const PreparedInput in = prepare_input(raw);
  EXPECT_TRUE(in.same_numbering());
  EXPECT_EQ(in.boundary_loops, 0);
  EXPECT_EQ(in.hole_faces, 0);
  EXPECT_EQ(in.mesh.positions, raw.positions);
  EXPECT_EQ(in.mesh.faces, raw.faces);
  EXPECT_EQ(in.hole_report(), nlohmann::json({{"boundary_loops", 0},
                                              {"boundary_loop_lengths", nlohmann::json::array()},
                                              {"hole_faces", 0},
                                              {"added_vertices", 0}}));
}

TEST(PrepareInput, HolesAreClosedAfterTheInputsFacesAndReported) {
  const Mesh raw = two_holes();
  const PreparedInput in = prepare_input(raw);
  EXPECT_EQ(in.boundary_loops, 2);
  EXPECT_EQ(in.loop_lengths, (std::vector<Index>{3, 3}));
  EXPECT_EQ(in.hole_faces, in.mesh.n_faces() - raw.n_faces());
  EXPECT_EQ(in.added_vertices, in.mesh.n_vertices() - raw.n_vertices());
  EXPECT_GE(in.hole_faces, 2);
  EXPECT_TRUE(analyze_mesh(in.mesh).is_closed_genus0());
  // The input's faces come first, unflagged; the added ones are flagged as holes.
  for (Index f = 0; f < in.mesh.n_faces(); ++f)
    EXPECT_EQ(in.mesh.is_hole_face(f), f >= raw.n_faces()) << f;
  for (Index f = 0; f < raw.n_faces(); ++f) EXPECT_EQ(in.mesh.faces[f], raw.faces[f]) << f;
  ASSERT_FALSE(in.notes.empty());
  EXPECT_EQ(in.notes.back(), "closed 2 boundary loop(s) with " + std::to_string(in.hole_faces) +
                                 " hole faces (" + std::to_string(in.added_vertices) +
                                 " added vertices); hole faces are weighted by --hole-weight");
  const nlohmann::json j = in.hole_report();
  EXPECT_EQ(j["boundary_loops"], 2);
  EXPECT_EQ(j["hole_faces"], in.hole_faces);
  EXPECT_EQ(j["boundary_loop_lengths"], nlohmann::json({3, 3}));
  // Same numbering: the output mesh is the closed mesh itself.
  std::vector<Index> to_output;
  const Mesh out = in.output_mesh(&to_output);
  EXPECT_TRUE(in.same_numbering());
  EXPECT_EQ(out.faces, in.mesh.faces);
  EXPECT_EQ(out.positions, in.mesh.positions);
  ASSERT_EQ(to_output.size(), static_cast<std::size_t>(in.mesh.n_vertices()));
  for (Index v = 0; v < in.mesh.n_vertices(); ++v) EXPECT_EQ(to_output[v], v);
}

TEST(PrepareInput, WithoutHoleFillingBoundariesAreRejected) {
  try {
    prepare_input(two_holes(), {.fill_holes = false});
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::InvalidInput);
    EXPECT_NE(std::string(e.what()).find("boundary"), std::string::npos) << e.what();
  }
}

TEST(PrepareInput, OutputMeshRenumbersVerticesFacesAndAttributesThroughTheVertexMap) {
  // A permuted vertex map with the input's counts (as a repair that merges vertices could give):
  // vertex v of the closed mesh goes to vertex_map[v], the added ones stay in place.
  PreparedInput in;
  in.mesh = shapes::tetrahedron();
  in.mesh.normals = in.mesh.positions;
  in.prepared.mesh = in.mesh;
  in.prepared.vertex_map = {2, 0, 3, 1};
  in.input_vertices = 4;
  in.input_faces = 4;
  std::vector<Index> to_output;
  const Mesh out = in.output_mesh(&to_output);
  EXPECT_EQ(to_output, in.prepared.vertex_map);
  for (Index v = 0; v < 4; ++v) {
    EXPECT_EQ(out.positions[to_output[v]], in.mesh.positions[v]);
    EXPECT_EQ(out.normals[to_output[v]], in.mesh.normals[v]);
  }
  for (Index f = 0; f < 4; ++f)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(out.faces[f][k], to_output[in.mesh.faces[f][k]]);
  // Different counts (an unreferenced vertex dropped): no renumbering.
  in.input_vertices = 5;
  EXPECT_FALSE(in.same_numbering());
  EXPECT_EQ(in.output_mesh().faces, in.mesh.faces);
}

TEST(PrepareInput, UnreferencedVertexChangesTheNumbering) {
  Mesh raw = shapes::octahedron();
  raw.positions.insert(raw.positions.begin(), Vec3(9, 9, 9));
  for (Face& f : raw.faces)
    for (Index& v : f) ++v;
  const PreparedInput in = prepare_input(raw);
  EXPECT_FALSE(in.same_numbering());
  EXPECT_EQ(in.mesh.n_vertices(), 6);
  EXPECT_EQ(in.prepared.vertex_map, (std::vector<Index>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(in.output_mesh().positions, in.mesh.positions);
}

}  // namespace
}  // namespace globe
