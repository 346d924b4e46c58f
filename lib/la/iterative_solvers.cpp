#include "la/iterative_solvers.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <unsupported/Eigen/IterativeSolvers>
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "base/error.hpp"
#include "base/format.hpp"
#include "la/block_ilu0.hpp"
#include "la/solver_checks.hpp"

namespace fracfsi {

namespace {

using la_detail::Stopwatch;

class RightPreconditioned;

}  // namespace
}  // namespace fracfsi

namespace Eigen::internal {
template <>
struct traits<fracfsi::RightPreconditioned> : traits<fracfsi::SparseMatrix> {};
}  // namespace Eigen::internal

namespace fracfsi {
namespace {

// The operator A M^-1 of right preconditioning, matrix-free for Eigen's GMRES (Eigen's
// "matrix-free solvers" pattern): GMRES then minimises the true residual |b - A x|, x = M^-1 y,
// so its tolerance is the relative residual |b - A x| / |b| (Saad 2003, Sec. 9.3.2).
class RightPreconditioned : public Eigen::EigenBase<RightPreconditioned> {
 public:
  using Scalar = double;
  using RealScalar = double;
  using StorageIndex = int;
  enum { ColsAtCompileTime = Eigen::Dynamic, MaxColsAtCompileTime = Eigen::Dynamic, IsRowMajor = false };

  RightPreconditioned(const SparseMatrix& A, const BlockIlu0& M) : A_(&A), M_(&M) {}
  Index rows() const { return A_->rows(); }
  Index cols() const { return A_->cols(); }
  template <class Rhs>
  Eigen::Product<RightPreconditioned, Rhs, Eigen::AliasFreeProduct> operator*(const Eigen::MatrixBase<Rhs>& y) const {
    return Eigen::Product<RightPreconditioned, Rhs, Eigen::AliasFreeProduct>(*this, y.derived());
  }
  // dst += alpha A M^-1 y
  template <class Dest, class Rhs>
  void add_product(Dest& dst, const Rhs& y, double alpha) const {
    M_->apply(y, z_);
    dst.noalias() += alpha * (*A_ * z_);
  }

 private:
  const SparseMatrix* A_;
  const BlockIlu0* M_;
  mutable Vector z_;
};

}  // namespace
}  // namespace fracfsi

namespace Eigen::internal {
template <class Rhs>
struct generic_product_impl<fracfsi::RightPreconditioned, Rhs, SparseShape, DenseShape, GemvProduct>
    : generic_product_impl_base<fracfsi::RightPreconditioned, Rhs,
                                generic_product_impl<fracfsi::RightPreconditioned, Rhs>> {
  template <class Dest>
  static void scaleAndAddTo(Dest& dst, const fracfsi::RightPreconditioned& op, const Rhs& y, const double& alpha) {
    op.add_product(dst, y, alpha);
  }
};
}  // namespace Eigen::internal

namespace fracfsi {
namespace {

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
                        format_number(info_.residual) + " (tolerance " + format_number(opt_.tolerance) + ")");
    la_detail::check_finite(x, info_.method);
    if (opt_.residual_check_factor > 0 && !(info_.residual <= opt_.residual_check_factor * opt_.tolerance))
      throw SolverError(info_.method + ": reported convergence but the relative residual is " +
                        format_number(info_.residual) + " (tolerance " + format_number(opt_.tolerance) +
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

// Restarted GMRES (Eigen's, Householder Arnoldi) right-preconditioned by the node-block ILU(0).
// Tolerance: relative residual; restart >= 5; max_iterations 0 -> 3000 (over all restarts). A
// solve that stops at the iteration limit is accepted within 10 x tolerance, as is a converged one.
class BlockIluGmres : public LinearSolver {
 public:
  explicit BlockIluGmres(const SolverOptions& opt) : opt_(opt) {
    info_.method = "gmres+bilu0";
    ilu_.set_block_size(opt.block_size);
    gmres_.set_restart(std::max(5, opt.gmres_restart));
    gmres_.setMaxIterations(opt.max_iterations > 0 ? opt.max_iterations : 3000);
    gmres_.setTolerance(opt.tolerance);
  }

  void factorize(const SparseMatrix& A) override {
    la_detail::check_matrix(A, info_.method);
    Stopwatch sw;
    A_ = A;
    A_.makeCompressed();
    ilu_.compute(A_);
    op_ = std::make_unique<RightPreconditioned>(A_, ilu_);
    gmres_.compute(*op_);
    info_.setup_seconds = sw.seconds();
  }

  // The caller's matrix becomes the solver's (no copy next to it; left empty, as the interface says).
  void factorize_partial_and_free(SparseMatrix& A) override {
    la_detail::check_matrix(A, info_.method);
    free_preconditioner();
    A_.swap(A);
    SparseMatrix().swap(A);
    Stopwatch sw;
    A_.makeCompressed();
    ilu_.compute(A_);
    op_ = std::make_unique<RightPreconditioned>(A_, ilu_);
    gmres_.compute(*op_);
    info_.setup_seconds = sw.seconds();
  }
  // Everything is rebuilt by the next factorize.
  void free_preconditioner() override {
    op_.reset();
    ilu_ = BlockIlu0(opt_.block_size);
    SparseMatrix().swap(A_);
  }

  Vector solve(const Vector& b) override {
    if (!op_) throw SolverError(info_.method + ": solve() without factorize()");
    la_detail::check_rhs(A_, b, info_.method);
    Stopwatch sw;
    const Vector y = gmres_.solve(b);
    Vector x = ilu_.solve(y);
    info_.iterations = int(gmres_.iterations());
    if (!y.allFinite() && gmres_.iterations() > 0) throw SolverError(info_.method + ": breakdown (non-finite residual)");
    la_detail::check_finite(x, info_.method);
    info_.residual = la_detail::relative_residual(A_, x, b);
    info_.seconds = sw.seconds();
    if (!(info_.residual <= 10 * opt_.tolerance))
      throw SolverError(info_.method + ": no convergence after " + std::to_string(info_.iterations) +
                        " iterations, relative residual " + format_number(info_.residual) + " (tolerance " +
                        format_number(opt_.tolerance) + ")");
    return x;
  }

  SolveInfo info() const override { return info_; }

 private:
  SolverOptions opt_;
  SparseMatrix A_;
  BlockIlu0 ilu_;
  std::unique_ptr<RightPreconditioned> op_;
  Eigen::GMRES<RightPreconditioned, Eigen::IdentityPreconditioner> gmres_;
  SolveInfo info_;
};

}  // namespace

std::unique_ptr<LinearSolver> make_block_ilu_gmres_solver(const SolverOptions& opt) {
  return std::make_unique<BlockIluGmres>(opt);
}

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
