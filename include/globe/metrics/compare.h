// Geometric accuracy between two surfaces, as Table 3 of Praun & Hoppe 2003 (§5) measures it:
// d_XY = root-mean-square over dense area-uniform samples of surface X of the exact distance to
// surface Y (point-to-triangle through an AABB tree, metrics/triangle_bvh.h),
// d = sqrt((d_AB^2 + d_BA^2) / 2) and PSNR = 20 log10(peak / d) with peak = bounding-box diagonal
// of A (the original).
// Samples are stratified per face by area with a per-face random stream, so results depend only on
// the seed, never on the thread count.
#pragma once

#include <cstdint>

#include "globe/core/progress.h"
#include "globe/mesh/mesh.h"
#include "globe/metrics/triangle_bvh.h"

namespace globe {

struct CompareOptions {
  /// Samples drawn on each surface (≥ 1). Face f receives its area share s_f of them as ⌈s_f⌉
  /// samples, the last one weighted by s_f − ⌊s_f⌋ (so the statistics are continuous in the
  /// geometry; at most #F samples more); 10^6 gives PSNR to about ±0.01 dB on Table 3 models
  /// (bunny vs its octa n = 128 remesh: ±0.01 dB over seeds, 0.03 dB lower mean at 10^5).
  std::int64_t samples = 1'000'000;
  /// Seed of the per-face random streams (same seed → same samples and same numbers).
  std::uint64_t seed = 1;
};

/// One-sided distance statistics from the samples of X to the surface Y.
struct SurfaceDistance {
  double rms = 0.0;          ///< sqrt(mean squared distance) over the samples
  double mean = 0.0;         ///< mean distance
  double max = 0.0;          ///< largest sampled distance (one-sided Hausdorff estimate)
  std::int64_t samples = 0;  ///< number of samples actually drawn on X (≤ options.samples + #F)
};

struct CompareResult {
  double rms_a_to_b = 0.0;     ///< d_AB: rms distance of samples of A to B
  double rms_b_to_a = 0.0;     ///< d_BA: rms distance of samples of B to A
  double rms_symmetric = 0.0;  ///< d = sqrt((d_AB^2 + d_BA^2) / 2)
  double hausdorff = 0.0;      ///< max over both directions of the sampled distances
  double hausdorff_a_to_b = 0.0;
  double hausdorff_b_to_a = 0.0;
  double mean_a_to_b = 0.0;
  double mean_b_to_a = 0.0;
  double bbox_diagonal = 0.0;  ///< bounding-box diagonal of A (the PSNR peak)
  double psnr_db = 0.0;        ///< 20 log10(bbox_diagonal / d); +infinity when d == 0
  std::int64_t samples = 0;    ///< samples per side (as requested)
  double seconds = 0.0;        ///< wall-clock time
};

/// Samples X and measures the exact Euclidean distance of each sample to the triangles of Y.
/// Faces of X with zero area receive no samples. Throws globe::Error(InvalidInput) when X or Y has
/// no face of positive area, a face index is out of range, or options.samples < 1.
SurfaceDistance surface_distance(const Mesh& x, const Mesh& y, const CompareOptions& options = {},
                                 const Progress& progress = {});

/// Both one-sided distances, their symmetric combination, Hausdorff and PSNR of A (the original)
/// against B (e.g. the remesh). Throws like surface_distance.
CompareResult compare_meshes(const Mesh& a, const Mesh& b, const CompareOptions& options = {},
                             const Progress& progress = {});

/// The closest-point tree compare_meshes builds over `mesh`, for building it ahead of time.
/// Throws globe::Error(InvalidInput) with compare's messages: a face index out of range, or no
/// face of positive area.
TriangleBvh compare_tree(const Mesh& mesh);

/// The same with A's closest-point tree built beforehand (compare_tree(a), e.g. while other work
/// ran): identical results. Throws like compare_meshes.
CompareResult compare_meshes(const Mesh& a, const TriangleBvh& tree_a, const Mesh& b,
                             const CompareOptions& options = {}, const Progress& progress = {});

}  // namespace globe
