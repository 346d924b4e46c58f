// Eigen Krylov solvers behind LinearSolver (use make_solver; declared for the factory).
#pragma once

#include <memory>

#include "la/linear_solver.hpp"

namespace fracfsi {

std::unique_ptr<LinearSolver> make_cg_solver(const SolverOptions& opt, bool incomplete_cholesky);
std::unique_ptr<LinearSolver> make_bicgstab_solver(const SolverOptions& opt);
std::unique_ptr<LinearSolver> make_gmres_solver(const SolverOptions& opt);
// Eigen's GMRES right-preconditioned by the node-block ILU(0) of opt.block_size (la/block_ilu0.hpp);
// the fluid's "gmres-bilu0" (fluid/block_ilu_gmres.hpp).
std::unique_ptr<LinearSolver> make_block_ilu_gmres_solver(const SolverOptions& opt);

}  // namespace fracfsi
