#include "la/petsc_solver.hpp"

#include <cstdio>

#include "base/error.hpp"
#include "base/format.hpp"
#include "base/parallel.hpp"
#include "la/solver_checks.hpp"

#ifdef FRACFSI_HAVE_PETSC
#include <petscksp.h>
#endif

namespace fracfsi {

#ifdef FRACFSI_HAVE_PETSC

namespace {

std::string num(double v) { return format_number(v); }

void check(PetscErrorCode ierr, const char* what) {
  if (ierr != 0) throw SolverError(std::string("petsc: ") + what + " failed (PETSc error " + std::to_string(ierr) + ")");
}

class PetscSolver : public LinearSolver {
 public:
  explicit PetscSolver(const SolverOptions& opt) : opt_(opt) {}
  ~PetscSolver() override { destroy(); }

  void factorize(const SparseMatrix& A) override {
    la_detail::Stopwatch sw;
    la_detail::check_matrix(A, "petsc");
    petsc_initialize();
    destroy_matrix();
    A_ = A;
    const PetscInt n = PetscInt(A.rows());
    const int bs = opt_.block_size > 1 && n % opt_.block_size == 0 ? opt_.block_size : 1;
    // contiguous rows of whole nodes: rank r owns nodes [r*q + min(r, m), ...) of q = nb/size, m = nb%size
    const int size = mpi_size(), rank = mpi_rank();
    const PetscInt nb = n / bs, q = nb / size, m = nb % size;
    rstart_ = bs * (rank * q + std::min<PetscInt>(rank, m));
    const PetscInt nloc = bs * (q + (rank < m ? 1 : 0));
    const Eigen::SparseMatrix<double, Eigen::RowMajor, int> R = A.middleRows(rstart_, nloc);
    std::vector<PetscInt> ia(std::size_t(nloc) + 1), ja(std::size_t(R.nonZeros()));
    std::vector<PetscScalar> va(ja.size());
    for (PetscInt i = 0, k = 0; i < nloc; ++i) {
      ia[std::size_t(i)] = k;
      for (Eigen::SparseMatrix<double, Eigen::RowMajor, int>::InnerIterator it(R, int(i)); it; ++it, ++k)
        ja[std::size_t(k)] = it.col(), va[std::size_t(k)] = it.value();
    }
    ia[std::size_t(nloc)] = PetscInt(R.nonZeros());
    check(MatCreate(PETSC_COMM_WORLD, &M_), "MatCreate");
    check(MatSetSizes(M_, nloc, nloc, n, n), "MatSetSizes");
    check(MatSetType(M_, MATAIJ), "MatSetType");
    check(MatSetBlockSize(M_, bs), "MatSetBlockSize");
    check(MatSeqAIJSetPreallocationCSR(M_, ia.data(), ja.data(), va.data()), "MatSeqAIJSetPreallocationCSR");
    check(MatMPIAIJSetPreallocationCSR(M_, ia.data(), ja.data(), va.data()), "MatMPIAIJSetPreallocationCSR");
    check(MatCreateVecs(M_, &x_, &b_), "MatCreateVecs");
    check(VecScatterCreateToAll(x_, &gather_, &xall_), "VecScatterCreateToAll");
    if (!ksp_) create_ksp(la_detail::looks_spd(A));
    check(KSPSetOperators(ksp_, M_, M_), "KSPSetOperators");
    check(KSPSetUp(ksp_), "KSPSetUp (preconditioner)");
    KSPType kt;
    PCType pt;
    PC pc;
    KSPGetType(ksp_, &kt);
    KSPGetPC(ksp_, &pc);
    PCGetType(pc, &pt);
    info_ = SolveInfo{};
    info_.method = std::string("petsc(") + kt + "+" + pt + (size > 1 ? ", " + std::to_string(size) + " ranks" : "") + ")";
    info_.setup_seconds = sw.seconds();
  }

