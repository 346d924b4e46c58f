// DofConstraints (lib/fe/hanging_constraints): chains are closed, the condensed system's solution
// satisfies every line and equals the solution of the explicitly reduced system.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "fe/hanging_constraints.hpp"
#include "la/linear_solver.hpp"

using namespace fracfsi;

TEST(DofConstraints, ChainsCloseAndCondensedSolveMatchesReduction) {
  // SPD tridiagonal A (n = 6), constraints x1 = (x0 + x2)/2, x2 = x3 (chain), x5 = 2 (Dirichlet).
  const int n = 6;
  Eigen::MatrixXd Ad = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    Ad(i, i) = 2.5;
    if (i + 1 < n) Ad(i, i + 1) = Ad(i + 1, i) = -1;
  }
  Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, 1, 2);
  DofConstraints c;
  c.add_line(1, {{0, 0.5}, {2, 0.5}});
  c.add_line(2, {{3, 1.0}});
  c.add_line(5, {}, 2.0);
  EXPECT_FALSE(c.add_line(5, {}, 3.0));  // kept unless overwrite
  c.close();
  for (const auto& [d, l] : c.lines())
    for (const auto& [m, w] : l.entries) EXPECT_FALSE(c.is_constrained(m)) << d << " -> " << m;
  SparseMatrix A = Ad.sparseView();
  Vector rhs = b;
  c.condense(A, rhs);
  Vector x = solve_linear(A, rhs, "umfpack");
  c.distribute(x);
  EXPECT_NEAR(x[1], 0.5 * (x[0] + x[2]), 1e-12);
  EXPECT_NEAR(x[2], x[3], 1e-12);
  EXPECT_NEAR(x[5], 2.0, 1e-12);
  // Explicit reduction: x = P y + g over the free dofs {0, 3, 4}.
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n, 3);
  P(0, 0) = 1, P(1, 0) = 0.5, P(1, 1) = 0.5, P(2, 1) = 1, P(3, 1) = 1, P(4, 2) = 1;
  Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
  g[5] = 2;
  const Eigen::VectorXd y = (P.transpose() * Ad * P).ldlt().solve(P.transpose() * (b - Ad * g));
  const Eigen::VectorXd xr = P * y + g;
  EXPECT_LT((x - xr).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(DofConstraints, CycleIsAnInputError) {
  DofConstraints c;
  c.add_line(0, {{1, 1.0}});
  c.add_line(1, {{0, 1.0}});
  EXPECT_ANY_THROW(c.close());
}

TEST(DofConstraints, ElementWiseCondensationEqualsGlobal) {
  // Chain of 2-dof elements (i, i+1); lines x1 = (x0 + x2)/2, x2 = x3 (chain), x5 = 0. Assembled
  // element by element in two "rank" halves and summed, the free block must equal P^T A P of the
  // global condensation and every constrained row must be a positive diagonal alone.
  const int n = 6;
  Eigen::Matrix2d Ke;
  Ke << 1.25, -1.0, -0.5, 1.5;  // unsymmetric, as the fluid's
  DofConstraints c;
  c.add_line(1, {{0, 0.5}, {2, 0.5}});
  c.add_line(2, {{3, 1.0}});
  c.add_line(5, {});
  c.close();
  Eigen::MatrixXd Ad = Eigen::MatrixXd::Zero(n, n);
  for (int e = 0; e + 1 < n; ++e) Ad.block(e, e, 2, 2) += Ke;
  SparseMatrix G = Ad.sparseView();
  Vector b = Vector::LinSpaced(n, 1, 2), bg = b;
  c.condense(G, bg, true);
  const SparseMatrix dense_pattern = Eigen::MatrixXd::Constant(n, n, 1.0).sparseView();
  SparseMatrix sum(n, n);
  for (int rank = 0; rank < 2; ++rank) {
    SparseMatrix L = dense_pattern * 0.0;
    L.makeCompressed();
    for (int e = rank; e + 1 < n; e += 2) c.add_condensed_element_matrix(L, {e, e + 1}, Ke);
    sum += L;
  }
  const Eigen::MatrixXd S = sum, Gd = G;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if (!c.is_constrained(i) && !c.is_constrained(j)) EXPECT_NEAR(S(i, j), Gd(i, j), 1e-14) << i << "," << j;
      else if (i == j) EXPECT_GT(S(i, i), 0.0) << i;
      else EXPECT_EQ(S(i, j), 0.0) << i << "," << j;
    }
  Vector x = solve_linear(sum, c.condense_vector(b), "umfpack"), xg = solve_linear(G, bg, "umfpack");
  c.distribute(x, true), c.distribute(xg, true);
  EXPECT_LT((x - xg).cwiseAbs().maxCoeff(), 1e-13 * xg.cwiseAbs().maxCoeff());
  // The pattern helper names the master nodes (1 component per node here).
  const auto m = c.node_masters(n, 1);
  EXPECT_EQ(m[1], (std::vector<Index>{0, 3}));
  EXPECT_EQ(m[2], (std::vector<Index>{3}));
  EXPECT_TRUE(m[5].empty());
}
