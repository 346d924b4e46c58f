// The process's MPI/PETSc state (docs/scale.md). Built without PETSc: one rank, no PETSc options.
// PETSc (and with it MPI) is initialised once per process: eagerly when the tool was started by
// mpirun or given PETSc options, otherwise on the first "petsc" solver; finalised at exit.
// Compiled twice (CMakeLists.txt): the tools that never run in parallel link the serial variant
// (no PETSc, no MPI: FRACFSI_HAVE_PETSC undefined), the solvers the mpi variant.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#ifdef FRACFSI_HAVE_PETSC
#ifndef OMPI_SKIP_MPICXX
#define OMPI_SKIP_MPICXX 1  // MPI's C API only, as petscsys.h and hdf5.h include it
#endif
#ifndef MPICH_SKIP_MPICXX
#define MPICH_SKIP_MPICXX 1
#endif
#include <mpi.h>
#endif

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

// Collectives on MPI_COMM_WORLD; on one rank (or without PETSc) they return at once / copy.
void mpi_barrier();
// data[i] = sum over the ranks of data[i], in place, on every rank.
void mpi_sum(double* data, std::size_t n);
// Every rank's `local` concatenated in rank order, on every rank.
std::vector<double> mpi_allgather(const std::vector<double>& local);
std::vector<long long> mpi_allgather(const std::vector<long long>& local);
// send[r] goes to rank r; returns what every rank sent to this one, concatenated in rank order.
std::vector<double> mpi_alltoall(const std::vector<std::vector<double>>& send);
std::vector<long long> mpi_alltoall(const std::vector<std::vector<long long>>& send);
// Rank `root`'s value on every rank.
void mpi_broadcast(std::string& s, int root = 0);
void mpi_broadcast(double* data, std::size_t n, int root = 0);
void mpi_broadcast(std::int64_t* data, std::size_t n, int root = 0);
// Rank `root`'s vector, its size and values, on every rank (the attributes of parallel HDF5 output).
void mpi_broadcast(std::vector<double>& v, int root = 0);
void mpi_broadcast(std::vector<std::int64_t>& v, int root = 0);
void mpi_broadcast(std::vector<std::string>& v, int root = 0);
#ifdef FRACFSI_HAVE_PETSC
// The communicator of the ranks (PETSC_COMM_WORLD) for HDF5's mpio driver (lib/io/h5file.cpp).
MPI_Comm mpi_world_comm();
#endif

}  // namespace fracfsi
