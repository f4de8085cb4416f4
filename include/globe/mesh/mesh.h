// The core mesh type of globe: a compact indexed triangle mesh (flat arrays) with optional
// per-vertex attributes carried through the pipeline (normals, colors, texture coordinates) and an
// optional per-face "hole" flag for faces added to close boundaries (paper §5, the David).
// Algorithms that need adjacency build a Connectivity (mesh/connectivity.h) on top of it; hot loops
// read these arrays directly.
#pragma once

#include <string>
#include <vector>

#include "globe/core/types.h"

namespace globe {

struct Mesh {
  std::vector<Vec3> positions;  ///< #V vertex positions
  std::vector<Face> faces;      ///< #F triangles, vertex indices in [0, #V), CCW seen from outside

  // Optional per-vertex attributes: each is either empty or has exactly #V entries.
  std::vector<Vec3> normals;    ///< #V unit normals (empty if the file had none)
  std::vector<Vec3f> colors;    ///< #V RGB in [0, 1]
  std::vector<Vec2> texcoords;  ///< #V texture coordinates

  /// Either empty or #F entries; 1 marks a face added to close a hole (its stretch is down-weighted
  /// and remeshing ignores samples that land in it).
  std::vector<std::uint8_t> hole_faces;

  std::string name;  ///< file name or description, used in error messages

  Index n_vertices() const { return static_cast<Index>(positions.size()); }
  Index n_faces() const { return static_cast<Index>(faces.size()); }
  bool has_normals() const { return !normals.empty(); }
  bool has_colors() const { return !colors.empty(); }
  bool has_texcoords() const { return !texcoords.empty(); }
  bool is_hole_face(Index f) const { return !hole_faces.empty() && hole_faces[f] != 0; }
};

/// Area of face f (0 for degenerate faces).
double face_area(const Mesh& mesh, Index f);
/// Sum of face areas.
double surface_area(const Mesh& mesh);
/// Length of the bounding-box diagonal (0 for an empty mesh).
double bbox_diagonal(const Mesh& mesh);
/// Centre of the bounding box of all vertices (0 for an empty mesh).
Vec3 bbox_center(const Mesh& mesh);
/// Σ over faces of det[a − o, b − o, c − o] / 6 with o = bbox_center(mesh): the enclosed volume of
/// a closed mesh (> 0 if its faces face outward). Taken about the box centre, not the origin, so
/// that a model far from the origin (translated by 1e6) gets the sign of its own shape, not of
/// the rounding noise of its position.
double signed_volume(const Mesh& mesh);

}  // namespace globe
