// fill_holes: every boundary loop is closed into a closed, consistently oriented genus-0 manifold
// without degenerate faces; procedural holes (planar, saddle, 3-edge, collinear, several, huge)
// and every shared model with holes.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <set>

#include <nlohmann/json.hpp>

#include "globe/core/error.h"
#include "globe/mesh/holes.h"
#include "globe/mesh/io.h"
#include "globe/mesh/shapes.h"
#include "holes/mesh_checks.h"
#include "support/fixtures.h"
#include "support/procedural_bad_meshes.h"

namespace globe {
namespace {

using test::remove_faces;

// The properties every filled mesh must have.
void expect_closed_and_clean(const Mesh& input, const HoleFillResult& r) {
  const auto facts = test::surface_facts(r.mesh);
  EXPECT_TRUE(facts.closed_genus0()) << r.mesh.name << ": " << facts.problem << " (components "
                                     << facts.components << ", V-E+F " << facts.euler << ")";
  EXPECT_GT(facts.min_area, 0.0);
  // Input kept as a prefix; added faces flagged.
  ASSERT_GE(r.mesh.n_faces(), input.n_faces());
  ASSERT_EQ(r.mesh.hole_faces.size(), r.mesh.faces.size());
  for (Index f = 0; f < input.n_faces(); ++f) {
    ASSERT_EQ(r.mesh.faces[f], input.faces[f]);
    ASSERT_EQ(r.mesh.hole_faces[f], 0);
  }
  for (Index f = input.n_faces(); f < r.mesh.n_faces(); ++f) ASSERT_EQ(r.mesh.hole_faces[f], 1);
  for (Index v = 0; v < input.n_vertices(); ++v) ASSERT_EQ(r.mesh.positions[v], input.positions[v]);
  EXPECT_EQ(r.hole_faces, r.mesh.n_faces() - input.n_faces());
  EXPECT_EQ(r.added_vertices, r.mesh.n_vertices() - input.n_vertices());
  EXPECT_EQ(r.boundary_loops, static_cast<Index>(r.loop_lengths.size()));
  // Closing b loops of total length L with k added vertices adds exactly L - 2b + 2k faces... per
  // loop: a disk with n boundary and k interior vertices has n + 2k - 2 triangles.
  Index expected = 0;
  for (Index n : r.loop_lengths) expected += n - 2;
  EXPECT_EQ(r.hole_faces, expected + 2 * r.added_vertices);
  EXPECT_GT(r.min_hole_angle_deg, 0.0);
}

TEST(FindBoundaryLoops, ClosedMeshHasNone) {
  EXPECT_TRUE(find_boundary_loops(shapes::icosphere(2)).empty());
}

TEST(FindBoundaryLoops, LoopsRunOppositeToTheirFaces) {
  const Mesh open = shapes::open_cone(17);
  const auto loops = find_boundary_loops(open);
  ASSERT_EQ(loops.size(), 1u);
  ASSERT_EQ(loops[0].size(), 17u);
  std::set<std::pair<Index, Index>> directed;
  for (const Face& t : open.faces)
    for (int c = 0; c < 3; ++c) directed.insert({t[c], t[(c + 1) % 3]});
  for (std::size_t k = 0; k < loops[0].size(); ++k) {
    const Index a = loops[0][k], b = loops[0][(k + 1) % loops[0].size()];
    EXPECT_TRUE(directed.count({b, a})) << a << "-" << b;
    EXPECT_FALSE(directed.count({a, b})) << a << "-" << b;
  }
}

TEST(FindBoundaryLoops, PinchedBoundaryVertexSplitsIntoSimpleLoops) {
  // Two triangles sharing only vertex 0: one figure-eight boundary through 0, two simple loops.
  Mesh bowtie;
  bowtie.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(-1, 0, 0), Vec3(-1, -1, 0)};
  bowtie.faces = {{0, 1, 2}, {0, 3, 4}};
  const auto loops = find_boundary_loops(bowtie);
  ASSERT_EQ(loops.size(), 2u);
  EXPECT_EQ(loops[0].size(), 3u);
  EXPECT_EQ(loops[1].size(), 3u);
}

TEST(FindBoundaryLoops, RejectsNonManifoldAndMisorientedEdges) {
  Mesh fin;
  fin.name = "fin.obj";
  fin.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1)};
  fin.faces = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  try {
    find_boundary_loops(fin);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::InvalidInput);
    EXPECT_NE(std::string(e.what()).find("fin.obj: 1 non-manifold edges"), std::string::npos)
        << e.what();
  }
  Mesh flipped;
  flipped.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0)};
  flipped.faces = {{0, 1, 2}, {0, 1, 3}};
  EXPECT_THROW(find_boundary_loops(flipped), Error);
  Mesh degenerate;
  degenerate.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0)};
  degenerate.faces = {{0, 1, 1}};
  EXPECT_THROW(find_boundary_loops(degenerate), Error);
}

