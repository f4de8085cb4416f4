// Orientation of the parametrization against the domain (beyond the paper, feeding Table 3): the
// sphere parametrization S → M is defined only up to a rotation, and the D → M stretch of the
// remesh (paper §5, Table 3) depends on how the domain's D → S map sits on it. optimize_orientation
// searches the rotation R (the remesh samples the parametrization s ↦ R s) that maximizes the
// D → M stretch efficiency, measured on a coarse tessellation of the same domain (octa n = 24:
// across rotations it tracks the efficiency at n = 128 up to a near-constant offset;
// docs/remesh.md).
//   for each start R0 (I, then orientation_starts' spread rotations): R = R0;
//     for h = initial_step, h/2, … ≥ final_step: repeat { for each axis k and sign ±:
//       try exp(±h [e_k]×) R, keep it if the efficiency rises } until no move helps;
//   return the best R over the starts.
#pragma once

#include <span>
#include <vector>

#include "globe/core/types.h"
#include "globe/domain/domain_map.h"
#include "globe/mesh/mesh.h"
#include "globe/sphere/locate.h"

namespace globe {

struct OrientOptions {
  /// Tessellation of the coarse grid the efficiency is measured on; 0 = about 2,300 unique
  /// samples (tetra 34, octa and flat-octa 24, cube 20).
  int n = 0;
  /// First and last rotation step of the pattern search, radians (0 < final_step ≤ initial_step).
  double initial_step = 0.25;
  double final_step = 0.008;
  /// Upper bound on efficiency evaluations per start (each costs one coarse sampling, ~1 ms on
  /// the bunny).
  int max_evaluations = 80;
  /// Starts of the search (1 ≤ starts ≤ 1000): the given frame, then orientation_starts(starts)'s
  /// spread rotations; each is searched and the best result is kept (the landscape has several
  /// local optima).
  int starts = 1;
};

struct OrientResult {
  Mat3 rotation = Mat3::Identity();  ///< R: the remesh samples the parametrization s ↦ R s
  double angle = 0.0;                ///< rotation angle of R, radians
  double efficiency_before = 0.0;    ///< coarse D → M efficiency with R = I
  double efficiency_after = 0.0;     ///< coarse D → M efficiency with R
  int n = 0;                         ///< the coarse tessellation used
  int evaluations = 0;               ///< efficiency evaluations made (all starts)
  int start = 0;                     ///< the start the best rotation was found from (0 = given)
  double seconds = 0.0;
};

/// `count` start rotations: the identity, then fixed pseudo-random rotations uniform over SO(3)
/// (Shoemake's method on a fixed splitmix64 stream; the same for every call). Throws
/// globe::Error(InvalidInput) if count < 1.
std::vector<Mat3> orientation_starts(int count);

/// The rotation R maximizing the coarse D → M stretch efficiency of `mesh` (#V positions),
/// parametrized by `sphere_points` (#V unit vectors, located through `locator`, built on the
/// same points and mesh.faces), remeshed over `map`'s domain with `map`. Deterministic. Throws
/// globe::Error(InvalidInput) for bad options or a parametrization of the wrong size.
OrientResult optimize_orientation(const Mesh& mesh, std::span<const Vec3> sphere_points,
                                  const SphereLocator& locator, const DomainMap& map,
                                  const OrientOptions& options = {});

}  // namespace globe