  Vector solve(const Vector& b) override {
    if (!M_) throw SolverError("petsc: solve() without factorize()");
    la_detail::check_rhs(A_, b, info_.method);
    la_detail::Stopwatch sw;
    PetscInt lo, hi;
    VecGetOwnershipRange(b_, &lo, &hi);
    PetscScalar* pb;
    VecGetArray(b_, &pb);
    for (PetscInt i = lo; i < hi; ++i) pb[i - lo] = b[i];
    VecRestoreArray(b_, &pb);
    check(KSPSolve(ksp_, b_, x_), "KSPSolve");
    KSPConvergedReason reason;
    PetscInt its;
    KSPGetConvergedReason(ksp_, &reason);
    KSPGetIterationNumber(ksp_, &its);
    info_.iterations = int(its);
    check(VecScatterBegin(gather_, x_, xall_, INSERT_VALUES, SCATTER_FORWARD), "VecScatterBegin");
    check(VecScatterEnd(gather_, x_, xall_, INSERT_VALUES, SCATTER_FORWARD), "VecScatterEnd");
    Vector x(b.size());
    const PetscScalar* px;
    VecGetArrayRead(xall_, &px);
    for (Eigen::Index i = 0; i < x.size(); ++i) x[i] = px[i];
    VecRestoreArrayRead(xall_, &px);
    info_.residual = la_detail::relative_residual(A_, x, b);
    info_.seconds = sw.seconds();
    PetscReal rtol, atol, dtol;
    PetscInt maxit;
    KSPGetTolerances(ksp_, &rtol, &atol, &dtol, &maxit);
    if (reason < 0)
      throw SolverError(info_.method + ": no convergence (" + KSPConvergedReasons[reason] + ") after " +
                        std::to_string(its) + " iterations, relative residual " + num(info_.residual) + " (tolerance " +
                        num(rtol) + ")");
    la_detail::check_finite(x, info_.method);
    if (opt_.residual_check_factor > 0 && !(info_.residual <= opt_.residual_check_factor * rtol))
      throw SolverError(info_.method + ": true relative residual " + num(info_.residual) + " after " +
                        std::to_string(its) + " iterations, above " + num(opt_.residual_check_factor) +
                        " x tolerance " + num(rtol) + " (singular system?)");
    return x;
  }

  SolveInfo info() const override { return info_; }

 private:
  // Defaults first, the options database last (KSPSetFromOptions) so that -ksp_*/-pc_* override them.
  void create_ksp(bool spd) {
    check(KSPCreate(PETSC_COMM_WORLD, &ksp_), "KSPCreate");
    PC pc;
    KSPGetPC(ksp_, &pc);
    const PetscInt maxit = opt_.max_iterations > 0 ? opt_.max_iterations : 10000;
    KSPSetTolerances(ksp_, opt_.tolerance, 1e-300, PETSC_DEFAULT, maxit);
    if (spd) {
      KSPSetType(ksp_, KSPCG);
      KSPSetNormType(ksp_, KSP_NORM_UNPRECONDITIONED);
      PCSetType(pc, PCGAMG);  // hypre BoomerAMG: -pc_type hypre (15x slower on the contact steps, docs/scale.md)
    } else {  // BoomerAMG breaks down on the Q1-Q1 SUPG/PSPG Jacobian; fieldsplit/Schur converges but
              // costs 4x block Jacobi + ILU(0) (docs/scale.md)
      KSPSetType(ksp_, KSPGMRES);
      KSPGMRESSetRestart(ksp_, opt_.gmres_restart);
      KSPSetPCSide(ksp_, PC_RIGHT);
      PCSetType(pc, PCBJACOBI);  // ILU(0) per rank
    }
    check(KSPSetFromOptions(ksp_), "KSPSetFromOptions");
  }
  void destroy_matrix() {
    if (!petsc_initialized()) return;
    if (gather_) VecScatterDestroy(&gather_);
    if (xall_) VecDestroy(&xall_);
    if (x_) VecDestroy(&x_);
    if (b_) VecDestroy(&b_);
    if (M_) MatDestroy(&M_);
  }
  void destroy() {
    destroy_matrix();
    if (ksp_ && petsc_initialized()) KSPDestroy(&ksp_);
  }

  SolverOptions opt_;
  SparseMatrix A_;
  Mat M_ = nullptr;
  Vec x_ = nullptr, b_ = nullptr, xall_ = nullptr;
  VecScatter gather_ = nullptr;
  KSP ksp_ = nullptr;
  PetscInt rstart_ = 0;
  SolveInfo info_;
};

}  // namespace

bool have_petsc_solver() { return true; }
std::unique_ptr<LinearSolver> make_petsc_solver(const SolverOptions& opt) { return std::make_unique<PetscSolver>(opt); }

#else

bool have_petsc_solver() { return false; }
std::unique_ptr<LinearSolver> make_petsc_solver(const SolverOptions&) {
  throw SolverError("solver kind 'petsc': this fracfsi was built without PETSc (cmake -DFRACFSI_WITH_PETSC=ON)");
}

#endif

}  // namespace fracfsi
