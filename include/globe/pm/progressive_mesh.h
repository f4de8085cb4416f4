// Progressive mesh (Hoppe 1996) as the coarse-to-fine backbone of the spherical parametrization
// (paper §3.5): the input is simplified by half-edge collapses down to a tetrahedron, and the
// recorded vertex splits rebuild it exactly. Each Vsplit holds what vertex insertion on the sphere
// needs: the vertex that splits and the two ring vertices that bound the two new faces; the new
// vertex's 1-ring then forms the spherical polygon whose kernel it is placed in.
//
// Numbering (the "PM order"): base vertices are 0..3, vsplit i creates vertex 4 + i; base faces are
// 0..3, vsplit i creates faces 4 + 2i (left) and 4 + 2i + 1 (right). vertex_to_input /
// face_to_input map PM numbering back to the input's, so a full expansion reproduces the input face
// list exactly (same face order, same corner order).
//
// Half-edge collapses keep vertex positions unchanged: the mesh at every level is made of input
// vertices at their input positions. (With target_vertices = n > 4 the base has n vertices and
// 2n - 4 faces and the numbering starts at n instead of 4; the pipeline always uses 4.)
//
// Construction (build_progressive_mesh), in pseudocode:
//   validate: closed, edge- and vertex-manifold, consistently oriented, connected, V - E + F = 2
//   every vertex u gets its cheapest legal half-edge collapse u -> v (a neighbour) in a binary heap
//   while #V > target: pop u (skip stale entries); re-check legality and cost; collapse u into v;
//     recompute the best collapse of v and of every neighbour of v
//   legality: link condition (the only common neighbours of u and v are vl and vr), vl and vr keep
//     valence >= 3, and (geometric modes) no changed face turns its normal by more than a threshold
//     or becomes a sliver; when the heap runs dry the tests are relaxed, then dropped (topology
//     only), so every closed genus-0 mesh reaches exactly a tetrahedron.
//   cost (scale-free, coordinates divided by the bbox diagonal): quadric error Q_u + Q_v at v
//     (area-weighted face planes) + shape_weight * |uv|^4 * (1 / q_min - 1), q_min the worst
//     aspect ratio q = 4 sqrt(3) area / (sum of squared edges) among the faces the collapse
//     changes.
#pragma once

#include <span>
#include <vector>

#include "globe/core/progress.h"
#include "globe/mesh/mesh.h"

namespace globe {

/// One vertex split vs -> (vs, vt) with vt = n_base_vertices() + (index of this record) (= 4 + i).
/// Before the split, vl and vr are neighbours of vs. In the CCW order of faces around vs, the faces
/// from the edge (vs, vr) to the edge (vs, vl) (the side vt appears on) are transferred from vs to
/// vt, and the two new faces are left = (vs, vt, vl) and right = (vt, vs, vr), both CCW.
struct Vsplit {
  Index vs = -1;                 ///< existing vertex (PM numbering) that is split
  Index vl = -1;                 ///< ring vertex of the new left face (vs, vt, vl)
  Index vr = -1;                 ///< ring vertex of the new right face (vt, vs, vr)
  Vec3 position = Vec3::Zero();  ///< position of the new vertex vt (its input position)
};

struct ProgressiveMesh {
  /// Base mesh: 4 vertices and 4 faces in PM numbering (a tetrahedron), with attributes if the
  /// input had them.
  Mesh base;
  /// Vertex splits in refinement order.
  std::vector<Vsplit> vsplits;
  /// Per-vertex attributes of the vertices created by vsplits (each empty or #vsplits entries,
  /// matching which attributes the input had).
  std::vector<Vec3> vsplit_normals;
  std::vector<Vec3f> vsplit_colors;
  std::vector<Vec2> vsplit_texcoords;
  /// Either empty (input had no hole flags) or #F entries in PM face numbering: 1 marks a face
  /// that the input flagged in Mesh::hole_faces.
  std::vector<std::uint8_t> hole_faces;
  /// #V: PM vertex id -> input vertex id.
  std::vector<Index> vertex_to_input;
  /// #F: PM face id -> input face id.
  std::vector<Index> face_to_input;
  /// #F: number of left rotations (0..2) of the fully refined PM face's corners that yields the
  /// input face's corner order.
  std::vector<std::uint8_t> face_rotation;

