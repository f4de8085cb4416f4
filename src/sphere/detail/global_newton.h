// Internal: projected-Newton steps on all vertices at once (an addition to the paper's
// one-vertex-at-a-time relaxation, which converges slowly on smooth, low-frequency distortion).
// Per-face 6×6 Hessians of the stretch energy in tangent coordinates (finite differences),
// projected to positive definite, assembled and solved with a sparse Cholesky; the step is
// backtracked until every spherical triangle stays positive, the spherical area stays 4π and
// the energy decreases, so the map stays an embedding.
#pragma once

#include <cstdint>
#include <vector>

#include "globe/core/types.h"
#include "globe/sphere/stretch.h"

namespace globe::detail {

struct GlobalNewtonProblem {
  const std::vector<Face>* faces = nullptr;
  Index n_faces = 0;
  Index n_vertices = 0;
  const Vec3* positions = nullptr;  // scaled mesh positions
  Vec3* sphere = nullptr;           // in/out
  const double* face_weight = nullptr;
  const std::uint8_t* fixed = nullptr;  // may be null
};

struct GlobalNewtonStats {
  int iterations = 0;
  double energy_before = 0.0;
  double energy_after = 0.0;
};

/// Up to `max_iterations` steps; stops when an accepted step lowers the energy by less than
/// `relative_tolerance` or no step is accepted. `threads` ≥ 1; results do not depend on it.
GlobalNewtonStats global_newton(const GlobalNewtonProblem& problem, const StretchOptions& stretch,
                                int max_iterations, double relative_tolerance, int threads);

}  // namespace globe::detail
