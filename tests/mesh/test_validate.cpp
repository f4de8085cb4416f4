// The pipeline entry: every rejection reason with its exact message, the repairs
// (--largest-component, --repair-degenerate, unreferenced vertices, orientation) and every file of
// ../shared/models/not-genus0 rejected for the right reason.
#include <gtest/gtest.h>

#include <algorithm>

#include "globe/core/error.h"
#include "globe/mesh/analysis.h"
#include "globe/mesh/shapes.h"
#include "globe/mesh/validate.h"
#include "support/fixtures.h"

namespace globe {
namespace {

std::string rejection(const Mesh& m, const PipelineInputOptions& o = {}) {
  try {
    prepare_pipeline_input(m, o);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::InvalidInput) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line: " << e.what();
    return e.what();
  }
  return "<accepted>";
}

/// Faces rotated so that the smallest index comes first (same orientation).
std::vector<Face> canonical(std::vector<Face> faces) {
  for (Face& f : faces) std::rotate(f.begin(), std::min_element(f.begin(), f.end()), f.end());
  return faces;
}

Mesh merged(const Mesh& a, const Mesh& b) {
  Mesh m = a;
  const Index n = a.n_vertices();
  for (const Vec3& p : b.positions) m.positions.push_back(p + Vec3(5, 0, 0));
  for (Face f : b.faces) m.faces.push_back({f[0] + n, f[1] + n, f[2] + n});
  return m;
}

TEST(Validate, AcceptsClosedGenus0Unchanged) {
  Mesh m = shapes::icosphere(2);
  PreparedMesh p = prepare_pipeline_input(m);
  EXPECT_EQ(p.mesh.positions, m.positions);
  EXPECT_EQ(p.mesh.faces, m.faces);
  EXPECT_TRUE(p.notes.empty());
  EXPECT_TRUE(p.info.is_closed_genus0());
  ASSERT_EQ(p.vertex_map.size(), m.positions.size());
  EXPECT_EQ(p.vertex_map[17], 17);
}

TEST(Validate, RejectsTorusWithGenus) {
  Mesh t = shapes::torus(16, 8);
  t.name = "torus.obj";
  EXPECT_EQ(rejection(t),
            "torus.obj: genus 1: spherical parametrization needs genus 0 (cut the handles first)");
}

TEST(Validate, BoundariesRejectedUnlessAllowed) {
  Mesh c = shapes::open_cone(12);
  c.name = "cone.obj";
  EXPECT_EQ(rejection(c),
            "cone.obj: 1 boundary loop (12 edges); spherical parametrization needs a closed "
            "surface: fill the holes first (the holes support will accept such meshes)");
  PreparedMesh p = prepare_pipeline_input(c, {.allow_boundaries = true});
  EXPECT_EQ(p.info.boundary_loops, 1);
}

TEST(Validate, SeveralComponents) {
  Mesh m = merged(shapes::cube(), shapes::icosphere(1));
  m.name = "two.obj";
  EXPECT_EQ(rejection(m),
            "two.obj: 2 components (80, 12 faces); spherical parametrization needs one connected "
            "surface: pass --largest-component to keep the largest");
  PreparedMesh p = prepare_pipeline_input(m, {.largest_component = true});
  EXPECT_EQ(p.mesh.n_faces(), 80);
  EXPECT_EQ(p.mesh.n_vertices(), 42);
  EXPECT_EQ(p.vertex_map.front(), 8);  // the cube's 8 vertices were dropped
  EXPECT_EQ(p.face_map.front(), 12);
  EXPECT_TRUE(p.info.is_closed_genus0());
  ASSERT_GE(p.notes.size(), 1u);
  EXPECT_NE(p.notes[0].find("kept the largest of 2 components"), std::string::npos);
}

TEST(Validate, NonManifoldEdgeAndVertex) {
  Mesh m = shapes::octahedron();
  m.positions.push_back(Vec3(3, 3, 3));
  m.faces.push_back({0, 2, 6});  // a fin on edge 0-2
  m.name = "fin.obj";
  EXPECT_EQ(
      rejection(m).rfind(
          "fin.obj: not a 2-manifold: 1 non-manifold edge (first between vertices 0 and 2)", 0),
      0u)
      << rejection(m);
}

TEST(Validate, UnreferencedVerticesDroppedWithNote) {
  Mesh m = shapes::cube();
  m.positions.insert(m.positions.begin(), Vec3(7, 7, 7));
  for (Face& f : m.faces)
    for (Index& v : f) ++v;
  PreparedMesh p = prepare_pipeline_input(m);
  EXPECT_EQ(p.mesh.n_vertices(), 8);
  EXPECT_EQ(p.vertex_map[0], 1);
  EXPECT_EQ(p.mesh.faces, shapes::cube().faces);
  ASSERT_EQ(p.notes.size(), 1u);
  EXPECT_EQ(p.notes[0], "dropped 1 unreferenced vertex");
}

TEST(Validate, OrientationMadeConsistentAndOutward) {
  Mesh m = shapes::icosphere(1);
  std::swap(m.faces[7][0], m.faces[7][1]);
  PreparedMesh p = prepare_pipeline_input(m);
  EXPECT_TRUE(p.info.consistently_oriented);
  EXPECT_EQ(p.flipped_faces, 1);
  EXPECT_EQ(canonical(p.mesh.faces), canonical(shapes::icosphere(1).faces));
  Mesh inward = shapes::icosphere(1);
  for (Face& f : inward.faces) std::swap(f[1], f[2]);
  PreparedMesh q = prepare_pipeline_input(inward);
  EXPECT_GT(q.info.signed_volume, 0.0);
  EXPECT_EQ(canonical(q.mesh.faces), canonical(shapes::icosphere(1).faces));
}

// Issue 6: a model far from the origin keeps its orientation. Its volume about the origin is a
// sum of terms of 1e18 that cancel to rounding noise, which flipped half of such inputs (the
// knight translated by 1e6 was reported "oriented inward" and parametrized reversed).
TEST(Validate, OrientationOfAModelFarFromTheOriginIsItsOwn) {
  for (double offset : {1e6, -1e6, 1e9}) {
    for (bool inward : {false, true}) {
      Mesh m = shapes::icosphere(3);
      for (Vec3& p : m.positions) p = 0.1 * p + Vec3(offset, -0.5 * offset, offset);
      if (inward)
        for (Face& f : m.faces) std::swap(f[1], f[2]);
      PreparedMesh p = prepare_pipeline_input(m);
      EXPECT_GT(p.info.signed_volume, 0.0) << offset;
      EXPECT_NEAR(p.info.signed_volume, 4.0 / 3.0 * kPi * 1e-3, 1e-4) << offset;
      EXPECT_EQ(p.flipped_faces, inward ? m.n_faces() : 0) << offset << " " << inward;
      EXPECT_EQ(p.notes.size(), inward ? 1u : 0u) << offset << " " << inward;
    }
  }
}

TEST(Validate, NanPositionRejected) {
  Mesh m = shapes::cube();
  m.positions[3].y() = std::nan("");
  m.name = "n.obj";
  EXPECT_EQ(rejection(m), "n.obj: vertex 3 has a NaN or infinite coordinate");
}

TEST(Validate, DegenerateFacesRejectedThenRepaired) {
  // Cap: vertex 4 moved onto edge 0-2 makes face {0, 2, 4} zero-area; the repair flips edge 0-2.
  Mesh cap = shapes::octahedron();
  cap.positions[4] = Vec3(0.5, 0.5, 0);
  cap.name = "cap.obj";
  EXPECT_EQ(rejection(cap),
            "cap.obj: 1 degenerate face (zero area or repeated vertex); pass "
            "--repair-degenerate to remove or collapse them");
  PreparedMesh p = prepare_pipeline_input(cap, {.repair_degenerate = true});
  EXPECT_TRUE(p.info.is_closed_genus0());
  EXPECT_EQ(p.info.degenerate_faces, 0);
  EXPECT_EQ(p.mesh.n_faces(), 8);

  // Needle: a vertex of an icosphere moved onto its neighbour; the repair collapses the edge.
  Mesh needle = shapes::icosphere(2);
  const Index u = needle.faces[30][0], v = needle.faces[30][1];
  needle.positions[v] = needle.positions[u];
  EXPECT_NE(rejection(needle).find("degenerate face"), std::string::npos);
  PreparedMesh q = prepare_pipeline_input(needle, {.repair_degenerate = true});
  EXPECT_TRUE(q.info.is_closed_genus0());
  EXPECT_EQ(q.mesh.n_vertices(), needle.n_vertices() - 1);
  EXPECT_EQ(q.mesh.n_faces(), needle.n_faces() - 2);

  // Repeated index + duplicate face.
  Mesh dup = shapes::icosphere(1);
  dup.faces.push_back(dup.faces[4]);
  dup.faces.push_back({dup.faces[0][0], dup.faces[0][0], dup.faces[0][1]});
  EXPECT_NE(rejection(dup).find("duplicate face"), std::string::npos);
  PreparedMesh r = prepare_pipeline_input(dup, {.repair_degenerate = true});
  EXPECT_EQ(r.mesh.faces, shapes::icosphere(1).faces);
}

TEST(Validate, EveryNotGenus0ModelRejectedForTheRightReason) {
  GLOBE_REQUIRE_SHARED_MODELS();
  const auto dir = test::shared_models_dir() / "not-genus0";
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"rocker-arm.obj", "genus 1: spherical parametrization needs genus 0"},
      {"eight.obj", "genus 2: spherical parametrization needs genus 0"},
      {"fertility.obj", "genus 4: spherical parametrization needs genus 0"},
      {"cow-pinched.obj", "not a 2-manifold: 1 non-manifold vertex (ids 253)"},
  };
  for (const auto& [file, reason] : expected) {
    try {
      load_pipeline_input(dir / file);
      ADD_FAILURE() << file << " accepted";
    } catch (const Error& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind((dir / file).string() + ": ", 0), 0u) << msg;
      EXPECT_NE(msg.find(reason), std::string::npos) << msg;
    }
  }
  // And every closed model passes unchanged.
  for (const char* file : {"cow.obj", "spot.obj", "knight.obj"}) {
    std::vector<std::string> notes;
    Mesh m = load_pipeline_input(test::shared_models_dir() / file, {}, &notes);
    EXPECT_TRUE(notes.empty()) << file;
  }
  // Models with holes pass only with allow_boundaries.
  EXPECT_THROW(load_pipeline_input(test::shared_models_dir() / "with-holes" / "club.obj"), Error);
  EXPECT_NO_THROW(load_pipeline_input(test::shared_models_dir() / "with-holes" / "club.obj",
                                      {.allow_boundaries = true}));
}

}  // namespace
}  // namespace globe
