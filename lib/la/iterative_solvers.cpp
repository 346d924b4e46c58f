#include "la/iterative_solvers.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <unsupported/Eigen/IterativeSolvers>
#include <cmath>
#include <string>

#include "base/error.hpp"
#include "la/solver_checks.hpp"

namespace fracfsi {

namespace {

using la_detail::Stopwatch;

const char* status(Eigen::ComputationInfo i) {
  switch (i) {
    case Eigen::Success: return "success";
    case Eigen::NumericalIssue: return "numerical issue (breakdown or indefinite preconditioner)";
    case Eigen::NoConvergence: return "no convergence";
    case Eigen::InvalidInput: return "invalid input";
  }
  return "unknown";
}

template <class Backend>
class IterativeSolver : public LinearSolver {
 public:
  IterativeSolver(const SolverOptions& opt, std::string name) : opt_(opt) { info_.method = std::move(name); }

  void factorize(const SparseMatrix& A) override {
    la_detail::check_matrix(A, info_.method);
    Stopwatch sw;
    A_ = A;  // Eigen's solvers keep a reference to the matrix: it must live in the solver
    A_.makeCompressed();
    backend_.setTolerance(opt_.tolerance);
    if (opt_.max_iterations > 0) backend_.setMaxIterations(opt_.max_iterations);
    configure(backend_);
    backend_.compute(A_);
    info_.setup_seconds = sw.seconds();
    if (backend_.info() != Eigen::Success)
      throw SolverError(info_.method + ": preconditioner setup failed: " + status(backend_.info()));
    ready_ = true;
  }

  Vector solve(const Vector& b) override {
    if (!ready_) throw SolverError(info_.method + ": solve() without factorize()");
    la_detail::check_rhs(A_, b, info_.method);
    Stopwatch sw;
    Vector x = backend_.solve(b);
    info_.seconds = sw.seconds();
    info_.iterations = static_cast<int>(backend_.iterations());
    info_.residual = x.allFinite() ? la_detail::relative_residual(A_, x, b) : NAN;
    if (backend_.info() != Eigen::Success)
      throw SolverError(info_.method + ": " + status(backend_.info()) + " after " +
                        std::to_string(info_.iterations) + " iterations, relative residual " +
                        std::to_string(info_.residual) + " (tolerance " + std::to_string(opt_.tolerance) + ")");
    la_detail::check_finite(x, info_.method);
    if (opt_.residual_check_factor > 0 && !(info_.residual <= opt_.residual_check_factor * opt_.tolerance))
      throw SolverError(info_.method + ": reported convergence but the relative residual is " +
                        std::to_string(info_.residual) + " (tolerance " + std::to_string(opt_.tolerance) +
                        "; singular matrix?)");
    return x;
  }

  SolveInfo info() const override { return info_; }

 private:
  template <class B>
  void configure(B&) {}
  template <class M>
  void configure(Eigen::BiCGSTAB<SparseMatrix, M>& s) {
    s.preconditioner().setDroptol(opt_.ilut_drop_tolerance);
    s.preconditioner().setFillfactor(opt_.ilut_fill_factor);
  }
  template <class M>
  void configure(Eigen::GMRES<SparseMatrix, M>& s) {
    s.set_restart(opt_.gmres_restart);
    s.preconditioner().setDroptol(opt_.ilut_drop_tolerance);
    s.preconditioner().setFillfactor(opt_.ilut_fill_factor);
  }

  SolverOptions opt_;
  SparseMatrix A_;
  Backend backend_;
  SolveInfo info_;
  bool ready_ = false;
};

using CgIchol = Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper,
                                         Eigen::IncompleteCholesky<double>>;
using CgJacobi = Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper,
                                          Eigen::DiagonalPreconditioner<double>>;
using Bicgstab = Eigen::BiCGSTAB<SparseMatrix, Eigen::IncompleteLUT<double, int>>;
using Gmres = Eigen::GMRES<SparseMatrix, Eigen::IncompleteLUT<double, int>>;

}  // namespace

std::unique_ptr<LinearSolver> make_cg_solver(const SolverOptions& opt, bool incomplete_cholesky) {
  if (incomplete_cholesky) return std::make_unique<IterativeSolver<CgIchol>>(opt, "cg+ichol");
  return std::make_unique<IterativeSolver<CgJacobi>>(opt, "cg+jacobi");
}

std::unique_ptr<LinearSolver> make_bicgstab_solver(const SolverOptions& opt) {
  return std::make_unique<IterativeSolver<Bicgstab>>(opt, "bicgstab+ilut");
}

std::unique_ptr<LinearSolver> make_gmres_solver(const SolverOptions& opt) {
  return std::make_unique<IterativeSolver<Gmres>>(opt, "gmres+ilut");
}

}  // namespace fracfsi
