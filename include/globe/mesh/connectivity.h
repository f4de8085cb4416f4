// The topology core: compact, read-only adjacency over a Mesh's face list (flat arrays, built once
// in O(F·log valence) by a counting sort on the smaller endpoint of each edge):
// implicit halfedges h = 3f + k (from faces[f][k] to faces[f][(k+1)%3]), an opposite array,
// undirected edges with their face counts, one outgoing halfedge per vertex, CSR vertex-face and
// vertex-vertex adjacency, and boundary loops. Works on any face list, including non-manifold and
// inconsistently oriented ones (then `opposite` is -1 on edges that do not have exactly 2 faces).
// Every topology check builds on it: analysis and validation (mesh/analysis.h, validate.h), the
// boundary loops of hole filling (mesh/holes.h), the progressive mesh's closed genus-0 check and
// its initial vertex-face lists (§3.5), and every later stage that walks the mesh.
#pragma once

#include <array>
#include <vector>

#include "globe/mesh/mesh.h"

namespace globe {

struct Connectivity {
  Index n_vertices = 0;
  Index n_faces = 0;

  /// #3F: opposite halfedge, or -1 if the edge has not exactly 2 incident halfedges (boundary,
  /// non-manifold) or the halfedge is a self-loop of a face with a repeated index. When the two
  /// faces are inconsistently oriented, from(opposite(h)) == from(h).
  std::vector<Index> opposite = {};
  /// #3F: undirected edge of each halfedge (-1 for self-loops).
  std::vector<Index> halfedge_edge = {};
  /// #E: edge endpoints (a < b), sorted lexicographically (deterministic edge ids).
  std::vector<std::array<Index, 2>> edges = {};
  /// #E: number of incident halfedges (1 = boundary, 2 = interior, > 2 = non-manifold).
  std::vector<Index> edge_face_count = {};
  /// #V: an outgoing halfedge of each vertex, a boundary one if the vertex has one (so that
  /// rotating around it with opposite/next visits its whole fan); -1 if unreferenced.
  std::vector<Index> vertex_halfedge = {};
  /// CSR vertex -> incident faces: faces of v are vf_faces[vf_offsets[v] .. vf_offsets[v+1]),
  /// in increasing face order; each face listed once per distinct vertex. #V+1 offsets.
  std::vector<Index> vf_offsets = {}, vf_faces = {};
  /// CSR vertex -> neighbour vertices (one per undirected edge), ascending. #V+1 offsets
  /// (empty without ConnectivityOptions::vertex_neighbours, and so is valence()).
  std::vector<Index> vv_offsets = {}, vv_vertices = {};
  /// Boundary loops as sequences of boundary halfedges (each `to` is the next one's `from`),
  /// in the order of their smallest halfedge. On non-manifold boundaries a walk picks the
  /// first unused continuation, so loops are well defined but not unique there.
  std::vector<std::vector<Index>> boundary_loops = {};

  Index n_edges() const { return static_cast<Index>(edges.size()); }
  static Index face(Index h) { return h / 3; }
  static Index next(Index h) { return h - h % 3 + (h % 3 + 1) % 3; }
  static Index prev(Index h) { return h - h % 3 + (h % 3 + 2) % 3; }
  /// Start vertex of halfedge h (needs the mesh the connectivity was built from).
  static Index from(const Mesh& m, Index h) { return m.faces[h / 3][h % 3]; }
  static Index to(const Mesh& m, Index h) { return m.faces[h / 3][(h % 3 + 1) % 3]; }
  bool is_boundary_halfedge(Index h) const {
    return halfedge_edge[h] >= 0 && edge_face_count[halfedge_edge[h]] == 1;
  }
  Index valence(Index v) const { return vv_offsets[v + 1] - vv_offsets[v]; }
};

/// What to build beyond the halfedges, edges, vertex halfedges and vertex-face lists (callers that
/// only check topology skip the rest).
struct ConnectivityOptions {
  bool vertex_neighbours = true;  ///< vv_offsets / vv_vertices
  bool boundary_loops = true;     ///< boundary_loops
};

/// Builds the connectivity of `mesh`. Throws InvalidInput if a face index is out of range.
Connectivity build_connectivity(const Mesh& mesh, const ConnectivityOptions& options = {});

}  // namespace globe
