// Internal: the assembly half of the all-vertex Newton step (global_newton.h). Per-face gradients
// and 6×6 Hessians of the stretch energy in tangent coordinates — in closed form for the exact
// integral, else finite differences along the face's three shape directions (rotation
// invariance: 10 evaluations) or along all six (28, with a sphere metric) — projected to positive
// semi-definite and scatter-added in face order into a fixed sparse pattern, so the sums do not
// depend on the thread count.
#pragma once

#include <Eigen/Sparse>
#include <cstdint>
#include <vector>

#include "globe/core/types.h"
#include "globe/sphere/stretch.h"

namespace globe::detail {

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using SpMat = Eigen::SparseMatrix<double>;

/// The 2n×2n Hessian's pattern (its lower triangle, the one CHOLMOD reads: half the scatter and
/// the memory of both; unknowns 2k, 2k+1 of free vertex k) and, per face, the value slot of each
/// of its 9 (corner a, corner b) 2×2 blocks: entry (i, j) of block (a, b) is at slot + i + j ·
/// (column length of corner b's first unknown − 1), entry (0, 1) of a diagonal block is not
/// stored; -1 for a fixed corner or a block above the diagonal (var of a < var of b).
struct Pattern {
  SpMat matrix;
  std::vector<int> slot;  // nf × 9
  std::vector<int> diagonal_slot;
};

/// The pattern of the free vertices' closed neighbourhoods (var: vertex → unknown pair, -1 fixed),
/// without face slots.
Pattern build_pattern_matrix(const std::vector<Face>& faces, Index nf, const std::vector<int>& var,
                             int n_unknowns);

/// Fills p.slot for these faces in the numbering `var` (which may differ from the one the
/// pattern was built in, as long as it maps to the same unknowns).
void assign_face_slots(Pattern& p, const std::vector<Face>& faces, Index nf,
                       const std::vector<int>& var);

/// ℓ = det[s0, s1, s2] / max |s_i × s_j|: about how far a corner moves before the spherical
/// triangle flips (its energy has a pole there). Not positive for a triangle that is not positive.
double flip_distance(const Vec3 s[3]);

/// How face_derivatives differentiates a face's energy.
enum class FaceDerivativeMethod {
  /// The exact integral's closed-form chord derivatives (no metric, Exact, SphereToSurface only).
  ClosedForm,
  /// 10 differences along the three shape directions (no metric, no angle above 120°; else
  /// SixCoordinates).
  ShapeDirections,
  /// 28 central differences in the six tangent coordinates.
  SixCoordinates,
};

/// Gradient g and unprojected Hessian H of one face's weighted energy in the tangent coordinates
/// x (q_i = normalize(s_i + x_2i u_i + x_2i+1 w_i); u_i, w_i an orthonormal frame ⊥ s_i) at
/// x = 0. False where the energy is not finite nearby (or the method does not apply). What
/// assemble uses before projecting (the closed form where it applies), exposed for tests.
bool face_derivatives(const Vec3 p[3], const Vec3 s[3], const Vec3 u[3], const Vec3 w[3],
                      double weight, const StretchOptions& stretch, const FaceMetric* metric,
                      FaceDerivativeMethod method, Vec6& g, Mat6& H);

/// One Newton system's inputs: the map, its tangent frames (U[v], W[v] ⊥ sphere[v]) and how to
/// differentiate.
struct AssemblyInput {
  const std::vector<Face>* faces = nullptr;
  Index n_faces = 0;
  const Vec3* positions = nullptr;
  const Vec3* sphere = nullptr;
  const Vec3* U = nullptr;
  const Vec3* W = nullptr;
  const double* face_weight = nullptr;
  const FaceMetric* face_metric = nullptr;  // may be null
  const std::vector<int>* var = nullptr;
  const StretchOptions* stretch = nullptr;
  int threads = 1;
  /// Project each face Hessian in chord space (3×3) instead of clamping the whole 6×6.
  bool chord_projection = true;
  /// Also assemble the unprojected Hessian (central mixed differences) into exact_values.
  bool exact = false;
};

/// Chunk-sized per-face buffers reused across the steps of one call.
class NewtonAssembler {
 public:
  explicit NewtonAssembler(Index n_faces);

  /// G = the gradient over the free unknowns; the pattern's values = the projected Hessian plus a
  /// tiny diagonal shift (positive definite up to the fixed gauge); with in.exact, exact_values =
  /// the unprojected Hessian in the same slots (unshifted).
  void assemble(const AssemblyInput& in, Pattern& pattern, Eigen::VectorXd& G,
                std::vector<double>* exact_values);

 private:
  void face_terms(const AssemblyInput& in, Index f, Index chunk_start);
  std::vector<Vec6> grad_;
  std::vector<Mat6> hess_;
  std::vector<Mat6> hess_exact_;
};

}  // namespace globe::detail
