// Closing the holes of an open genus-0 mesh so that it can be parametrized on the sphere
// (paper §5, the David of Figure 14): every boundary loop is triangulated, the added faces are
// appended after the input's faces and flagged in Mesh::hole_faces, whose stretch energy the
// spherical parametrization then scales by a small weight (kDefaultHoleWeight; the paper's
// "e.g. 1e-6" lets holes collapse into slits, see below) and whose samples the remesher marks
// invalid. The input's vertices and faces are never changed.
//
// Algorithm (per boundary loop, O(n log n) for a loop of n edges):
//   split the loop into simple cycles at repeated (pinched) vertices
//   ear clipping driven by a priority queue: an ear (p, i, q) is scored by its triangle shape
//     (4√3·area / Σ edge², 1 = equilateral) times its flatness against the two faces across
//     (p, i) and (i, q) ((1 + cos fold) / 2, so reflex ears and fold-backs score ~0); ears whose
//     diagonal (p, q) already is an edge (would make a non-manifold edge) or whose triangle is
//     degenerate are never clipped
//   if no ear is valid: fan the remaining polygon to one added vertex (centroid lifted off the
//     loop along its normal) — this always yields a manifold, non-degenerate cap
//   optional refinement (Liepa 2003): split hole triangles that are large compared to the edge
//     lengths at their corners at their centroid, and flip hole edges to Delaunay (opposite angles
//     sum < π), so long loops get well-shaped interior triangles instead of slivers
#pragma once

#include <vector>

#include "globe/core/progress.h"
#include "globe/mesh/mesh.h"

namespace globe {

/// Weight on the stretch energy of hole faces during spherical parametrization (paper §5:
/// "we reduce the energy computed on all hole faces by a constant factor (e.g. 10^-6)").
/// 3e-2, not the paper's example 1e-6: at 1e-6 the optimizer keeps the boundary's length but
/// folds the hole into a slit or a star of near-zero spherical area, the geometry image samples
/// both rims of the slit as neighbours and the remesh bridges the hole (demosthenes 72.8 dB, 2
/// remesh loops for 1 hole). Measured on the five with-holes models (docs/robustness.md): from
/// 3e-2 up every hole larger than a grid cell stays an open disk on the sphere (one remesh loop
/// per hole), PSNR at the default effort is 0–19 dB higher than at 1e-6, and the holes still
/// cost at most 2.3 % of the samples (weight 1, the cap's fair share: 5.6 %).
inline constexpr double kDefaultHoleWeight = 3e-2;

struct HoleFillOptions {
  /// Insert interior vertices into large hole triangles and flip to Delaunay (Liepa 2003), so long
  /// loops get well-shaped faces. Off: the caps use only the loop's own vertices (plus a fan vertex
  /// where ear clipping is impossible).
  bool refine = true;
  /// Density factor of the refinement (Liepa's α, > 1): a triangle is split when α·|c − v| exceeds
  /// the local edge length at its centroid c and at each corner v. Larger = fewer added vertices.
  double refine_density = 1.4142135623730951;
  /// Upper bound on the vertices added by refinement per loop, as a multiple of the loop's edge
  /// count (keeps huge holes from exploding; the cap geometry matters little, paper §5).
  double max_refine_vertices_per_edge = 4.0;
  /// A hole triangle counts as degenerate (never created) when its shape quality
  /// 4√3·area / Σ edge² is below this (≈ smallest angle in radians / √3 for needles).
  double min_shape = 1e-6;
};

/// One boundary loop of the input: vertex indices in order, such that consecutive pairs
/// (loop[k], loop[k+1 mod n]) are the edges the added hole faces traverse (opposite to the real
/// face along that edge), so the cap is consistently oriented with the mesh.
using BoundaryLoop = std::vector<Index>;

struct HoleFillResult {
  Mesh mesh;  ///< closed mesh: input vertices, then added ones; input faces, then hole faces
  Index boundary_loops = 0;         ///< number of (simple) boundary loops that were closed
  std::vector<Index> loop_lengths;  ///< edges per loop, in the order the loops were found
  Index hole_faces = 0;             ///< faces added (all flagged in mesh.hole_faces)
  Index added_vertices = 0;         ///< vertices added (fan and refinement vertices)
  Index fan_fallbacks = 0;          ///< loops (or loop remainders) closed by a fan to a new vertex
  double min_hole_angle_deg = 0;    ///< smallest interior angle among added faces (0 if none)
  double seconds = 0;               ///< wall-clock time of fill_holes
};

/// Boundary loops of `mesh` (see BoundaryLoop for their orientation), split into simple cycles at
/// pinched vertices; empty for a closed mesh. O(F log F).
/// Throws globe::Error(InvalidInput) for out-of-range or repeated face indices, an edge used by
/// more than two faces, or an edge traversed twice in the same direction (inconsistent
/// orientation) — naming the mesh, the count and one example edge.
std::vector<BoundaryLoop> find_boundary_loops(const Mesh& mesh);

/// Triangulates every boundary loop of `mesh` so the result is a closed, consistently oriented
/// 2-manifold with no degenerate hole face. Added vertices are appended after the input's vertices
/// and get averaged attributes (normals renormalized); added faces are appended after the input's
/// faces and flagged 1 in mesh.hole_faces (the input's own flags are kept). A closed input is
/// returned unchanged (with hole_faces sized #F). Deterministic. Same throws as
/// find_boundary_loops, plus InvalidInput("cancelled") if `progress` returns false.
HoleFillResult fill_holes(const Mesh& mesh, const HoleFillOptions& options = {},
                          const Progress& progress = {});

}  // namespace globe
