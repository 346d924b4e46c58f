#include "base/parallel.hpp"

#include <cstdlib>
#include <stdexcept>
#include <type_traits>

#include "base/error.hpp"

#ifdef FRACFSI_HAVE_PETSC
#include <petscsys.h>
#endif

namespace fracfsi {

namespace {
std::vector<std::string>& args_store() {
  static std::vector<std::string> a;
  return a;
}
bool initialized = false, finalized = false;
}  // namespace

bool have_petsc() {
#ifdef FRACFSI_HAVE_PETSC
  return true;
#else
  return false;
#endif
}

void set_petsc_args(const std::vector<std::string>& args) { args_store() = args; }
const std::vector<std::string>& petsc_args() { return args_store(); }

bool launched_parallel() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const char* s = std::getenv(v)) return std::atoi(s) > 1;
  return false;
}

bool petsc_initialized() { return initialized && !finalized; }

void petsc_initialize() {
#ifdef FRACFSI_HAVE_PETSC
  if (initialized) {
    if (finalized) throw SolverError("PETSc used after PetscFinalize");
    return;
  }
  static std::vector<std::string> storage;
  static std::vector<char*> argv;
  storage = {"fracfsi"};
  for (const auto& a : args_store()) storage.push_back(a);
  for (auto& s : storage) argv.push_back(s.data());
  argv.push_back(nullptr);
  int argc = int(storage.size());
  char** pargv = argv.data();
  if (PetscInitialize(&argc, &pargv, nullptr, nullptr) != 0) throw SolverError("PetscInitialize failed");
  initialized = true;
#elif defined(FRACFSI_PETSC_IN_BUILD)
  // The serial variant in a build with PETSc (CMakeLists.txt): this tool never solves in parallel.
  throw SolverError("this tool is linked without PETSc and MPI; the solvers (solve-fluid, solve-contact, "
                    "fsi-step, assemble-transfer, refine-by-indicator) have them");
#else
  throw SolverError("this fracfsi was built without PETSc (cmake -DFRACFSI_WITH_PETSC=ON)");
#endif
}

void petsc_finalize(int exit_code) {
#ifdef FRACFSI_HAVE_PETSC
  if (!petsc_initialized()) return;
  if (exit_code != 0 && mpi_size() > 1) MPI_Abort(PETSC_COMM_WORLD, exit_code);
  PetscInt unused = 0;
  PetscOptionsAllUsed(nullptr, &unused);
  if (unused > 0 && mpi_rank() == 0) PetscOptionsLeft(nullptr);  // names a mistyped PETSc option
  finalized = true;
  PetscFinalize();
#else
  (void)exit_code;
#endif
}

#ifdef FRACFSI_HAVE_PETSC
namespace {
// MPI_Comm_rank / MPI_Comm_size of the world, `serial` before PETSc is up (initialising it under mpirun).
int world(int (*query)(MPI_Comm, int*), int serial) {
  if (!petsc_initialized() && launched_parallel() && !finalized) petsc_initialize();
  if (!petsc_initialized()) return serial;
  int v = serial;
  query(PETSC_COMM_WORLD, &v);
  return v;
}
}  // namespace
#endif

int mpi_rank() {
#ifdef FRACFSI_HAVE_PETSC
  return world(MPI_Comm_rank, 0);
#else
  return 0;
#endif
}

int mpi_size() {
#ifdef FRACFSI_HAVE_PETSC
  return world(MPI_Comm_size, 1);
#else
  return 1;
#endif
}

double mpi_max(double v) {
#ifdef FRACFSI_HAVE_PETSC
  if (mpi_size() > 1) {
    double m = v;
    MPI_Allreduce(&v, &m, 1, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD);
    return m;
  }
#endif
  return v;
}

void mpi_barrier() {
#ifdef FRACFSI_HAVE_PETSC
  if (mpi_size() > 1) MPI_Barrier(PETSC_COMM_WORLD);
#endif
}

void mpi_sum(double* data, std::size_t n) {
#ifdef FRACFSI_HAVE_PETSC
  if (mpi_size() > 1 && n > 0) MPI_Allreduce(MPI_IN_PLACE, data, int(n), MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
#else
  (void)data, (void)n;
#endif
}

namespace {
template <class T>
std::vector<T> allgather(const std::vector<T>& local, [[maybe_unused]] int mpi_type) {
#ifdef FRACFSI_HAVE_PETSC
  const int size = mpi_size();
  if (size > 1) {
    const MPI_Datatype type = mpi_type == 0 ? MPI_DOUBLE : MPI_LONG_LONG;
    int n = int(local.size());
    std::vector<int> counts(static_cast<std::size_t>(size)), displs(static_cast<std::size_t>(size), 0);
    MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, PETSC_COMM_WORLD);
    for (int r = 1; r < size; ++r) displs[std::size_t(r)] = displs[std::size_t(r) - 1] + counts[std::size_t(r) - 1];
    std::vector<T> all(std::size_t(displs.back() + counts.back()));
    MPI_Allgatherv(local.data(), n, type, all.data(), counts.data(), displs.data(), type, PETSC_COMM_WORLD);
    return all;
  }
#endif
  return local;
}
}  // namespace

