#include <gtest/gtest.h>

#include <cmath>

#include "base/error.hpp"
#include "la/linear_solver.hpp"
#include "la/petsc_solver.hpp"

using namespace fracfsi;

namespace {

// 5-point operator on an m x m grid: -Lap (+ upwind convection c d/dx), Dirichlet-eliminated.
SparseMatrix grid_operator(int m, double c) {
  std::vector<Eigen::Triplet<double>> t;
  auto id = [m](int i, int j) { return i + m * j; };
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i) {
      t.emplace_back(id(i, j), id(i, j), 4.0 + c);
      if (i > 0) t.emplace_back(id(i, j), id(i - 1, j), -1.0 - c);
      if (i + 1 < m) t.emplace_back(id(i, j), id(i + 1, j), -1.0);
      if (j > 0) t.emplace_back(id(i, j), id(i, j - 1), -1.0);
      if (j + 1 < m) t.emplace_back(id(i, j), id(i, j + 1), -1.0);
    }
  SparseMatrix A(m * m, m * m);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

// 1D Neumann Laplacian: symmetric positive semi-definite, constants in the kernel.
SparseMatrix neumann_1d(int n) {
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, (i == 0 || i == n - 1) ? 1.0 : 2.0);
    if (i > 0) t.emplace_back(i, i - 1, -1.0);
    if (i + 1 < n) t.emplace_back(i, i + 1, -1.0);
  }
  SparseMatrix A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

void check_solves(const SparseMatrix& A, const std::string& kind, const std::string& method_prefix) {
  SCOPED_TRACE(kind);
  const Vector x_exact = Vector::LinSpaced(A.rows(), -1.0, 2.0).array().sin();
  auto s = make_solver(kind);
  s->factorize(A);
  for (int rep = 0; rep < 2; ++rep) {  // the factorization is reused
    const Vector b = A * x_exact * (rep + 1.0);
    const Vector x = s->solve(b);
    EXPECT_LT((x - x_exact * (rep + 1.0)).norm() / x_exact.norm(), 1e-7);
    const SolveInfo i = s->info();
    EXPECT_LE(i.residual, 1e-9);
    EXPECT_GE(i.seconds, 0.0);
    EXPECT_EQ(i.method.rfind(method_prefix, 0), 0u) << i.method;
    const bool iterative = kind != "cholmod" && kind != "umfpack" && kind != "auto";
    if (iterative) { EXPECT_GT(i.iterations, 0); }
  }
}

}  // namespace

TEST(LinearSolver, SpdSystem) {
  const SparseMatrix A = grid_operator(20, 0.0);
  check_solves(A, "cholmod", "cholmod");
  check_solves(A, "umfpack", "umfpack");
  check_solves(A, "cg", "cg+ichol");
  check_solves(A, "cg-jacobi", "cg+jacobi");
  check_solves(A, "bicgstab", "bicgstab");
  check_solves(A, "gmres", "gmres");
  check_solves(A, "auto", "auto(cholmod)");
  if (have_petsc_solver()) check_solves(A, "petsc", "petsc(cg+gamg");
}

TEST(LinearSolver, UnsymmetricSystem) {
  const SparseMatrix A = grid_operator(20, 2.0);
  check_solves(A, "umfpack", "umfpack");
  check_solves(A, "bicgstab", "bicgstab");
  check_solves(A, "gmres", "gmres");
  check_solves(A, "auto", "auto(umfpack)");
  if (have_petsc_solver()) check_solves(A, "petsc", "petsc(gmres+bjacobi");
  // Cholesky reads one triangle only: the factorization fails or the backward-error check catches
  // the misuse
  for (double c : {0.5, 2.0}) {
    const SparseMatrix B = grid_operator(20, c);
    auto s = make_solver("cholmod");
    EXPECT_THROW(
        {
          s->factorize(B);
          s->solve(B * Vector::Ones(B.rows()));
        },
        SolverError)
        << c;
  }
}

TEST(LinearSolver, SymmetricIndefiniteFallsBackToLu) {
  SparseMatrix A = grid_operator(6, 0.0);
  A.coeffRef(0, 0) = 1e-3;  // still symmetric with positive diagonal, but indefinite
  A.coeffRef(0, 1) = A.coeffRef(1, 0) = -3.0;
  check_solves(A, "auto", "auto(umfpack)");
}

