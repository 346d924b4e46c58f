// SuiteSparse direct solvers behind LinearSolver (use make_solver; declared for the factory).
#pragma once

#include <memory>

#include "la/linear_solver.hpp"

namespace fracfsi {

std::unique_ptr<LinearSolver> make_cholmod_solver(const SolverOptions& opt);  // SPD, supernodal LLT
std::unique_ptr<LinearSolver> make_umfpack_solver(const SolverOptions& opt);  // LU

// Cholesky attempt used by "auto": false (no throw) if A is not positive definite.
bool try_cholmod_factorize(LinearSolver& cholmod_solver, const SparseMatrix& A);

}  // namespace fracfsi
