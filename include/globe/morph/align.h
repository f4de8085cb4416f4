// Rigid alignment of two spherical parametrizations (for morphing, paper §6): a spherical map is
// only defined up to a rotation of S, and a morph between two models interpolates the surface
// points that share a sphere point, so the maps must first be turned to correspond. With both
// surfaces normalized (area-weighted centroid at 0, RMS radius 1), find the rotation R of S
// minimizing E(R) = min over Q mean over sphere samples s of |A(s) − Q B(R s)|², where Q is a
// rotation of space (Kabsch, exact for each R: models need not share an orientation in space;
// AlignOptions::rotate_surfaces = false keeps Q = I):
//   global search: E on a coarse sample set for a deterministic near-uniform set of rotations
//     (a super-Fibonacci spiral in the unit quaternions)
//   local refinement of the best few (distinct) rotations: Levenberg–Marquardt on
//     R = exp([ω]×) R₀ with the residual vector A(s_i) − B(R s_i) on the full sample set
// Then B's map s_B(v) becomes Rᵀ s_B(v) (rotate_sphere_points) and both maps correspond.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "globe/core/progress.h"
#include "globe/mesh/mesh.h"
#include "globe/sphere/locate.h"

namespace globe {

/// A parametrized surface as a function S → ℝ³, normalized: area-weighted centroid at the
/// origin and RMS distance (area-weighted, over face centroids) 1 from it.
class SphereMapSurface {
 public:
  /// `sphere_points`: #V unit vectors, an embedding of mesh.faces. Throws
  /// globe::Error(InvalidInput) for a size mismatch, a mesh without area or an invalid map.
  SphereMapSurface(const Mesh& mesh, std::span<const Vec3> sphere_points);
  SphereMapSurface(const SphereMapSurface&) = delete;
  SphereMapSurface& operator=(const SphereMapSurface&) = delete;
  /// The normalized surface point at the sphere point `s` (any non-zero vector).
  Vec3 at(const Vec3& s) const;
  Vec3 centroid() const { return centroid_; }  ///< of the input surface
  double scale() const { return scale_; }      ///< RMS radius of the input surface

 private:
  std::vector<Vec3> positions_;  // normalized
  std::vector<Vec3> sphere_;
  std::vector<Face> faces_;
  std::unique_ptr<SphereLocator> locator_;
  Vec3 centroid_ = Vec3::Zero();
  double scale_ = 1.0;
};

/// Area-weighted centroid of a surface and its RMS radius about it (over face centroids), the
/// normalization of SphereMapSurface. Throws globe::Error(InvalidInput) for a surface without area.
struct SurfaceNormalization {
  Vec3 centroid = Vec3::Zero();
  double scale = 1.0;
};
SurfaceNormalization surface_normalization(const Mesh& mesh);

struct AlignOptions {
  /// Also turn B in space: for every R the rotation Q minimizing the residual (Kabsch). False:
  /// Q = I, for models already posed alike.
  bool rotate_surfaces = true;
  int samples = 4096;           ///< sphere samples of the refined residual (Fibonacci set), ≥ 16
  int search_samples = 256;     ///< samples per rotation in the global search, ≥ 16
  int search_rotations = 4096;  ///< rotations of the global search (mean spacing ~0.18 rad), ≥ 1
  int candidates = 4;       ///< best distinct search rotations refined (and the identity), ≥ 1
  int max_iterations = 60;  ///< Levenberg–Marquardt iterations per candidate
};

struct AlignResult {
  /// R as a unit quaternion (w ≥ 0): the surface point of B at R s corresponds to A's at s.
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  /// Q as a unit quaternion (w ≥ 0): the normalized A(s) ≈ Q B(R s) (identity without
  /// rotate_surfaces).
  Eigen::Quaterniond surface_rotation = Eigen::Quaterniond::Identity();
  double residual = 0.0;           ///< E(R) on the refinement samples (normalized units²)
  double residual_identity = 0.0;  ///< E(I), the maps as they were
  double residual_search = 0.0;    ///< best E of the global search (its coarse samples)
  int evaluations = 0;             ///< E evaluations, search and refinement
  int iterations = 0;              ///< accepted refinement steps (all candidates)
  double seconds = 0.0;
};

/// `count` unit quaternions spread near-uniformly over SO(3) (a super-Fibonacci spiral; the same
/// for every call), w ≥ 0. Throws globe::Error(InvalidInput) if count < 1.
std::vector<Eigen::Quaterniond> uniform_rotations(int count);

/// `count` near-uniform unit vectors (Fibonacci spiral). Throws InvalidInput if count < 1.
std::vector<Vec3> fibonacci_sphere(int count);

/// Mean over `samples` of |a(s) − Q b(R s)|² for a given rotation Q of space.
double alignment_residual(const SphereMapSurface& a, const SphereMapSurface& b, const Mat3& R,
                          std::span<const Vec3> samples, const Mat3& Q = Mat3::Identity());

/// The rotation Q of space minimizing Σ |a(s) − Q b(R s)|² over `samples` (Kabsch; det Q = +1).
Mat3 best_surface_rotation(const SphereMapSurface& a, const SphereMapSurface& b, const Mat3& R,
                           std::span<const Vec3> samples);

/// The rotation of S that best aligns b to a (see the header comment); progress stage "align".
AlignResult align_sphere_maps(const SphereMapSurface& a, const SphereMapSurface& b,
                              const AlignOptions& options = {}, const Progress& progress = {});

/// Local refinement only, from `start` (used by align_sphere_maps and to polish a given one).
AlignResult refine_alignment(const SphereMapSurface& a, const SphereMapSurface& b,
                             const Eigen::Quaterniond& start, const AlignOptions& options = {});

/// Rᵀ s for every point: B's map after the alignment R (so that new_b(s) = b(R s)).
std::vector<Vec3> rotate_sphere_points(std::span<const Vec3> sphere_points,
                                       const Eigen::Quaterniond& rotation);

}  // namespace globe
