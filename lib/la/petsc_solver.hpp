// make_solver kind "petsc": a PETSc KSP (PETSc 3.18 users manual, ch. "KSP: Linear System
// Solvers") behind LinearSolver. Every rank passes the same (replicated) matrix; the rows are
// distributed over MPI_COMM_WORLD in contiguous blocks of whole nodes (SolverOptions::block_size),
// the solution is gathered back to every rank. Defaults, all overridden by the options database
// (-ksp_type, -pc_type, ...; docs/cli.md): symmetric with a positive diagonal -> CG + GAMG;
// otherwise GMRES(restart), right-preconditioned by block Jacobi with ILU(0) per rank (the
// measured choices, docs/scale.md).
// The KSP's unpreconditioned residual is checked as for the other iterative kinds.
#pragma once

#include <memory>

#include "la/linear_solver.hpp"

namespace fracfsi {

bool have_petsc_solver();  // built with PETSc
std::unique_ptr<LinearSolver> make_petsc_solver(const SolverOptions& opt);
// Kind "fieldsplit": GMRES with the Schur-complement block preconditioner of la/petsc_fieldsplit.hpp
// (opt.block_size = d + 1 interleaved velocity-pressure unknowns, opt.schur_mass the M_p part).
std::unique_ptr<LinearSolver> make_petsc_fieldsplit_solver(const SolverOptions& opt);
// The PETSc options of kind "fieldsplit" ("-name value ..."; "(given)" where the command line sets one).
std::string fieldsplit_options();

}  // namespace fracfsi
