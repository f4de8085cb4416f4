// Topology and quality report of a raw triangle list (what `globe info` prints): counts of
// components, boundary loops, non-manifold edges/vertices, duplicate and degenerate faces,
// orientation consistency, Euler characteristic and genus, size and triangle quality.
// Definitions follow ../shared/models/README.md exactly (see docs/mesh.md); the pipeline entry
// (mesh/validate.h) decides from this report whether §3's spherical parametrization can run.
#pragma once

#include <optional>
#include <vector>

#include "globe/mesh/connectivity.h"
#include "globe/mesh/mesh.h"

namespace globe {

struct MeshInfo {
  Index vertices = 0;             ///< vertices in the file (#V, referenced or not)
  Index referenced_vertices = 0;  ///< vertices used by at least one face
  Index faces = 0;                ///< #F
  Index edges = 0;                ///< undirected edges (distinct vertex pairs of face sides)
  Index components = 0;           ///< edge-connected face components
  std::vector<Index> component_sizes = {};  ///< faces per component, largest first
  Index boundary_edges = 0;                 ///< edges with exactly one face
  Index boundary_loops = 0;                 ///< connected components of the boundary-edge graph
  std::vector<Index> boundary_loop_lengths = {};  ///< edges per boundary loop, largest first
  Index non_manifold_edges = 0;                   ///< edges with more than two faces
  Index non_manifold_vertices = 0;  ///< vertices whose faces do not form one edge-connected fan
  std::vector<Index> non_manifold_vertex_ids = {};  ///< the first (up to 10) of them, ascending
  std::vector<Index> non_manifold_edge_vertex_ids = {};  ///< endpoints of the first (up to 5)
  Index duplicate_faces = 0;       ///< faces with the same vertex set as an earlier face
  Index degenerate_faces = 0;      ///< faces with a repeated index or zero area (union)
  Index repeated_index_faces = 0;  ///< faces with a repeated vertex index
  /// faces with distinct indices but (numerically) zero area: |e1 × e2| ≤ 1e-12 · longest edge²
  Index zero_area_faces = 0;
  Index unreferenced_vertices = 0;    ///< vertices used by no face
  Index coincident_vertices = 0;      ///< referenced vertices whose position repeats an earlier one
  bool consistently_oriented = true;  ///< every 2-face edge is traversed in opposite directions
  Index euler_characteristic = 0;     ///< referenced V − E + F
  /// From χ = 2 − 2g − b for one edge-connected, manifold component; empty (JSON null) when the
  /// mesh has several components, a non-manifold edge or vertex, or an odd 2 − χ − b.
  std::optional<int> genus = std::nullopt;
  double bbox_diagonal = 0.0;  ///< length of the bounding box diagonal (all vertices)
  double area = 0.0;           ///< total surface area
  double min_angle_deg = 0.0;  ///< smallest interior angle of non-degenerate faces (degrees)
  Index faces_min_angle_below_1deg = 0;  ///< faces with an angle < 1°
  double signed_volume = 0.0;  ///< Σ signed tetrahedron volumes (> 0: outward, if closed)
  double seconds = 0.0;        ///< time taken by analyze_mesh

  /// Closed genus-0 2-manifold: one component, no boundary, no non-manifold edge or vertex, no
  /// duplicate or degenerate face, χ = 2.
  bool is_closed_genus0() const;
};

/// Analyzes the raw face list (no repair). O(F·valence). Throws InvalidInput if a face index is
/// out of range.
MeshInfo analyze_mesh(const Mesh& mesh);

/// The same on `connectivity` = build_connectivity(mesh) (all parts) built by the caller, so a
/// caller that also walks the mesh builds its topology once.
MeshInfo analyze_mesh(const Mesh& mesh, const Connectivity& connectivity);

}  // namespace globe
