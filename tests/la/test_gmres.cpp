// GMRES with the node-block ILU(0) preconditioner (la/block_ilu0.hpp, la's gmres-bilu0 and the
// fluid's --linear-solver gmres-bilu0): a nonsymmetric block system with a known solution, the
// exactness of ILU(0) where it has no fill, the failure paths, and plane Poiseuille flow against
// the direct solver.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <unsupported/Eigen/IterativeSolvers>
#include <vector>

#include "base/error.hpp"
#include "fluid/block_ilu_gmres.hpp"
#include "fluid/fluid_solver.hpp"
#include "la/block_ilu0.hpp"
#include "la/iterative_solvers.hpp"
#include "mesh/box.hpp"

using namespace fracfsi;

namespace {

// Upwind convection-diffusion on an m x m grid with 3 coupled unknowns per node (interleaved):
// node blocks K = (4 + c) I + C (C a fixed nonsymmetric coupling), neighbours -(1 + c) I upstream
// in x, -I elsewhere. Nonsymmetric, with a dense 3 x 3 diagonal block.
SparseMatrix block_operator(int m, double c) {
  const int bs = 3;
  Eigen::Matrix3d C;
  C << 0.0, 0.8, -0.3, -0.5, 0.0, 0.6, 0.2, -0.7, 0.0;
  std::vector<Eigen::Triplet<double>> t;
  auto id = [m](int i, int j) { return i + m * j; };
  auto block = [&](int p, int q, const Eigen::Matrix3d& B) {
    for (int a = 0; a < bs; ++a)
      for (int b = 0; b < bs; ++b)
        if (B(a, b) != 0) t.emplace_back(p * bs + a, q * bs + b, B(a, b));
  };
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i) {
      block(id(i, j), id(i, j), (4.0 + c) * I + C);
      if (i > 0) block(id(i, j), id(i - 1, j), -(1.0 + c) * I);
      if (i + 1 < m) block(id(i, j), id(i + 1, j), -I);
      if (j > 0) block(id(i, j), id(i, j - 1), -I);
      if (j + 1 < m) block(id(i, j), id(i, j + 1), -I);
    }
  SparseMatrix A(m * m * bs, m * m * bs);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

SolverOptions options(double tol, int block_size) {
  SolverOptions o;
  o.tolerance = tol;
  o.block_size = block_size;
  return o;
}

}  // namespace

TEST(BlockIluGmres, NonsymmetricBlockSystemWithKnownSolution) {
  const SparseMatrix A = block_operator(20, 2.0);
  ASSERT_GT((SparseMatrix(A.transpose()) - A).norm(), 1.0);  // nonsymmetric
  const Vector x_exact = Vector::LinSpaced(A.rows(), -1.0, 2.0).array().sin();
  const Vector b = A * x_exact;
  auto s = make_block_ilu_gmres_solver(options(1e-10, 3));
  s->factorize(A);
  const Vector x = s->solve(b);
  const SolveInfo i = s->info();
  EXPECT_EQ(i.method, "gmres+bilu0");
  EXPECT_LT((x - x_exact).norm() / x_exact.norm(), 1e-8);
  EXPECT_LE((b - A * x).norm() / b.norm(), 1e-10);  // the residual reduction asked for
  EXPECT_NEAR(i.residual, (b - A * x).norm() / b.norm(), 1e-14);
  EXPECT_GT(i.iterations, 1);
  EXPECT_LT(i.iterations, 60);  // ILU(0) preconditioned: far fewer than the 1200 unknowns
  // The preconditioner works: unpreconditioned GMRES needs more than twice the iterations.
  Eigen::GMRES<SparseMatrix, Eigen::IdentityPreconditioner> plain;
  plain.setTolerance(1e-10);
  plain.set_restart(50);
  plain.compute(A);
  plain.solve(b);
  EXPECT_GT(plain.iterations(), 2 * i.iterations);
}

TEST(BlockIluGmres, Ilu0IsExactWithoutFill) {
  // Block tridiagonal (a 1D chain of nodes): ILU(0) has no fill to drop, so it is the exact LU
  // and right-preconditioned GMRES converges in one iteration.
  const int nb = 30, bs = 2;
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < nb; ++i) {
    t.emplace_back(i * bs, i * bs, 5.0);
    t.emplace_back(i * bs, i * bs + 1, 1.5);
    t.emplace_back(i * bs + 1, i * bs, -0.7);
    t.emplace_back(i * bs + 1, i * bs + 1, 3.0 + 0.01 * i);
    if (i > 0) t.emplace_back(i * bs, (i - 1) * bs + 1, -1.2);
    if (i + 1 < nb) t.emplace_back(i * bs + 1, (i + 1) * bs, -0.9);
  }
  SparseMatrix A(nb * bs, nb * bs);
  A.setFromTriplets(t.begin(), t.end());
  const Vector b = Vector::LinSpaced(nb * bs, 1.0, 3.0);
  BlockIlu0 ilu(bs);
  ilu.compute(A);
  EXPECT_EQ(ilu.info(), Eigen::Success);
  EXPECT_LT((A * ilu.solve(b) - b).norm() / b.norm(), 1e-13);
  auto s = make_block_ilu_gmres_solver(options(1e-12, bs));
  s->factorize(A);
  s->solve(b);
  EXPECT_EQ(s->info().iterations, 1);
  // As Eigen's preconditioner (left preconditioning): the same.
  Eigen::GMRES<SparseMatrix, BlockIlu0> g;
  g.preconditioner().set_block_size(bs);
  g.setTolerance(1e-12);
  g.compute(A);
  const Vector x = g.solve(b);
  EXPECT_EQ(g.info(), Eigen::Success);
  EXPECT_LE(g.iterations(), 1);
  EXPECT_LT((A * x - b).norm() / b.norm(), 1e-11);
}

