// Progressive mesh (Hoppe 1996) as the coarse-to-fine backbone of the spherical parametrization
// (paper §3.5): the input is simplified by half-edge collapses down to a tetrahedron, and the
// recorded vertex splits rebuild it exactly. Each Vsplit holds what vertex insertion on the sphere
// needs: the vertex that splits and the two ring vertices that bound the two new faces; the new
// vertex's 1-ring then forms the spherical polygon whose kernel it is placed in.
//
// Numbering (the "PM order"): base vertices are 0..3, vsplit i creates vertex 4 + i; base faces are
// 0..3, vsplit i creates faces 4 + 2i (left) and 4 + 2i + 1 (right). vertex_to_input / face_to_input
// map PM numbering back to the input's, so a full expansion reproduces the input face list exactly
// (same face order, same corner order).
//
// Half-edge collapses keep vertex positions unchanged: the mesh at every level is made of input
// vertices at their input positions.
#pragma once

#include <span>
#include <vector>

#include "globe/core/progress.h"
#include "globe/mesh/mesh.h"

namespace globe {

/// One vertex split vs -> (vs, vt) with vt = 4 + (index of this record).
/// Before the split, vl and vr are neighbours of vs. In the CCW order of faces around vs, the faces
/// from the edge (vs, vr) to the edge (vs, vl) (the side vt appears on) are transferred from vs to vt,
/// and the two new faces are left = (vs, vt, vl) and right = (vt, vs, vr), both CCW.
struct Vsplit {
  Index vs = -1;  ///< existing vertex (PM numbering) that is split
  Index vl = -1;  ///< ring vertex of the new left face (vs, vt, vl)
  Index vr = -1;  ///< ring vertex of the new right face (vt, vs, vr)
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
};

struct ProgressiveMeshOptions {
  /// Weight of the triangle-shape penalty against the quadric error (both are scale-free after
  /// normalization by the bounding-box diagonal). Larger favours well-shaped triangles (§3.5).
  double shape_weight = 1.0;
  /// Stop simplifying at this many vertices (4 = a tetrahedron, what §3.5 needs).
  Index target_vertices = 4;
};

struct ProgressiveMeshResult {
  ProgressiveMesh pm;
  double seconds = 0.0;
  Index n_collapses = 0;
  Index n_rejected_collapses = 0;  ///< candidate collapses refused for topology or fold-over
};

/// Simplifies a closed, genus-0, 2-manifold triangle mesh to a tetrahedron by half-edge collapses.
/// Throws globe::Error(InvalidInput) if the mesh is not closed genus-0 manifold.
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

  /// Applies the next vsplit; returns false (and does nothing) if all are applied.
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
  /// Position of PM vertex v.
  const Vec3& position(Index v) const;
  /// The current mesh (positions and attributes in PM numbering).
  Mesh mesh() const;

 private:
  const ProgressiveMesh* pm_;
  Index n_vertices_ = 0;
  std::vector<Face> faces_;
  std::vector<std::vector<Index>> vertex_faces_;
};

/// The mesh after refining to `n_vertices` (default: all). The full expansion is returned in the
/// input's vertex and face order (and corner order); partial ones in PM numbering.
Mesh expand_progressive_mesh(const ProgressiveMesh& pm, Index n_vertices = -1);

}  // namespace globe
