// make_solver("petsc") against the exact solution of a manufactured system: the 2D five-point
// Laplacian (SPD: CG + GAMG) and an upwinded convection-diffusion operator (unsymmetric: GMRES +
// block Jacobi/ILU(0)), x_exact = sin(i) + 2, b = A x_exact; the relative error is bounded by
// cond(A) * tolerance. Skipped in a build without PETSc.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "base/error.hpp"
#include "la/linear_solver.hpp"
#include "la/petsc_solver.hpp"

using namespace fracfsi;

namespace {

// n x n grid, -Laplace + c * d/dx (first-order upwind), Dirichlet boundary folded in.
SparseMatrix grid_operator(int n, double c) {
  std::vector<Eigen::Triplet<double>> t;
  auto id = [n](int i, int j) { return i * n + j; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      t.emplace_back(id(i, j), id(i, j), 4.0 + c);
      if (i > 0) t.emplace_back(id(i, j), id(i - 1, j), -1.0 - c);
      if (i + 1 < n) t.emplace_back(id(i, j), id(i + 1, j), -1.0);
      if (j > 0) t.emplace_back(id(i, j), id(i, j - 1), -1.0);
      if (j + 1 < n) t.emplace_back(id(i, j), id(i, j + 1), -1.0);
    }
  SparseMatrix A(n * n, n * n);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

void check_solves(double c, const char* method) {
  if (!have_petsc_solver()) GTEST_SKIP() << "built without PETSc";
  const SparseMatrix A = grid_operator(40, c);
  Vector xe(A.rows());
  for (Eigen::Index i = 0; i < xe.size(); ++i) xe[i] = std::sin(double(i)) + 2;
  const Vector b = A * xe;
  SolverOptions opt;
  opt.tolerance = 1e-10;
  auto s = make_solver("petsc", opt);
  s->factorize(A);
  const Vector x = s->solve(b);
  const SolveInfo info = s->info();
  EXPECT_NE(info.method.find(method), std::string::npos) << info.method;
  EXPECT_GT(info.iterations, 0);
  EXPECT_LE(info.residual, 1e-10 * opt.residual_check_factor);
  // cond(A) of the 40 x 40 Laplacian ~ 700: the error follows the residual
  EXPECT_LT((x - xe).norm() / xe.norm(), 1e3 * 1e-10) << info.method << " " << info.iterations;
  // a second right-hand side with the same set-up
  const Vector x2 = s->solve(2 * b);
  EXPECT_LT((x2 - 2 * xe).norm() / (2 * xe).norm(), 1e3 * 1e-10);
}

TEST(PetscSolver, LaplacianByCgGamg) { check_solves(0.0, "cg+gamg"); }

TEST(PetscSolver, ConvectionDiffusionByGmresBlockJacobi) { check_solves(5.0, "gmres+bjacobi"); }

TEST(PetscSolver, SingularSystemIsDiagnosed) {
  if (!have_petsc_solver()) GTEST_SKIP() << "built without PETSc";
  // pure Neumann Laplacian of a path graph: singular; b not in the range -> SolverError, no NaN
  const int n = 50;
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, (i == 0 || i == n - 1) ? 1.0 : 2.0);
    if (i > 0) t.emplace_back(i, i - 1, -1.0), t.emplace_back(i - 1, i, -1.0);
  }
  SparseMatrix A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  SolverOptions opt;
  opt.max_iterations = 200;
  auto s = make_solver("petsc", opt);
  EXPECT_THROW(
      {
        s->factorize(A);
        s->solve(Vector::Ones(n));
      },
      SolverError);
}

TEST(PetscSolver, KindIsListedOnlyWithPetsc) {
  const auto k = solver_kinds();
  EXPECT_EQ(std::find(k.begin(), k.end(), "petsc") != k.end(), have_petsc_solver());
  if (!have_petsc_solver()) {
    EXPECT_THROW(make_solver("petsc"), std::invalid_argument);
  }
}

}  // namespace