TEST(BlockIluGmres, ShiftsAZeroPivotBlock) {
  // Node 1 is untouched (a zero row and column): its pivot block is shifted, the rest solved.
  SparseMatrix A = block_operator(4, 0.5);
  for (int k = 0; k < A.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(A, k); it; ++it)
      if (it.row() / 3 == 1 || it.col() / 3 == 1) it.valueRef() = 0;
  BlockIlu0 ilu(3);
  ilu.compute(A);
  EXPECT_EQ(ilu.shifted_blocks(), 1);
  EXPECT_TRUE(ilu.solve(Vector::Ones(A.rows())).allFinite());
}

TEST(BlockIluGmres, FailuresThrow) {
  const SparseMatrix A = block_operator(20, 2.0);
  const Vector b = Vector::Ones(A.rows());
  SolverOptions o = options(1e-12, 3);
  o.max_iterations = 3;  // far too few
  auto s = make_block_ilu_gmres_solver(o);
  s->factorize(A);
  try {
    s->solve(b);
    ADD_FAILURE() << "3 iterations cannot reach 1e-12";
  } catch (const SolverError& e) {  // the figures keep their digits (std::to_string printed 0.000000)
    const std::string m = e.what();
    EXPECT_NE(m.find("(tolerance 1e-12)"), std::string::npos) << m;
    EXPECT_EQ(m.find("0.000000"), std::string::npos) << m;
  }
  EXPECT_GT(s->info().residual, 10 * o.tolerance);
  EXPECT_EQ(s->info().iterations, 3);
  auto wrong = make_block_ilu_gmres_solver(options(1e-10, 7));  // 1200 rows are not blocks of 7
  EXPECT_THROW(wrong->factorize(A), SolverError);
  auto unready = make_block_ilu_gmres_solver(options(1e-10, 3));
  EXPECT_THROW(unready->solve(b), SolverError);
  // The fluid's kind names
  EXPECT_THROW(make_fluid_linear_solver("gmres-bilu1", 2, 10, {}), UsageError);
  std::string chosen;
  make_fluid_linear_solver("auto", 3, kAutoIterativeNodeLimit + 1, {}, &chosen);
  EXPECT_EQ(chosen.rfind(auto_iterative_kind(), 0), 0u) << chosen;
}

namespace {

// Plane Poiseuille flow (pressure drop 1 over length 2, width 1, mu = rho = 1): the steady
// solution with the given linear solver.
FluidSolver poiseuille(const Mesh& m, const std::string& linear_solver, NonlinearReport& rep) {
  FluidParameters prm;
  prm.density = 1;
  prm.viscosity = 1;
  prm.linear_solver = linear_solver;
  FluidBoundaryConditions bc;
  bc.no_slip = {"bottom", "top"};
  if (m.dim == 3) bc.free_slip = {"front", "back"};
  bc.pressure = {{"left", 1.0}, {"right", 0.0}};
  FluidSolver s(m, prm, bc);
  s.setup();
  rep = s.solve_steady();
  return s;
}

// A 2 x 1 (x 0.5) channel of n cells per direction, the pressure-driven flow by both solvers.
void compare_with_direct(int dim, std::array<int, 3> n) {
  SCOPED_TRACE(dim);
  BoxSpec box;
  box.dim = dim;
  box.hi = {2, 1, 0.5};
  box.n = n;
  const Mesh m = make_box(box);
  NonlinearReport rd, ri;
  const FluidSolver direct = poiseuille(m, "umfpack", rd);
  const FluidSolver iterative = poiseuille(m, "gmres-bilu0", ri);
  ASSERT_TRUE(rd.converged);
  ASSERT_TRUE(ri.converged);
  EXPECT_EQ(ri.linear_method, "gmres+bilu0");
  ASSERT_FALSE(ri.linear_iterations.empty());
  for (size_t k = 0; k < ri.linear_iterations.size(); ++k) {
    EXPECT_GT(ri.linear_iterations[k], 0);
    EXPECT_LE(ri.linear_residuals[k], 10 * 1e-8);  // FluidParameters::linear_tolerance
  }
  const Eigen::MatrixXd vd = direct.velocity(), vi = iterative.velocity();
  EXPECT_NEAR(vd.col(0).maxCoeff(), 1.0 / 16, 0.02 / 16);  // the flow runs: u_max = dp w^2 / (8 mu L)
  EXPECT_LT((vi - vd).norm() / vd.norm(), 1e-6);
  const Vector pd = direct.pressure(), pi = iterative.pressure();
  EXPECT_LT((pi - pd).norm() / pd.norm(), 1e-6);
}

}  // namespace

TEST(BlockIluGmres, PoiseuilleAgainstDirectSolver2D) { compare_with_direct(2, {16, 8, 1}); }

TEST(BlockIluGmres, PoiseuilleAgainstDirectSolver3D) { compare_with_direct(3, {8, 6, 3}); }
