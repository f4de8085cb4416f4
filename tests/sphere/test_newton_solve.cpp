// The solve half of the all-vertex Newton step (src/sphere/detail/newton_solve.cpp): the system
// set up in factor order solves like a reference Cholesky, and CHOLMOD's OpenMP regions called
// directly (DirectOpenMpRegions) give the factor that libgomp's teams of one give, bit for bit.
#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <atomic>
#include <cmath>
#include <cstring>
#include <set>
#include <thread>
#include <utility>
#include <vector>

#include "../../src/sphere/detail/newton_solve.h"
#include "globe/mesh/shapes.h"

extern "C" void GOMP_parallel(void (*fn)(void*), void* data, unsigned num_threads, unsigned flags);

namespace globe {
namespace {

// icosphere(4) (2562 vertices) with vertex 0 fixed, set up in nested-dissection order.
struct TestSystem {
  Mesh mesh = shapes::icosphere(4);
  std::vector<std::uint8_t> fixed;
  detail::PreparedNewtonSystem sys;
  TestSystem() {
    fixed.assign(mesh.positions.size(), 0);
    fixed[0] = 1;
    detail::set_up_system(sys, mesh.faces, mesh.n_faces(), mesh.n_vertices(), fixed.data(), 1);
  }
};

// A symmetric, strictly diagonally dominant matrix in the pattern (so positive definite), with
// entries that depend on the unknowns' numbering-independent identity (their vertices).
void fill(TestSystem& t) {
  detail::SpMat& H = t.sys.pattern.matrix;
  const Index nv = t.mesh.n_vertices();
  std::vector<int> vertex_of(static_cast<std::size_t>(H.rows()));
  for (Index v = 0; v < nv; ++v)
    if (t.sys.var[v] >= 0) {
      vertex_of[2 * t.sys.var[v]] = static_cast<int>(2 * v);
      vertex_of[2 * t.sys.var[v] + 1] = static_cast<int>(2 * v + 1);
    }
  std::vector<double> row_sum(static_cast<std::size_t>(H.rows()), 0.0);
  for (int c = 0; c < H.outerSize(); ++c)
    for (detail::SpMat::InnerIterator it(H, c); it; ++it)
      if (it.row() != it.col()) {
        const int a = std::min(vertex_of[it.row()], vertex_of[it.col()]);
        const int b = std::max(vertex_of[it.row()], vertex_of[it.col()]);
        it.valueRef() = -std::sin(0.37 * a + 1.3 * b) - 0.1;
        // The pattern is the lower triangle: each entry is in its row and in its column's row.
        row_sum[it.row()] += std::abs(it.value());
        row_sum[it.col()] += std::abs(it.value());
      }
  for (int c = 0; c < H.outerSize(); ++c)
    for (detail::SpMat::InnerIterator it(H, c); it; ++it)
      if (it.row() == it.col()) it.valueRef() = row_sum[it.row()] + 0.5 + 1e-3 * vertex_of[c];
}

TEST(NewtonSolve, FactorOrderSystemSolvesLikeAReferenceCholesky) {
  TestSystem t;
  ASSERT_TRUE(t.sys.analysed);
  // The postorder was folded into the numbering: CHOLMOD factorizes the matrix as stored.
  EXPECT_EQ(t.sys.cholesky.factor()->ordering, CHOLMOD_NATURAL);
  fill(t);
  const detail::ScopedSerialBlas serial;
  t.sys.cholesky.factorize(t.sys.pattern.matrix);
  ASSERT_EQ(t.sys.cholesky.info(), Eigen::Success);
  Eigen::VectorXd b(t.sys.pattern.matrix.rows());
  for (Index i = 0; i < b.size(); ++i) b[i] = std::cos(0.1 * static_cast<double>(i));
  const Eigen::VectorXd x = t.sys.cholesky.solve(b);
  Eigen::SimplicialLDLT<detail::SpMat> reference(t.sys.pattern.matrix);
  ASSERT_EQ(reference.info(), Eigen::Success);
  const Eigen::VectorXd y = reference.solve(b);
  EXPECT_LT((x - y).norm(), 1e-10 * y.norm());
  const Eigen::VectorXd Hx = t.sys.pattern.matrix.selfadjointView<Eigen::Lower>() * x;
  EXPECT_LT((Hx - b).norm(), 1e-10 * b.norm());
}

// The pattern holds the lower triangle of the 2×2 blocks of free vertices that share an edge
// (or are one vertex), each column's rows sorted with its diagonal first: nothing CHOLMOD
// ignores is assembled.
TEST(NewtonSolve, PatternIsTheLowerTriangleOfTheVertexBlocks) {
  TestSystem t;
  const detail::SpMat& H = t.sys.pattern.matrix;
  std::set<std::pair<int, int>> expected;  // (row, column), row >= column
  auto add_block = [&](Index x, Index y) {
    const int a = t.sys.var[x], b = t.sys.var[y];
    if (a < 0 || b < 0) return;
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        if (2 * a + i >= 2 * b + j) expected.insert({2 * a + i, 2 * b + j});
  };
  for (const Face& f : t.mesh.faces)
    for (int k = 0; k < 3; ++k) {
      add_block(f[k], f[k]);
      add_block(f[k], f[(k + 1) % 3]);
      add_block(f[(k + 1) % 3], f[k]);
    }
  std::set<std::pair<int, int>> stored;
  for (int c = 0; c < H.outerSize(); ++c) {
    int previous = -1;
    for (detail::SpMat::InnerIterator it(H, c); it; ++it) {
      EXPECT_GT(it.row(), previous);
      if (previous < 0) {
        EXPECT_EQ(it.row(), c);
      }
      previous = static_cast<int>(it.row());
      stored.insert({static_cast<int>(it.row()), c});
    }
    EXPECT_EQ(t.sys.pattern.diagonal_slot[c], H.outerIndexPtr()[c]);
  }
  EXPECT_EQ(static_cast<std::size_t>(H.nonZeros()), stored.size());
  EXPECT_EQ(stored, expected);
}

TEST(NewtonSolve, DirectOpenMpRegionsGiveTheSameFactor) {
  TestSystem t;
  fill(t);
  const detail::ScopedSerialBlas serial;  // this thread: direct regions
  t.sys.cholesky.factorize(t.sys.pattern.matrix);
  ASSERT_EQ(t.sys.cholesky.info(), Eigen::Success);
  const cholmod_factor* L = t.sys.cholesky.factor();
  const std::vector<double> direct(static_cast<const double*>(L->x),
                                   static_cast<const double*>(L->x) + L->xsize);
  // Another thread, while BLAS and OpenMP stay serial: libgomp's teams of one.
  std::thread other([&] { t.sys.cholesky.factorize(t.sys.pattern.matrix); });
  other.join();
  ASSERT_EQ(t.sys.cholesky.info(), Eigen::Success);
  ASSERT_EQ(L->xsize, direct.size());
  EXPECT_EQ(std::memcmp(L->x, direct.data(), direct.size() * sizeof(double)), 0);
}

void count_thread(void* data) {
  static_cast<std::atomic<int>*>(data)->fetch_add(1);
}

// Outside a scope a region goes on to libgomp (a team of two when asked for two); inside one its
// body runs once, on the calling thread.
TEST(NewtonSolve, OpenMpRegionsAreDirectOnlyInsideTheScope) {
  std::atomic<int> bodies{0};
  GOMP_parallel(count_thread, &bodies, 2, 0);
  EXPECT_EQ(bodies.load(), 2);
  bodies = 0;
  {
    const detail::DirectOpenMpRegions direct;
    GOMP_parallel(count_thread, &bodies, 2, 0);
  }
  EXPECT_EQ(bodies.load(), 1);
  bodies = 0;
  GOMP_parallel(count_thread, &bodies, 2, 0);
  EXPECT_EQ(bodies.load(), 2);
}

}  // namespace
}  // namespace globe
