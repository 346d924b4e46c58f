// condense_columns (lib/fluid/condense_columns): the same condensed matrix as DofConstraints::condense,
// bit for bit (structure, values, right-hand side, scale), on a nonsymmetric matrix with hanging-node
// lines (several masters, a chain), a slip line and Dirichlet rows; and a system solved through it
// satisfies the constraints.
#include <gtest/gtest.h>

#include <random>

#include "fe/hanging_constraints.hpp"
#include "fluid/condense_columns.hpp"
#include "la/linear_solver.hpp"

using namespace fracfsi;

namespace {

// A banded nonsymmetric matrix with values of mixed magnitude (so that the order of summation shows
// in the last bits), diagonally dominant.
SparseMatrix random_matrix(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i)
    for (int j = std::max(0, i - 7); j < std::min(n, i + 8); ++j)
      if (i == j) t.emplace_back(i, j, 40 + u(rng));
      else if ((i * 7 + j * 3) % 5 != 0) t.emplace_back(i, j, u(rng) * std::pow(10.0, 3 * u(rng)));
  SparseMatrix A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

DofConstraints constraints() {
  DofConstraints c;
  c.add_line(3, {{1, 0.5}, {5, 0.5}});                         // hanging node on an edge
  c.add_line(10, {{8, 0.25}, {9, 0.25}, {12, 0.25}, {13, 0.25}});  // on a face
  c.add_line(12, {{14, 0.5}, {16, 0.5}});                      // chain: 10 -> 12 -> 14, 16
  c.add_line(20, {{21, -0.3}, {22, 0.7}});                     // slip line (masters on the same node)
  c.add_line(30, {}, 0.0);                                     // Dirichlet
  c.add_line(39, {{2, 1.0 / 3}, {25, 1.0 / 3}, {33, 1.0 / 3}});
  c.close();
  return c;
}

}  // namespace

TEST(CondenseColumns, BitIdenticalToDofConstraintsCondense) {
  std::mt19937 rng(17);
  const int n = 40;
  const DofConstraints c = constraints();
  for (int trial = 0; trial < 5; ++trial) {
    SparseMatrix A0 = random_matrix(n, rng), A1 = A0;
    Vector b0 = Vector::Random(n), b1 = b0;
    const double s0 = c.condense(A0, b0, true);
    const double s1 = condense_columns(c, A1, b1);
    A0.makeCompressed();
    ASSERT_TRUE(A1.isCompressed());
    EXPECT_EQ(s0, s1);
    ASSERT_EQ(A0.nonZeros(), A1.nonZeros());
    for (int j = 0; j <= n; ++j) ASSERT_EQ(A0.outerIndexPtr()[j], A1.outerIndexPtr()[j]) << j;
    for (Index k = 0; k < A0.nonZeros(); ++k) {
      ASSERT_EQ(A0.innerIndexPtr()[k], A1.innerIndexPtr()[k]) << k;
      EXPECT_EQ(A0.valuePtr()[k], A1.valuePtr()[k]) << k;  // exact: the same order of summation
    }
    for (int i = 0; i < n; ++i) EXPECT_EQ(b0[i], b1[i]) << i;
  }
}

TEST(CondenseColumns, SolvedSystemSatisfiesTheLines) {
  std::mt19937 rng(3);
  const int n = 40;
  const DofConstraints c = constraints();
  SparseMatrix A = random_matrix(n, rng);
  Vector b = Vector::Ones(n);
  const SparseMatrix A_full = A;
  condense_columns(c, A, b);
  Vector x = solve_linear(A, b, "umfpack");
  c.distribute(x, true);
  EXPECT_NEAR(x[3], 0.5 * (x[1] + x[5]), 1e-13);
  EXPECT_NEAR(x[12], 0.5 * (x[14] + x[16]), 1e-13);
  EXPECT_NEAR(x[10], 0.25 * (x[8] + x[9] + x[12] + x[13]), 1e-13);
  EXPECT_NEAR(x[20], -0.3 * x[21] + 0.7 * x[22], 1e-13);
  EXPECT_EQ(x[30], 0.0);
  // the free rows of P^T (b - A x) vanish: the Galerkin condition of the reduced system
  const Vector r = c.condense_vector(Vector::Ones(n) - A_full * x);
  EXPECT_LT(r.cwiseAbs().maxCoeff(), 1e-11);
}
