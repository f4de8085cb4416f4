// Orientation of the parametrization against the domain (beyond the paper, feeding Table 3): the
// sphere parametrization S → M is defined only up to a rotation, and the D → M stretch of the
// remesh (paper §5, Table 3) depends on how the domain's D → S map sits on it. optimize_orientation
// searches the rotation R (the remesh samples the parametrization s ↦ R s) that maximizes the
// D → M stretch efficiency, measured on a coarse tessellation of the same domain (octa n = 24:
// across rotations it tracks the efficiency at n = 128 up to a near-constant offset;
// docs/remesh.md).
//   R = I; for h = initial_step, h/2, … ≥ final_step: repeat { for each axis k and sign ±:
//     try exp(±h [e_k]×) R, keep it if the efficiency rises } until no move helps.
#pragma once

#include <span>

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
  /// Upper bound on efficiency evaluations (each costs one coarse sampling, ~1 ms on the bunny).
  int max_evaluations = 80;
};

struct OrientResult {
  Mat3 rotation = Mat3::Identity();  ///< R: the remesh samples the parametrization s ↦ R s
  double angle = 0.0;                ///< rotation angle of R, radians
  double efficiency_before = 0.0;    ///< coarse D → M efficiency with R = I
  double efficiency_after = 0.0;     ///< coarse D → M efficiency with R
  int n = 0;                         ///< the coarse tessellation used
  int evaluations = 0;               ///< efficiency evaluations made
  double seconds = 0.0;
};

/// The rotation R maximizing the coarse D → M stretch efficiency of `mesh` (#V positions),
/// parametrized by `sphere_points` (#V unit vectors, located through `locator`, built on the
/// same points and mesh.faces), remeshed over `map`'s domain with `map`. Deterministic. Throws
/// globe::Error(InvalidInput) for bad options or a parametrization of the wrong size.
OrientResult optimize_orientation(const Mesh& mesh, std::span<const Vec3> sphere_points,
                                  const SphereLocator& locator, const DomainMap& map,
                                  const OrientOptions& options = {});

}  // namespace globe