  Index n_base_vertices() const { return base.n_vertices(); }
  Index n_vertices() const { return base.n_vertices() + static_cast<Index>(vsplits.size()); }
  Index n_faces() const { return base.n_faces() + 2 * static_cast<Index>(vsplits.size()); }
  /// Number of vsplits.
  Index n_vsplits() const { return static_cast<Index>(vsplits.size()); }
};

struct ProgressiveMeshOptions {
  /// Weight of the triangle-shape penalty against the quadric error (both are scale-free after
  /// normalization by the bounding-box diagonal). Larger favours well-shaped triangles (§3.5).
  double shape_weight = 1.0;
  /// Stop simplifying at this many vertices (4 = a tetrahedron, what §3.5 needs); must be >= 4.
  Index target_vertices = 4;
  /// Fold-over test (first, strict pass): a collapse is refused if any face it changes turns its
  /// normal by more than this many degrees. Range (0, 180).
  double max_normal_change_deg = 60.0;
  /// Sliver test (strict pass): a collapse is refused if a face it changes gets an aspect ratio
  /// q = 4 sqrt(3) area / (sum of squared edge lengths) below this (1 = equilateral). Range [0, 1).
  double min_triangle_quality = 0.05;
  /// When the strict pass runs out of legal collapses: a relaxed pass that only refuses normal
  /// turns above this many degrees and (near) zero-area faces, then a topology-only pass.
  double relaxed_max_normal_change_deg = 150.0;
  /// #V flags (or empty = none): vertices that survive simplification as long as the topology
  /// allows. A flagged vertex is never the one a collapse removes until only the topology-only
  /// pass is left, and then only after every unflagged vertex that can still go, so the flagged
  /// vertices are in every level down to about their own count (the base tetrahedron keeps 4 of
  /// them). Feature constraints (morph/features.h) move them at a coarse level.
  std::vector<std::uint8_t> protected_vertices = {};
};

struct ProgressiveMeshResult {
  ProgressiveMesh pm;
  double seconds = 0.0;
  Index n_collapses = 0;
  Index n_rejected_collapses = 0;  ///< candidate collapses refused for topology or fold-over
  Index n_relaxed_collapses = 0;   ///< collapses done in the relaxed geometric pass
  Index n_topology_collapses = 0;  ///< collapses done in the topology-only pass (near the base)
};

/// Simplifies a closed, genus-0, 2-manifold triangle mesh (#V >= 4, #F = 2 #V - 4, faces CCW) to a
/// tetrahedron by half-edge collapses and records the vertex splits. Attributes (normals, colors,
/// texcoords, hole flags) are carried. Deterministic (ties broken by vertex id; the initial costs
/// are computed on all cores, the collapses on one: the same result for any thread count). Throws
/// globe::Error(InvalidInput) naming the problem if the mesh is not a closed, connected,
/// consistently oriented genus-0 manifold or the options are out of range; "cancelled" if
/// `progress` returns false.
ProgressiveMeshResult build_progressive_mesh(const Mesh& mesh,
                                             const ProgressiveMeshOptions& options = {},
                                             const Progress& progress = {});

/// Steps through a ProgressiveMesh one vsplit at a time (forward and backward) and exposes the
/// current connectivity cheaply. The current mesh always has vertices 0..n_vertices()-1 and
/// faces 0..n_faces()-1 in PM numbering.
class PmRefiner {
 public:
  explicit PmRefiner(const ProgressiveMesh& pm);

  Index n_vertices() const { return n_vertices_; }
  Index n_faces() const { return 2 * n_vertices_ - 4; }
  /// Number of vsplits applied so far.
  Index n_applied() const { return n_vertices_ - pm_->n_base_vertices(); }

  /// Applies the next vsplit; returns false (and does nothing) if all are applied. Cost
  /// O(valence^2). Throws globe::Error(InvalidInput) if the record is inconsistent with the
  /// current mesh (a corrupt ProgressiveMesh).
  bool refine();
  /// Undoes the last vsplit; returns false at the base mesh.
  bool coarsen();
  /// Refines or coarsens until the mesh has `n_vertices` vertices (clamped to the valid range).
  void set_n_vertices(Index n_vertices);

  /// The current faces, PM numbering; only the first n_faces() entries are valid.
  const std::vector<Face>& faces() const { return faces_; }
  /// Faces incident to vertex v (unordered).
  std::span<const Index> vertex_faces(Index v) const { return vertex_faces_[v]; }
  /// Neighbours of v in CCW order (seen from outside).
  std::vector<Index> ring(Index v) const;
  /// Position of PM vertex v (any v < pm.n_vertices(), also ones not yet created).
  const Vec3& position(Index v) const;
  /// The progressive mesh being stepped through.
  const ProgressiveMesh& progressive_mesh() const { return *pm_; }
  /// The current mesh (positions and attributes in PM numbering).
  Mesh mesh() const;

 private:
  const ProgressiveMesh* pm_;
  Index n_vertices_ = 0;
  std::vector<Face> faces_;
  std::vector<std::vector<Index>> vertex_faces_;
};

/// The mesh after refining to `n_vertices` (default -1: all; clamped to [n_base_vertices,
/// n_vertices]). The full expansion is returned in the input's vertex and face order (and corner
/// order); partial ones in PM numbering.
Mesh expand_progressive_mesh(const ProgressiveMesh& pm, Index n_vertices = -1);

/// Checks the internal consistency of `pm` (array sizes, index ranges, permutations, and a full
/// replay of every vsplit); throws globe::Error(InvalidInput) describing the first problem.
void validate_progressive_mesh(const ProgressiveMesh& pm);

}  // namespace globe
