// The shared embedding-preserving vertex optimizer (src/sphere/detail/relax_moves.h) on a star
// whose minimizer is known: the energy |p − t|² over the kernel of a hexagonal ring around the
// pole. Inside the kernel every move converges to t; with t outside, no move ever leaves the kernel
// and the energy never rises.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "../../src/sphere/detail/relax_moves.h"
#include "globe/core/spherical.h"

namespace globe {
namespace {

struct TargetStar {
  std::vector<Vec3> ring;  // CCW seen from outside, around +z
  Vec3 target;

  bool empty() const { return ring.empty(); }
  bool feasible(const Vec3& p) const {
    for (std::size_t i = 0; i < ring.size(); ++i)
      if (!is_positive_spherical_triangle(p, ring[i], ring[(i + 1) % ring.size()])) return false;
    return true;
  }
  double energy(const Vec3& p) const { return (p - target).squaredNorm(); }
  double local_scale(const Vec3& p) const {
    double r = std::numeric_limits<double>::infinity();
    for (const Vec3& q : ring) r = std::min(r, (q - p).norm());
    return r;
  }
  Vec3 gradient(const Vec3& p) const { return 2.0 * (p - target); }
};

TargetStar hexagon(const Vec3& target) {
  TargetStar s;
  for (int i = 0; i < 6; ++i) {
    const double a = 2.0 * kPi * i / 6.0;
    s.ring.push_back(Vec3(0.8 * std::cos(a), 0.8 * std::sin(a), 0.6));
  }
  s.target = target.normalized();
  return s;
}

TEST(RelaxMoves, EveryMoveConvergesToAMinimumInsideTheKernel) {
  const TargetStar star = hexagon(Vec3(0.2, -0.1, 1.0));
  const Vec3 start = Vec3(-0.3, 0.2, 1.0).normalized();
  ASSERT_TRUE(star.feasible(start));
  const detail::MoveOutcome n = detail::newton_move(star, start, 10);
  EXPECT_TRUE(n.moved);
  EXPECT_LT((n.point - star.target).norm(), 1e-6);
  std::mt19937_64 rng(1);
  Vec3 p = start;
  for (int visit = 0; visit < 200; ++visit) p = detail::line_search_move(star, p, 4, rng).point;
  EXPECT_LT((p - star.target).norm(), 1e-4);
  Vec3 q = start;
  double step = 0.01;
  for (int visit = 0; visit < 500; ++visit)
    q = detail::gradient_move(star, q, star.gradient(q), step).point;
  EXPECT_LT((q - star.target).norm(), 1e-4);
}

TEST(RelaxMoves, NoMoveLeavesTheKernelOrRaisesTheEnergy) {
  // The target lies beyond the ring (the kernel's closure holds the minimizer, on its boundary).
  const TargetStar star = hexagon(Vec3(1.0, 0.3, -0.2));
  Vec3 p[3];
  for (Vec3& x : p) x = Vec3::UnitZ();
  std::mt19937_64 rng(7);
  double step = 0.05;
  double e[3] = {star.energy(p[0]), star.energy(p[1]), star.energy(p[2])};
  for (int visit = 0; visit < 100; ++visit) {
    const detail::MoveOutcome o[3] = {detail::newton_move(star, p[0], 1),
                                      detail::line_search_move(star, p[1], 4, rng),
                                      detail::gradient_move(star, p[2], star.gradient(p[2]), step)};
    for (int k = 0; k < 3; ++k) {
      ASSERT_TRUE(star.feasible(o[k].point)) << "method " << k << " visit " << visit;
      ASSERT_LE(o[k].energy_after, e[k]) << "method " << k << " visit " << visit;
      EXPECT_NEAR(o[k].point.norm(), 1.0, 1e-14);
      p[k] = o[k].point;
      e[k] = o[k].energy_after;
    }
  }
  // Each got close to the ring edge nearest the target (it started ~1.1 away).
  for (int k = 0; k < 3; ++k) EXPECT_LT(e[k], star.energy(Vec3::UnitZ()) * 0.5) << k;
}

}  // namespace
}  // namespace globe
