// Narrow linear-solver interface: assembly never sees the backend, so a PETSc backend can be
// added as one more make_solver kind.
//
// Kinds: "cholmod"   sparse supernodal Cholesky (SPD),            Eigen::CholmodSupernodalLLT
//        "umfpack"   sparse LU (any non-singular),                  UMFPACK (la/umfpack_solver.cpp)
//        "cg"        conjugate gradients + incomplete Cholesky (SPD)
//        "cg-jacobi" conjugate gradients + diagonal preconditioner (SPD)
//        "bicgstab"  BiCGSTAB + ILUT (unsymmetric)
//        "gmres"     restarted GMRES + ILUT (unsymmetric), Eigen unsupported module
//        "auto"      symmetric with positive diagonal -> cholmod, else (or if Cholesky fails) umfpack
//        "petsc"     PETSc KSP, distributed over the MPI ranks (built with PETSc only; petsc_solver.hpp)
//        "fieldsplit" GMRES + a Schur-complement block preconditioner of a saddle-point system with
//                    block_size - 1 velocity and 1 pressure unknowns per node (PETSc; petsc_solver.hpp)
// Failure (factorization or iteration not successful, non-finite solution, direct-solve backward
// error or iterative true residual above the SolverOptions limits) throws fracfsi::SolverError.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "base/error.hpp"
#include "la/types.hpp"

namespace fracfsi {

// A direct factorization refused before it started because its predicted memory exceeds the
// limit (base/memory_limit): "auto" choices take an iterative path instead.
struct FactorMemoryError : SolverError {
  using SolverError::SolverError;
};

struct SolveInfo {
  int iterations = 0;          // 0 for direct solvers
  double residual = 0;         // relative residual |b - A x| / |b| of the last solve
  double seconds = 0;          // wall time of the last solve
  double setup_seconds = 0;    // wall time of the last factorize (analysis + factorization)
  std::string method;          // e.g. "cholmod", "auto(umfpack)", "cg+ichol"
  std::int64_t factor_nonzeros = 0;        // umfpack: nonzeros of L + U
  std::int64_t memory_estimate_bytes = 0;  // umfpack: the factors' predicted memory (symbolic analysis)
  int symbolic_analyses = 0;               // umfpack: symbolic analyses so far (1 while the pattern is kept)
};

struct SolverOptions {
  double tolerance = 1e-10;          // iterative: relative residual |r|/|b|
  int max_iterations = 0;            // iterative: 0 = backend default (2n, resp. n)
  int gmres_restart = 50;
  double ilut_drop_tolerance = 1e-4; // bicgstab/gmres preconditioner
  int ilut_fill_factor = 10;
  double max_backward_error = 1e-8;  // direct: |b - A x|_inf / (|A|_inf |x|_inf + |b|_inf) above this -> SolverError
  // iterative: true |b - A x| / |b| above factor * tolerance -> SolverError (GMRES measures the
  // preconditioned residual and stops "successfully" on singular systems); 0 disables the check
  double residual_check_factor = 100;
  std::string ordering = "auto";  // umfpack: auto (AMD, METIS where AMD fills badly), amd, metis
  int block_size = 1;  // dofs per node, interleaved (petsc: MatSetBlockSize, rows split by whole nodes)
  // petsc: the rank owning each node (block of block_size rows), e.g. a METIS partition; empty =
  // contiguous ranges of whole nodes
  std::vector<int> node_rank;
  // fieldsplit: the pressure mass part of the Schur preconditioner, a scalar nodal matrix (one row
  // per node), e.g. fluid/schur_preconditioner's M_p / (mu + rho tau_C); called on the first
  // factorize. Empty: the pressure block alone (not h-robust).
  std::function<SparseMatrix()> schur_mass;
};

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  // Analyse and factorize (direct) or set up the preconditioner (iterative). The solver keeps its
  // own copy of A (residual checks, iterative products); A may be freed afterwards.
  virtual void factorize(const SparseMatrix& A) = 0;
  virtual Vector solve(const Vector& b) = 0;
  virtual SolveInfo info() const = 0;
  // Distributed assembly (docs/scale.md): every rank passes the contributions of its own elements
  // (global numbering, same size as A); the solver sums them over the ranks. b of solve() is the
  // whole right-hand side on every rank, and so is the solution. Kinds without it: only one rank.
  virtual bool supports_partial() const { return false; }
  virtual void factorize_partial(const SparseMatrix& local) { factorize(local); }
  // factorize_partial that frees `local` (left empty) as soon as the solver holds its own copy of
  // the values, before the preconditioner is set up: the caller's matrix and the solver's are then
  // never both alive next to the preconditioner (issue 17's memory target; petsc_solver.cpp).
  virtual void factorize_partial_and_free(SparseMatrix& local) {
    factorize_partial(local);
    SparseMatrix().swap(local);  // (assigning an empty matrix keeps Eigen's allocation)
  }
  // Frees what the next factorize rebuilds anyway (fieldsplit: the KSP with its AMG hierarchies and
  // Krylov space; umfpack: the numeric factors, its symbolic analysis stays), so that the caller
  // assembles its next matrix without them; solve() then needs a factorize first. Other kinds: nothing.
  virtual void free_preconditioner() {}
};

// Throws std::invalid_argument for an unknown kind.
std::unique_ptr<LinearSolver> make_solver(const std::string& kind, const SolverOptions& opt = {});
std::vector<std::string> solver_kinds();

// One more kind for make_solver and solver_kinds(), e.g. a benchmark's backend that records the
// systems a solver class hands it (bench/la/bench_gmres.cpp). Replaces a registered kind of the
// same name; the built-in kinds cannot be replaced.
using SolverFactory = std::function<std::unique_ptr<LinearSolver>(const SolverOptions&)>;
void register_solver_kind(const std::string& kind, SolverFactory make);

// One-shot convenience: factorize + solve.
Vector solve_linear(const SparseMatrix& A, const Vector& b, const std::string& kind = "auto",
                    SolveInfo* info = nullptr);

}  // namespace fracfsi
