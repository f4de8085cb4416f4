// Internal: the exact S → M face energy (StretchIntegration::Exact, no metric) and its first and
// second derivatives with respect to the face's three squared chords, in closed form. The energy
// is invariant under rotations of the sphere, so it is a function of the chords alone; the
// all-vertex Newton step (newton_assembly.cpp) chains these derivatives to tangent coordinates
// instead of differencing 10 (or, for caps, 28) evaluations.
#pragma once

#include <Eigen/Core>

#include "globe/sphere/stretch.h"
#include "stretch_plan.h"  // same folder: the tests include this header by path

namespace globe::detail {

/// Derivatives of one face's energy (regularizer included, unweighted) with respect to the
/// squared chords c = (|a − b|², |b − c|², |c − a|²).
struct ChordEnergyDerivatives {
  double energy = 0.0;
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
  Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();
};

/// False (out untouched) where the energy is not finite: a degenerate planar or mesh triangle, or
/// a plane through the centre. Requires integration Exact and direction SphereToSurface.
bool exact_chord_derivatives(const MeshTriangleData& m, const Vec3& a, const Vec3& b, const Vec3& c,
                             const StretchOptions& options, ChordEnergyDerivatives& out);

}  // namespace globe::detail
