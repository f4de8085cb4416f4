// Procedural meshes: the domain polyhedra (tetrahedron, octahedron, cube), subdivided spheres for
// tests and for stretch-optimized domain maps, and non-genus-0 / open shapes for rejection tests.
// All closed shapes are outward (CCW) oriented and centred at the origin.
#pragma once

#include "globe/mesh/mesh.h"

namespace globe::shapes {

/// Regular tetrahedron inscribed in the unit sphere (4 vertices, 4 faces).
Mesh tetrahedron();
/// Regular octahedron with vertices at ±x, ±y, ±z (6 vertices, 8 faces).
Mesh octahedron();
/// Cube [-1,1]^3 scaled to the unit sphere, each face split into 2 triangles (8 vertices, 12
/// faces).
Mesh cube();
/// Regular icosahedron inscribed in the unit sphere (12 vertices, 20 faces).
Mesh icosahedron();
/// Icosahedron 1-to-4 subdivided `levels` times, vertices projected to the unit sphere
/// (10·4^levels + 2 vertices).
Mesh icosphere(int levels);
/// Latitude-longitude sphere with `rings` ≥ 2 rings and `segments` ≥ 3 segments (has poles with
/// valence `segments`, useful as a high-valence fixture).
Mesh uv_sphere(int rings, int segments);
/// Torus (genus 1) with major radius R, minor radius r.
Mesh torus(int major_segments, int minor_segments, double R = 1.0, double r = 0.3);
/// Open cone (one boundary loop of `segments` edges) for rejection tests.
Mesh open_cone(int segments);

}  // namespace globe::shapes