TEST(FillHoles, ClosedMeshIsReturnedUnchanged) {
  const Mesh closed = shapes::icosphere(2);
  const auto r = fill_holes(closed);
  EXPECT_EQ(r.boundary_loops, 0);
  EXPECT_EQ(r.hole_faces, 0);
  EXPECT_EQ(r.mesh.faces, closed.faces);
  EXPECT_EQ(r.mesh.hole_faces.size(), closed.faces.size());
}

TEST(FillHoles, PlanarHoleStaysFlatAndWellShaped) {
  const double z0 = std::cos(kPi * 3.0 / 16.0);
  const Mesh sphere = shapes::uv_sphere(16, 48);
  const Mesh open = remove_faces(sphere, [&](const Vec3&, const Face& t) {
    for (Index v : t)
      if (sphere.positions[v].z() < z0 - 1e-9) return false;
    return true;
  });
  const auto r = fill_holes(open);
  expect_closed_and_clean(open, r);
  ASSERT_EQ(r.loop_lengths, std::vector<Index>{48});
  for (Index v = open.n_vertices(); v < r.mesh.n_vertices(); ++v)
    EXPECT_NEAR(r.mesh.positions[v].z(), z0, 1e-12);
  EXPECT_GT(r.added_vertices, 0);         // refinement put vertices inside the 48-gon
  EXPECT_GT(r.min_hole_angle_deg, 3.0);   // measured 4.65° (48-gon)
  EXPECT_GT(signed_volume(r.mesh), 0.0);  // outward, like the input

  HoleFillOptions plain;
  plain.refine = false;
  const auto r0 = fill_holes(open, plain);
  expect_closed_and_clean(open, r0);
  EXPECT_EQ(r0.added_vertices, 0);
  EXPECT_EQ(r0.hole_faces, 46);
  EXPECT_LT(r0.min_hole_angle_deg, r.min_hole_angle_deg);
}

TEST(FillHoles, SaddleHole) {
  const Mesh open = remove_faces(shapes::icosphere(4), [](const Vec3& c, const Face&) {
    return c.z() > 0.2 + 0.6 * (c.x() * c.x() - c.y() * c.y());
  });
  const auto r = fill_holes(open);
  expect_closed_and_clean(open, r);
  ASSERT_EQ(r.boundary_loops, 1);
  EXPECT_GT(r.loop_lengths[0], 30);
  EXPECT_GT(r.min_hole_angle_deg, 1.0);
  EXPECT_GT(signed_volume(r.mesh), 0.0);
}

TEST(FillHoles, ThreeEdgeHoleGetsOneFace) {
  const Mesh sphere = shapes::icosphere(2);
  const Mesh open =
      remove_faces(sphere, [&](const Vec3&, const Face& t) { return t == sphere.faces[5]; });
  const auto r = fill_holes(open);
  expect_closed_and_clean(open, r);
  EXPECT_EQ(r.loop_lengths, std::vector<Index>{3});
  EXPECT_EQ(r.hole_faces, 1);
  EXPECT_EQ(r.added_vertices, 0);
}

TEST(FillHoles, CollinearThreeEdgeHoleFansToANewVertex) {
  // Remove a face and move one of its corners onto the midpoint of the opposite edge: the only
  // triangle on the loop's vertices has zero area, so the filler must add a vertex.
  Mesh sphere = shapes::icosphere(2);
  const Face hole = sphere.faces[5];
  Mesh open = remove_faces(sphere, [&](const Vec3&, const Face& t) { return t == hole; });
  const auto loops = find_boundary_loops(open);
  ASSERT_EQ(loops.size(), 1u);
  const Index a = loops[0][0], b = loops[0][1], c = loops[0][2];
  open.positions[c] = 0.5 * (open.positions[a] + open.positions[b]);
  const auto r = fill_holes(open);
  expect_closed_and_clean(open, r);
  EXPECT_EQ(r.fan_fallbacks, 1);
  EXPECT_GE(r.added_vertices, 1);
}

