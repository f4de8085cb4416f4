// analyze_mesh and build_connectivity on procedural shapes of every topology class, on hand-made
// defects (pinch, non-manifold edge, duplicates, degenerate faces, flipped face) and on every
// shared model against manifest.json.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "globe/mesh/analysis.h"
#include "globe/mesh/connectivity.h"
#include "globe/mesh/io.h"
#include "globe/mesh/shapes.h"
#include "support/fixtures.h"

namespace globe {
namespace {

/// Appends `b` to `a` as a separate component.
Mesh merged(const Mesh& a, const Mesh& b, Vec3 offset = Vec3(5, 0, 0)) {
  Mesh m = a;
  const Index n = a.n_vertices();
  for (const Vec3& p : b.positions) m.positions.push_back(p + offset);
  for (Face f : b.faces) m.faces.push_back({f[0] + n, f[1] + n, f[2] + n});
  return m;
}

/// Two tetrahedra sharing one vertex (a pinch): closed, edge-manifold, vertex non-manifold.
Mesh pinched_tetrahedra() {
  Mesh a = shapes::tetrahedron();
  Mesh m = merged(a, a, Vec3(2, 0, 0));
  // Move the second copy so its vertex 4 coincides with vertex 0, then reuse index 0.
  const Vec3 shift = m.positions[0] - m.positions[4];
  for (Index v = 4; v < 8; ++v) m.positions[v] += shift;
  for (Index f = 4; f < 8; ++f)
    for (Index& v : m.faces[f])
      if (v == 4) v = 0;
  m.positions.erase(m.positions.begin() + 4);
  for (Index f = 4; f < 8; ++f)
    for (Index& v : m.faces[f])
      if (v > 4) --v;
  return m;
}

TEST(Analysis, ClosedGenus0Shapes) {
  for (const Mesh& m : {shapes::tetrahedron(), shapes::octahedron(), shapes::cube(),
                        shapes::icosphere(3), shapes::uv_sphere(8, 12)}) {
    SCOPED_TRACE(m.name);
    MeshInfo info = analyze_mesh(m);
    EXPECT_EQ(info.vertices, m.n_vertices());
    EXPECT_EQ(info.faces, m.n_faces());
    EXPECT_EQ(info.edges, 3 * m.n_faces() / 2);
    EXPECT_EQ(info.components, 1);
    EXPECT_EQ(info.boundary_loops, 0);
    EXPECT_EQ(info.euler_characteristic, 2);
    ASSERT_TRUE(info.genus.has_value());
    EXPECT_EQ(*info.genus, 0);
    EXPECT_TRUE(info.consistently_oriented);
    EXPECT_TRUE(info.is_closed_genus0());
    EXPECT_GT(info.signed_volume, 0.0);
    EXPECT_GT(info.min_angle_deg, 10.0);
  }
  MeshInfo ico = analyze_mesh(shapes::icosahedron());
  EXPECT_NEAR(ico.min_angle_deg, 60.0, 1e-9);
}

TEST(Analysis, TorusHasGenusOne) {
  MeshInfo info = analyze_mesh(shapes::torus(16, 8));
  EXPECT_EQ(info.euler_characteristic, 0);
  ASSERT_TRUE(info.genus.has_value());
  EXPECT_EQ(*info.genus, 1);
  EXPECT_FALSE(info.is_closed_genus0());
}

TEST(Analysis, OpenConeHasOneBoundaryLoop) {
  MeshInfo info = analyze_mesh(shapes::open_cone(10));
  EXPECT_EQ(info.boundary_loops, 1);
  ASSERT_EQ(info.boundary_loop_lengths.size(), 1u);
  EXPECT_EQ(info.boundary_loop_lengths[0], 10);
  EXPECT_EQ(info.boundary_edges, 10);
  ASSERT_TRUE(info.genus.has_value());
  EXPECT_EQ(*info.genus, 0);
  Connectivity c = build_connectivity(shapes::open_cone(10));
  ASSERT_EQ(c.boundary_loops.size(), 1u);
  EXPECT_EQ(c.boundary_loops[0].size(), 10u);
}

TEST(Analysis, TwoComponents) {
  MeshInfo info = analyze_mesh(merged(shapes::icosphere(1), shapes::cube()));
  EXPECT_EQ(info.components, 2);
  EXPECT_EQ(info.component_sizes, (std::vector<Index>{80, 12}));
  EXPECT_FALSE(info.genus.has_value());
  EXPECT_EQ(info.euler_characteristic, 4);
}

TEST(Analysis, PinchedVertex) {
  Mesh m = pinched_tetrahedra();
  MeshInfo info = analyze_mesh(m);
  EXPECT_EQ(info.vertices, 7);
  EXPECT_EQ(info.components, 2);  // edge-connected components: the pinch joins no edge
  EXPECT_EQ(info.non_manifold_edges, 0);
  EXPECT_EQ(info.non_manifold_vertices, 1);
  EXPECT_EQ(info.non_manifold_vertex_ids, (std::vector<Index>{0}));
  EXPECT_FALSE(info.genus.has_value());
}

TEST(Analysis, NonManifoldEdgeDuplicateDegenerateUnreferencedFlipped) {
  Mesh m = shapes::tetrahedron();
  m.positions.push_back(Vec3(3, 3, 3));  // 4: fin apex
  m.positions.push_back(Vec3(9, 9, 9));  // 5: unreferenced
  const Face f0 = m.faces[0];
  m.faces.push_back({f0[0], f0[1], 4});  // third face on edge f0[0]-f0[1]
  MeshInfo fin = analyze_mesh(m);
  EXPECT_EQ(fin.non_manifold_edges, 1);
  EXPECT_EQ(fin.unreferenced_vertices, 1);
  EXPECT_EQ(fin.referenced_vertices, 5);
  EXPECT_FALSE(fin.genus.has_value());

  Mesh d = shapes::cube();
  d.faces.push_back(d.faces[3]);
  d.faces.push_back({0, 0, 1});
  MeshInfo dup = analyze_mesh(d);
  EXPECT_EQ(dup.duplicate_faces, 1);
  EXPECT_EQ(dup.repeated_index_faces, 1);
  EXPECT_EQ(dup.degenerate_faces, 1);

  Mesh z = shapes::octahedron();
  z.positions[4] = Vec3(0.5, 0.5, 0);  // on the segment between vertex 0 (1,0,0) and 2 (0,1,0)
  MeshInfo zero = analyze_mesh(z);
  EXPECT_EQ(zero.zero_area_faces, 1);  // face {0, 2, 4}
  EXPECT_EQ(zero.degenerate_faces, 1);

  Mesh f = shapes::icosahedron();
  std::swap(f.faces[5][0], f.faces[5][1]);
  EXPECT_FALSE(analyze_mesh(f).consistently_oriented);
}

TEST(Connectivity, HalfedgesAndAdjacency) {
  Mesh m = shapes::icosphere(2);
  Connectivity c = build_connectivity(m);
  ASSERT_EQ(c.opposite.size(), 3 * m.faces.size());
  for (Index h = 0; h < 3 * m.n_faces(); ++h) {
    const Index o = c.opposite[h];
    ASSERT_GE(o, 0);
    EXPECT_EQ(c.opposite[o], h);
    EXPECT_EQ(Connectivity::from(m, o), Connectivity::to(m, h));
    EXPECT_EQ(Connectivity::to(m, o), Connectivity::from(m, h));
    EXPECT_EQ(c.halfedge_edge[h], c.halfedge_edge[o]);
    EXPECT_EQ(Connectivity::next(Connectivity::next(Connectivity::next(h))), h);
  }
  for (Index v = 0; v < m.n_vertices(); ++v) {
    EXPECT_EQ(Connectivity::from(m, c.vertex_halfedge[v]), v);
    // Valence from the CSR equals the number of faces around a closed-manifold vertex.
    EXPECT_EQ(c.valence(v), c.vf_offsets[v + 1] - c.vf_offsets[v]);
    EXPECT_TRUE(std::is_sorted(c.vv_vertices.begin() + c.vv_offsets[v],
                               c.vv_vertices.begin() + c.vv_offsets[v + 1]));
    // Rotating around v with opposite/next returns to the start after valence steps.
    Index h = c.vertex_halfedge[v], steps = 0;
    do {
      h = Connectivity::next(c.opposite[h]);
      ++steps;
    } while (h != c.vertex_halfedge[v] && steps < 100);
    EXPECT_EQ(steps, c.valence(v));
  }
}

TEST(Analysis, EverySharedModelMatchesManifest) {
  GLOBE_REQUIRE_SHARED_MODELS();
  std::ifstream in(test::shared_models_dir() / "manifest.json");
  nlohmann::json manifest = nlohmann::json::parse(in);
  int checked = 0;
  for (const auto& model : manifest["models"]) {
    const std::string file = model["file"];
    SCOPED_TRACE(file);
    MeshInfo info = analyze_mesh(read_mesh(test::shared_models_dir() / file));
    EXPECT_EQ(info.vertices, model["V"].get<int>());
    EXPECT_EQ(info.faces, model["F"].get<int>());
    EXPECT_EQ(info.edges, model["E"].get<int>());
    EXPECT_EQ(info.components, model["components"].get<int>());
    EXPECT_EQ(info.boundary_loops, model["boundary_loops"].get<int>());
    EXPECT_EQ(info.boundary_edges, model["boundary_edges"].get<int>());
    EXPECT_EQ(info.euler_characteristic, model["euler_characteristic"].get<int>());
    if (model["genus"].is_null()) {
      EXPECT_FALSE(info.genus.has_value());
    } else {
      ASSERT_TRUE(info.genus.has_value());
      EXPECT_EQ(*info.genus, model["genus"].get<int>());
    }
    EXPECT_EQ(info.non_manifold_edges, model["nonmanifold_edges"].get<int>());
    EXPECT_EQ(info.non_manifold_vertices, model["nonmanifold_vertices"].get<int>());
    EXPECT_EQ(info.duplicate_faces, model["duplicate_faces"].get<int>());
    EXPECT_EQ(info.repeated_index_faces, model["degenerate_faces"].get<int>());
    EXPECT_EQ(info.zero_area_faces, model["zero_area_faces"].get<int>());
    EXPECT_EQ(info.coincident_vertices, model["coincident_vertex_positions"].get<int>());
    EXPECT_EQ(info.consistently_oriented, model["orientation_consistent"].get<bool>());
    EXPECT_EQ(info.is_closed_genus0(), model["closed_genus0"].get<bool>());
    EXPECT_NEAR(info.bbox_diagonal, model["bbox_diagonal"].get<double>(),
                1e-9 * info.bbox_diagonal);
    EXPECT_NEAR(info.area, model["surface_area"].get<double>(), 1e-9 * info.area);
    EXPECT_NEAR(info.min_angle_deg, model["min_angle_deg"].get<double>(), 1e-6);
    EXPECT_EQ(info.faces_min_angle_below_1deg, model["faces_min_angle_below_1deg"].get<int>());
    ++checked;
  }
  EXPECT_EQ(checked, 27);
}

}  // namespace
}  // namespace globe
