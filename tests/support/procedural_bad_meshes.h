// Procedural closed genus-0 meshes with the bad triangles real scans have (issue 6): needles and
// caps with angles down to 0.01°, near-zero-area faces, near-duplicate vertices, many valence-3
// vertices and a vertex of valence 100+. Each starts from a clean icosphere (or uv sphere) and
// applies local edge/face splits, so the result is always a closed, consistently oriented
// 2-manifold. Used by the robustness tests of the spherical parametrization; link globe_mesh to use
// them.
#pragma once

#include <functional>

#include "globe/mesh/mesh.h"

namespace globe::test {

/// Splits edge (a, b) at a + t·(b − a); both faces of the edge are split in two. Precondition:
/// (a, b) is an interior edge of a closed mesh. Returns the new vertex.
Index split_edge(Mesh& mesh, Index a, Index b, double t);
/// Splits face f at the point with barycentric coordinates (wa, wb, wc) (summing to 1) into three
/// faces. Returns the new vertex.
Index split_face(Mesh& mesh, Index f, double wa, double wb, double wc);
/// Smallest interior angle over all faces, in degrees.
double smallest_angle_deg(const Mesh& mesh);
/// `in` without the faces for which `drop(face centroid, face)` is true; vertices renumbered in
/// order of first use (none unreferenced), so holes appear where faces were dropped.
Mesh remove_faces(const Mesh& in, const std::function<bool(const Vec3&, const Face&)>& drop);
/// Icosphere(levels) without the faces for which `cut(direction of the face's centroid)` is true:
/// a mesh with holes, vertices renumbered in order of first use (none unreferenced).
Mesh icosphere_with_holes(int levels, const std::function<bool(const Vec3&)>& cut);

/// Icosphere(levels) with `count` edges split so close to one end that the two new triangles
/// across it are needles whose smallest angle is `min_angle_deg` (degrees, e.g. 0.01).
Mesh needle_mesh(double min_angle_deg, int count = 8, int levels = 2);
/// Icosphere(levels) with `count` faces split at a point next to the midpoint of an edge, making
/// cap triangles (one angle near 180°) whose smallest angle is `min_angle_deg`.
Mesh cap_mesh(double min_angle_deg, int count = 8, int levels = 2);
/// Icosphere(levels) with `count` faces split at a point at relative distance `relative_distance`
/// (times the face's longest edge) from one corner: near-duplicate vertices and near-zero-area
/// faces.
Mesh near_duplicate_mesh(double relative_distance = 1e-9, int count = 8, int levels = 2);
/// Icosphere(levels) with `count` faces split at their centroid: `count` vertices of valence 3.
Mesh valence3_mesh(int count = 40, int levels = 2);
/// Latitude–longitude sphere whose two poles have valence `valence` (≥ 100 for the case).
Mesh high_valence_mesh(int valence = 128, int rings = 12);
/// All of the above on one icosphere(3): needles and caps at `min_angle_deg`, near-duplicates,
/// valence-3 vertices, plus one vertex of valence `valence` made by splitting a face and then the
/// edges around it.
Mesh sliver_soup_mesh(double min_angle_deg = 0.01, int valence = 120);

}  // namespace globe::test