TEST(FillHoles, SeveralHolesAndAttributes) {
  Mesh sphere = shapes::icosphere(3);
  const std::vector<Vec3> axes = {Vec3::UnitX(),  -Vec3::UnitX(), Vec3::UnitY(),
                                  -Vec3::UnitY(), Vec3::UnitZ(),  -Vec3::UnitZ()};
  Mesh open = remove_faces(sphere, [&](const Vec3& c, const Face&) {
    for (const Vec3& a : axes)
      if (c.normalized().dot(a) > 0.9) return true;
    return false;
  });
  for (const Vec3& p : open.positions) {
    open.normals.push_back(p.normalized());
    open.colors.push_back(Vec3f(0.25f, 0.5f, 1.0f));
    open.texcoords.push_back(Vec2(p.x(), p.y()));
  }
  const auto r = fill_holes(open);
  expect_closed_and_clean(open, r);
  EXPECT_EQ(r.boundary_loops, 6);
  ASSERT_EQ(r.mesh.normals.size(), r.mesh.positions.size());
  ASSERT_EQ(r.mesh.colors.size(), r.mesh.positions.size());
  ASSERT_EQ(r.mesh.texcoords.size(), r.mesh.positions.size());
  for (Index v = open.n_vertices(); v < r.mesh.n_vertices(); ++v) {
    EXPECT_NEAR(r.mesh.normals[v].norm(), 1.0, 1e-12);
    EXPECT_GT(r.mesh.normals[v].dot(r.mesh.positions[v].normalized()), 0.9);
    EXPECT_TRUE(r.mesh.colors[v].isApprox(Vec3f(0.25f, 0.5f, 1.0f)));
  }
  // Deterministic.
  const auto again = fill_holes(open);
  EXPECT_EQ(again.mesh.faces, r.mesh.faces);
  EXPECT_EQ(again.mesh.positions, r.mesh.positions);
}

TEST(FillHoles, HugeLoopIsFastAndClean) {
  // One planar loop of 4000 edges (O(n^2) or O(n^3) methods would take minutes here).
  const Mesh sphere = shapes::uv_sphere(6, 4000);
  const Mesh open = remove_faces(sphere, [](const Vec3&, const Face& t) { return t[0] == 0; });
  const auto r = fill_holes(open);
  expect_closed_and_clean(open, r);
  EXPECT_EQ(r.loop_lengths, std::vector<Index>{4000});
  EXPECT_LE(r.added_vertices, 8 * 4000);
  EXPECT_GT(r.min_hole_angle_deg, 0.005);  // measured 0.009°: boundary ears of a 4000-gon
}

TEST(FillHoles, ProgressAndCancel) {
  const Mesh open = shapes::open_cone(12);
  int calls = 0;
  fill_holes(open, {}, [&](std::string_view, double) { return ++calls > 0; });
  EXPECT_GE(calls, 2);
  EXPECT_THROW(fill_holes(open, {}, [](std::string_view, double) { return false; }), Error);
  HoleFillOptions bad;
  bad.refine_density = 0.5;
  EXPECT_THROW(fill_holes(open, bad), Error);
}

TEST(FillHolesSharedModels, EveryModelWithHolesBecomesClosedGenus0) {
  GLOBE_REQUIRE_SHARED_MODELS();
  std::ifstream in(test::shared_models_dir() / "manifest.json");
  const auto manifest = nlohmann::json::parse(in);
  int checked = 0;
  for (const auto& model : manifest["models"]) {
    if (model["category"] == "closed-genus0" ||
        model["file"].get<std::string>().rfind("with-holes/", 0) != 0)
      continue;
    SCOPED_TRACE(model["file"].get<std::string>());
    const Mesh open = read_mesh(test::shared_models_dir() / model["file"].get<std::string>());
    const auto r = fill_holes(open);
    expect_closed_and_clean(open, r);
    EXPECT_EQ(r.boundary_loops, model["boundary_loops"].get<Index>());
    Index total = 0;
    for (Index n : r.loop_lengths) total += n;
    EXPECT_EQ(total, model["boundary_edges"].get<Index>());
    EXPECT_GT(r.min_hole_angle_deg, 1.0);
    ++checked;
  }
  EXPECT_EQ(checked, 5);
}

}  // namespace
}  // namespace globe
