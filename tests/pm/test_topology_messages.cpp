// The progressive mesh's input check (on the mesh topology core, mesh/connectivity.h) names each
// way a mesh fails to be closed genus 0 with one exact line, on small meshes built here whose
// defect (and so the count and the first vertex named) is known by construction. The boundary
// loop finder of hole filling (mesh/holes.h) likewise.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "globe/core/error.h"
#include "globe/mesh/holes.h"
#include "globe/mesh/shapes.h"
#include "globe/pm/progressive_mesh.h"

namespace globe {
namespace {

std::string pm_error(const Mesh& mesh) {
  try {
    build_progressive_mesh(mesh);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::InvalidInput);
    return e.what();
  }
  return "no error";
}

std::string loops_error(const Mesh& mesh) {
  try {
    find_boundary_loops(mesh);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

Mesh named(Mesh m) {
  m.name = "t.obj";
  return m;
}

// Two tetrahedra; `shared` of the second's vertices are the first's (0: disjoint, 1: one vertex).
Mesh two_tetrahedra(int shared) {
  Mesh m = named(shapes::tetrahedron());
  const Mesh t = shapes::tetrahedron();
  auto map = [&](Index v) { return v < shared ? v : v + 4 - shared; };
  for (Index v = shared; v < 4; ++v) m.positions.push_back(t.positions[v] + Vec3(3, 0, 0));
  for (const Face& f : t.faces) m.faces.push_back({map(f[0]), map(f[1]), map(f[2])});
  return m;
}

TEST(TopologyMessages, ProgressiveMeshInputCheck) {
  const Mesh tet = named(shapes::tetrahedron());
  const Mesh oct = named(shapes::octahedron());
  Mesh m = tet;
  m.positions.resize(3);
  m.faces = {{0, 1, 2}};
  EXPECT_EQ(pm_error(m),
            "t.obj: 3 vertices and 1 faces: a closed genus-0 mesh needs at least a tetrahedron (4 "
            "and 4)");
  m = tet;
  m.positions[2].y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(pm_error(m), "t.obj: vertex 2 is NaN or Inf");
  m = tet;
  m.faces[1] = {0, 1, 9};
  EXPECT_EQ(pm_error(m), "t.obj: face 1 has vertex index 9 out of range [0, 4)");
  m = tet;
  m.faces[0] = {0, 0, 2};
  EXPECT_EQ(pm_error(m), "t.obj: face 0 repeats a vertex (degenerate face)");
  m = oct;
  m.positions.push_back(Vec3::Zero());
  EXPECT_EQ(pm_error(m), "t.obj: vertex 6 is not used by any face");
  // Face 3 reversed: its three edges each meet a neighbour going the same way (6 half-edges);
  // the first in face order is face 0's 4 -> 0.
  m = oct;
  m.faces[3] = {0, 3, 4};
  EXPECT_EQ(pm_error(m),
            "t.obj: 6 half-edges are non-manifold or inconsistently oriented (first at vertex 4); "
            "the progressive mesh needs an oriented 2-manifold");
  // A face twice: its three edges have three half-edges each.
  m = tet;
  m.faces.push_back(m.faces[1]);
  EXPECT_EQ(pm_error(m),
            "t.obj: 9 half-edges are non-manifold or inconsistently oriented (first at vertex 0); "
            "the progressive mesh needs an oriented 2-manifold");
  m = oct;
  m.faces.pop_back();
  EXPECT_EQ(pm_error(m),
            "t.obj: 3 boundary edges: the progressive mesh needs a closed mesh (fill the holes "
            "first)");
  EXPECT_EQ(pm_error(two_tetrahedra(1)),
            "t.obj: vertex 0 is non-manifold (its faces form several fans); split it first");
  EXPECT_EQ(pm_error(two_tetrahedra(0)),
            "t.obj: 2 connected components: the progressive mesh needs one (keep the largest)");
  EXPECT_EQ(pm_error(named(shapes::torus(8, 6))),
            "t.obj: genus 1: spherical parametrization needs genus 0");
  m = oct;
  m.name.clear();
  m.faces.pop_back();
  EXPECT_EQ(pm_error(m),
            "mesh: 3 boundary edges: the progressive mesh needs a closed mesh (fill the holes "
            "first)");
}

TEST(TopologyMessages, BoundaryLoopFinder) {
  Mesh m = named(shapes::octahedron());
  m.faces.pop_back();  // hole 0-3-5
  m.faces.push_back(m.faces[0]);
  EXPECT_EQ(loops_error(m),
            "t.obj: 3 non-manifold edges (used by more than two faces, e.g. edge 0-2); repair the "
            "mesh before filling holes");
  m = named(shapes::octahedron());
  m.faces.pop_back();
  m.faces[3] = {0, 3, 4};  // 3-4 and 0-4 now run the same way as their neighbours'
  EXPECT_EQ(loops_error(m),
            "t.obj: 2 edges traversed twice in the same direction (e.g. edge 0-4): faces are not "
            "consistently oriented; orient the mesh first");
  m = named(shapes::octahedron());
  m.faces[2] = {1, 9, 4};
  EXPECT_EQ(loops_error(m), "t.obj: face 2 has vertex index 9 outside [0, 6)");
  // The loop runs against the faces around it, as the cap that closes it will: face {0, 3, 5} is
  // gone, so the loop is 0 -> 3 -> 5 (some rotation of it).
  m = named(shapes::octahedron());
  m.faces.pop_back();
  const auto loops = find_boundary_loops(m);
  ASSERT_EQ(loops.size(), 1u);
  ASSERT_EQ(loops[0].size(), 3u);
  const auto& l = loops[0];
  for (int k = 0; k < 3; ++k) {
    const Index a = l[k], b = l[(k + 1) % 3];
    EXPECT_TRUE((a == 0 && b == 3) || (a == 3 && b == 5) || (a == 5 && b == 0)) << a << " -> " << b;
  }
}

}  // namespace
}  // namespace globe
