// The process's MPI/PETSc state (docs/scale.md). Built without PETSc: one rank, no PETSc options.
// PETSc (and with it MPI) is initialised once per process: eagerly when the tool was started by
// mpirun or given PETSc options, otherwise on the first "petsc" solver; finalised at exit.
#pragma once

#include <string>
#include <vector>

namespace fracfsi {

bool have_petsc();  // built with FRACFSI_HAVE_PETSC
// PETSc options database arguments from the command line (docs/cli.md), set by Options::parse.
void set_petsc_args(const std::vector<std::string>& args);
const std::vector<std::string>& petsc_args();
// True when launched by mpirun with more than one rank (OMPI_COMM_WORLD_SIZE / PMI_SIZE).
bool launched_parallel();
// PetscInitialize with the stored options (idempotent). Throws SolverError without PETSc.
void petsc_initialize();
bool petsc_initialized();
// PetscFinalize if initialised (idempotent). A non-zero exit_code on several ranks aborts them all
// with it instead (a rank that failed alone would leave the others waiting in a collective call).
void petsc_finalize(int exit_code = 0);
// Rank and size of MPI_COMM_WORLD (0 and 1 until initialised; initialises when launched_parallel()).
int mpi_rank();
int mpi_size();
// The maximum of v over the ranks (v itself on one rank): decisions taken from timings stay collective.
double mpi_max(double v);

}  // namespace fracfsi
