// Internal: the line search of the all-vertex Newton step (global_newton.h). A trial point moves
// every free vertex along its tangent step and renormalizes; it is feasible when every spherical
// triangle stays positive and the spherical area stays 4π (still an embedding), and accepted by
// Armijo's rule on the energy. An accepted full step is extrapolated (where the projected
// Hessians overestimate the curvature), an infeasible one shortened to just inside the first flip.
#pragma once

#include <functional>
#include <vector>

#include "globe/core/types.h"

namespace globe::detail {

struct LineSearchInput {
  const std::vector<Face>* faces = nullptr;
  Index n_faces = 0;
  Index n_vertices = 0;
  const Vec3* sphere = nullptr;  // the step's start
  const Vec3* U = nullptr;       // tangent frames of the step's unknowns
  const Vec3* W = nullptr;
  const std::vector<int>* var = nullptr;
  const double* D = nullptr;  // the Newton direction, 2 per unknown
  int threads = 1;
  /// Energy of a map (+inf if not finite).
  std::function<double(const Vec3*)> energy;
};

struct LineSearchResult {
  bool accepted = false;
  double t = 0.0;       ///< the accepted step length
  double energy = 0.0;  ///< its energy
};

/// Backtracking line search from energy e0 along a descent direction with slope g·D < 0.
/// Starts at 1, or at 0.9 of a feasibility bisection when the full step is infeasible. extrapolate:
/// try 2, 4, 8 × an accepted full step. rounding_level: accept a full step unless it visibly raises
/// the energy (Armijo cannot see gains at the energy's rounding). The accepted map is written to
/// `out`.
class NewtonLineSearch {
 public:
  explicit NewtonLineSearch(const LineSearchInput& in);
  LineSearchResult search(double e0, double slope, bool extrapolate, bool rounding_level,
                          std::vector<Vec3>& out);

 private:
  bool feasible(double t, std::vector<Vec3>& out);
  double trial(double t, std::vector<Vec3>& out);
  const LineSearchInput& in_;
  std::vector<double> face_value_;
  std::vector<Vec3> spare_;
};

}  // namespace globe::detail