namespace {
template <class T>
std::vector<T> alltoall(const std::vector<std::vector<T>>& send, [[maybe_unused]] int mpi_type) {
  const int size = mpi_size();
  if (int(send.size()) != size) throw std::invalid_argument("mpi_alltoall: one send buffer per rank");
#ifdef FRACFSI_HAVE_PETSC
  if (size > 1) {
    const MPI_Datatype type = mpi_type == 0 ? MPI_DOUBLE : MPI_LONG_LONG;
    std::vector<int> scount(static_cast<std::size_t>(size)), rcount(scount), sdispl(scount), rdispl(scount);
    std::vector<T> flat;
    for (int r = 0; r < size; ++r) {
      sdispl[std::size_t(r)] = int(flat.size());
      scount[std::size_t(r)] = int(send[std::size_t(r)].size());
      flat.insert(flat.end(), send[std::size_t(r)].begin(), send[std::size_t(r)].end());
    }
    MPI_Alltoall(scount.data(), 1, MPI_INT, rcount.data(), 1, MPI_INT, PETSC_COMM_WORLD);
    for (int r = 1; r < size; ++r) rdispl[std::size_t(r)] = rdispl[std::size_t(r) - 1] + rcount[std::size_t(r) - 1];
    std::vector<T> recv(std::size_t(rdispl.back() + rcount.back()));
    MPI_Alltoallv(flat.data(), scount.data(), sdispl.data(), type, recv.data(), rcount.data(), rdispl.data(), type,
                  PETSC_COMM_WORLD);
    return recv;
  }
#endif
  return send[0];
}
}  // namespace

std::vector<double> mpi_alltoall(const std::vector<std::vector<double>>& send) { return alltoall(send, 0); }
std::vector<long long> mpi_alltoall(const std::vector<std::vector<long long>>& send) { return alltoall(send, 1); }

std::vector<double> mpi_allgather(const std::vector<double>& local) { return allgather(local, 0); }
std::vector<long long> mpi_allgather(const std::vector<long long>& local) { return allgather(local, 1); }

void mpi_broadcast([[maybe_unused]] std::string& s, [[maybe_unused]] int root) {
#ifdef FRACFSI_HAVE_PETSC
  if (mpi_size() > 1) {
    unsigned long long n = s.size();
    MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, root, PETSC_COMM_WORLD);
    s.resize(std::size_t(n));
    if (n) MPI_Bcast(s.data(), int(n), MPI_CHAR, root, PETSC_COMM_WORLD);
  }
#endif
}

void mpi_broadcast(double* data, std::size_t n, [[maybe_unused]] int root) {
#ifdef FRACFSI_HAVE_PETSC
  if (mpi_size() > 1 && n > 0) MPI_Bcast(data, int(n), MPI_DOUBLE, root, PETSC_COMM_WORLD);
#else
  (void)data, (void)n;
#endif
}

void mpi_broadcast(std::int64_t* data, std::size_t n, [[maybe_unused]] int root) {
#ifdef FRACFSI_HAVE_PETSC
  if (mpi_size() > 1 && n > 0) MPI_Bcast(data, int(n), MPI_INT64_T, root, PETSC_COMM_WORLD);
#else
  (void)data, (void)n;
#endif
}

namespace {
template <class T>
void broadcast_vector(std::vector<T>& v, int root) {
  if (mpi_size() == 1) return;
  std::int64_t n = std::int64_t(v.size());
  mpi_broadcast(&n, 1, root);
  v.resize(std::size_t(n));
  if constexpr (std::is_same_v<T, std::string>) {
    for (auto& s : v) mpi_broadcast(s, root);
  } else {
    mpi_broadcast(v.data(), v.size(), root);
  }
}
}  // namespace

void mpi_broadcast(std::vector<double>& v, int root) { broadcast_vector(v, root); }
void mpi_broadcast(std::vector<std::int64_t>& v, int root) { broadcast_vector(v, root); }
void mpi_broadcast(std::vector<std::string>& v, int root) { broadcast_vector(v, root); }

#ifdef FRACFSI_HAVE_PETSC
MPI_Comm mpi_world_comm() {
  mpi_size();  // initialises PETSc under mpirun
  return PETSC_COMM_WORLD;
}
#endif

}  // namespace fracfsi
