// Internal: the solve half of the all-vertex Newton step (global_newton.h). The unknowns'
// numbering (nested dissection of the vertex graph on large systems), the fixed sparse pattern
// and CHOLMOD's symbolic analysis are set up once per level (or ahead, on the input mesh, for the
// final level); each step then only refactorizes numerically. BLAS and OpenMP are pinned serial
// while factorizing, so the factor depends on the matrix alone, not on thread counts.
#pragma once

#include <Eigen/CholmodSupport>
#include <cstdint>
#include <vector>

#include "sphere/detail/global_newton.h"
#include "sphere/detail/newton_assembly.h"

namespace globe::detail {

/// Eigen's supernodal Cholesky with access to CHOLMOD's factor.
class SupernodalLLT : public Eigen::CholmodSupernodalLLT<SpMat, Eigen::Lower> {
 public:
  cholmod_factor* factor() { return this->m_cholmodFactor; }
};

struct PreparedNewtonSystem {
  Index n_vertices = 0;
  int n_free = 0;
  std::vector<int> var;  // vertex -> unknown pair (-1 fixed)
  Pattern pattern;       // matrix and diagonal slots (face slots are the caller's numbering)
  SupernodalLLT cholesky;
  bool analysed = false;
};

/// Numbers the free vertices (nested-dissection order from nested_dissection_vertices free
/// vertices on, then CHOLMOD's postorder of it, so that the factor needs no permutation), builds
/// the pattern, runs the symbolic analysis and faults the factor's memory in.
void set_up_system(PreparedNewtonSystem& sys, const std::vector<Face>& faces, Index nf, Index nv,
                   const std::uint8_t* fixed, int nested_dissection_vertices);

/// OpenMP parallel regions entered on this thread while an instance lives run as a direct call
/// of their body (see GOMP_parallel in newton_solve.cpp): for CHOLMOD's many small regions.
class DirectOpenMpRegions {
 public:
  DirectOpenMpRegions();
  ~DirectOpenMpRegions();
  DirectOpenMpRegions(const DirectOpenMpRegions&) = delete;
  DirectOpenMpRegions& operator=(const DirectOpenMpRegions&) = delete;
};

/// OpenBLAS pinned to one thread and OpenMP made inactive while at least one instance lives
/// (process-wide settings; the first job in pins them, the last one out restores them), and
/// this thread's OpenMP regions called directly.
class ScopedSerialBlas {
 public:
  ScopedSerialBlas();
  ~ScopedSerialBlas();
  ScopedSerialBlas(const ScopedSerialBlas&) = delete;
  ScopedSerialBlas& operator=(const ScopedSerialBlas&) = delete;

 private:
  DirectOpenMpRegions direct_;
};

/// The gauge of an exact step: vertex a does not move, vertex b moves only towards or away from
/// it (-1: none).
struct Gauge {
  Index a = -1;
  Index b = -1;
};

/// Factorizes the unprojected Hessian (exact_values, in the pattern's slots) plus μ·I with the
/// gauge pinned, μ = kExactShift·‖G‖ raised 10× at a time while not positive definite. On
/// failure the pattern's values are the projected ones again (as on entry) and false is returned.
/// Counts factorizations in st.
bool factorize_exact(PreparedNewtonSystem& sys, std::vector<double>& exact_values,
                     const std::vector<int>& var, Gauge gauge, double gradient_norm,
                     GlobalNewtonStats& st);

}  // namespace globe::detail
