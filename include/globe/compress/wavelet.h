// Wavelet transforms of a geometry image over the octahedral unfoldings (paper §6): the
// separable CDF 9/7 biorthogonal wavelet by lifting on the flat-octahedron image (after Davis
// 1996) and the lifted butterfly wavelet on the octahedron's 1-to-4 subdivision hierarchy
// (Schröder & Sweldens 1995). Both work in place on the (2n + 1)² grid, level k splitting the
// lattice of step 2^(k-1) into the lattice of step 2^k (the coarse surface) and the detail
// samples between. Every lifting step reads its neighbours through the §4.1 boundary extension
// (gim/geometry_image.h extended_index), which maps the lattice onto itself with the image's
// 180° rotation symmetries; the steps are symmetric, so a symmetric image stays symmetric at every
// level and boundary duplicates keep bit-identical values in both directions.
#pragma once

#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "globe/core/types.h"
#include "globe/domain/domain.h"

namespace globe {

enum class WaveletKind {
  Cdf97,      ///< separable CDF 9/7 (JPEG 2000's irreversible filter), near-orthonormal scaling
  Butterfly,  ///< lifted butterfly on the octahedron's 1-to-4 subdivision (n a power of two)
};

/// Levels a (2n + 1)² octahedral image supports: the largest L with (2n / 2^(k-1)) even for
/// k = 1..L and 2n / 2^L ≥ 2 (so the coarsest lattice is at least 3 × 3). Butterfly: log2(n),
/// down to the octahedron itself. Throws globe::Error(InvalidInput) for n < 1, or for Butterfly
/// when n is not a power of two.
int max_wavelet_levels(WaveletKind kind, int n);

/// A transform plan for one (kind, domain, n, levels): the butterfly's precomputed stencils, the
/// lattice's boundary-extension tables. Immutable once built; building one at n = 128 takes a
/// few milliseconds.
class WaveletPlan {
 public:
  /// Throws globe::Error(InvalidInput) if the domain is not Octahedron / FlatOctahedron, n is bad
  /// for the kind, or levels is outside [0, max_wavelet_levels(kind, n)].
  WaveletPlan(WaveletKind kind, DomainType domain, int n, int levels);
  ~WaveletPlan();
  WaveletPlan(WaveletPlan&&) noexcept;
  WaveletPlan& operator=(WaveletPlan&&) noexcept;

  WaveletKind kind() const;
  DomainType domain() const;
  int n() const;
  int levels() const;
  int side() const { return 2 * n() + 1; }  ///< grid width = height

  /// Level of grid sample (i, j): k ∈ 1..levels for a detail coefficient of level k (k = 1 the
  /// finest), levels + 1 for a coefficient of the coarsest lattice (step 2^levels).
  int level_of(int i, int j) const;

  /// Synthesis weight of a level-k coefficient: the L² norm (in grid samples) of its basis
  /// function, relative to the finest level's details. Quantizing coefficient × weight with one
  /// step spends bits where they reduce the image's mean squared error most.
  double basis_weight(int level) const;

  /// Coarse-lattice value → surface position factor of the low-pass at level k (the image coder's
  /// low-pass gains 2 per level; the butterfly's is interpolating, gain 1).
  double lowpass_gain(int level) const;

  /// In place: grid (side² values, row-major) → coefficients.
  void forward(std::span<Vec3> grid) const;
  /// In place: coefficients → grid. Inverts levels `levels()` down to `stop_level` + 1, leaving
  /// the lattice of step 2^stop_level holding the low-pass of that level (times
  /// lowpass_gain(stop_level)). `before_level(k, grid)` is called before level k is inverted (when
  /// the lattice of step 2^k holds the low-pass surface of level k).
  void inverse(
      std::span<Vec3> grid, int stop_level = 0,
      const std::function<void(int level, std::span<const Vec3> grid)>& before_level = {}) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace globe