TEST(LinearSolver, SingularMatrixThrows) {
  const SparseMatrix A = neumann_1d(30);
  Vector b = Vector::Zero(30);
  b[0] = 1;  // not in the range of A
  SolverOptions o;
  o.max_iterations = 500;
  for (const std::string& kind : solver_kinds()) {
    SCOPED_TRACE(kind);
    auto s = make_solver(kind, o);
    EXPECT_THROW(
        {
          s->factorize(A);
          s->solve(b);
        },
        SolverError);
  }
  // zero row/column
  SparseMatrix Z = grid_operator(4, 0.0);
  Z.prune([](Eigen::Index i, Eigen::Index j, double) { return i != 5 && j != 5; });
  EXPECT_THROW(solve_linear(Z, Vector::Ones(16), "cholmod"), SolverError);
  EXPECT_THROW(solve_linear(Z, Vector::Ones(16), "umfpack"), SolverError);
  EXPECT_THROW(solve_linear(Z, Vector::Ones(16), "auto"), SolverError);
  // the diagnosis names UMFPACK's status: a zero pivot, not (as in a 3D solve beyond the int variant's
  // reach, which failed with "out of memory") any failure of the factorisation
  try {
    make_solver("umfpack")->factorize(Z);
    ADD_FAILURE() << "no SolverError";
  } catch (const SolverError& e) {
    EXPECT_NE(std::string(e.what()).find("matrix singular: an exactly zero pivot"), std::string::npos) << e.what();
  }
}

TEST(LinearSolver, BadInput) {
  EXPECT_THROW(make_solver("petsc-someday"), std::invalid_argument);
  if (!have_petsc_solver()) {  // the kind exists only in a PETSc build
    EXPECT_THROW(make_solver("petsc"), std::invalid_argument);
  }
  SparseMatrix R(3, 4);
  EXPECT_THROW(make_solver("umfpack")->factorize(R), SolverError);
  SparseMatrix A = grid_operator(3, 0.0);
  A.coeffRef(2, 2) = NAN;
  EXPECT_THROW(make_solver("cholmod")->factorize(A), SolverError);
  auto s = make_solver("cg");
  EXPECT_THROW(s->solve(Vector::Ones(9)), SolverError);  // not factorized
  s->factorize(grid_operator(3, 0.0));
  EXPECT_THROW(s->solve(Vector::Ones(5)), SolverError);  // wrong size
}

// factorize_partial_and_free (issue 17, one copy of the matrix): the caller's matrix is freed,
// storage and all, and the solves equal those of the kept matrix, also after free_preconditioner
// and a second factorization of the same pattern with new values (PETSc overwrites its own storage).
// Fieldsplit: a saddle-point system with block_size 2 (u_k, p_k interleaved):
// [L + I, B; B^T, -C] with L the 1D Laplacian, B = 0.5 I, C = 0.1 I.
TEST(LinearSolver, FactorizePartialAndFreeLeavesOneCopy) {
  auto saddle = [](int n, double scale) {
    std::vector<Eigen::Triplet<double>> t;
    for (int k = 0; k < n; ++k) {
      t.emplace_back(2 * k, 2 * k, scale * 3.0);
      if (k > 0) t.emplace_back(2 * k, 2 * (k - 1), -scale);
      if (k + 1 < n) t.emplace_back(2 * k, 2 * (k + 1), -scale);
      t.emplace_back(2 * k, 2 * k + 1, 0.5);
      t.emplace_back(2 * k + 1, 2 * k, 0.5);
      t.emplace_back(2 * k + 1, 2 * k + 1, -0.1);
    }
    SparseMatrix A(2 * n, 2 * n);
    A.setFromTriplets(t.begin(), t.end());
    return A;
  };
  std::vector<std::pair<std::string, int>> kinds = {{"umfpack", 1}, {"gmres", 1}};
  if (have_petsc_solver()) kinds.insert(kinds.end(), {{"petsc", 1}, {"fieldsplit", 2}});
  for (const auto& [kind, bs] : kinds) {
    SCOPED_TRACE(kind);
    SolverOptions o;
    o.block_size = bs;
    o.tolerance = 1e-12;
    auto s = make_solver(kind, o);
    for (double scale : {1.0, 2.5}) {  // the second: the same pattern, new values
      const SparseMatrix A = saddle(40, scale);
      const Vector x_exact = Vector::LinSpaced(A.rows(), -1.0, 2.0).array().sin();
      SparseMatrix local = A;
      if (scale != 1.0) s->free_preconditioner();  // fieldsplit: the KSP goes, factorize rebuilds it
      s->factorize_partial_and_free(local);
      EXPECT_EQ(local.rows(), 0);
      EXPECT_EQ(local.nonZeros(), 0);
      EXPECT_EQ(local.data().allocatedSize(), 0);
      const Vector x = s->solve(A * x_exact);
      EXPECT_LT((x - x_exact).norm() / x_exact.norm(), 1e-8) << "scale " << scale;
    }
  }
}
