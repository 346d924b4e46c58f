#include "la/direct_solvers.hpp"

#include <Eigen/CholmodSupport>
#include <string>
#include <type_traits>

#include "base/error.hpp"
#include "la/solver_checks.hpp"

namespace fracfsi {

namespace {

using la_detail::Stopwatch;

// Supernodal Cholesky (CHOLMOD); keeps A for the residual, runs checks after each solve. LU is
// la/umfpack_solver.cpp.
template <class Backend>
class DirectSolver : public LinearSolver {
 public:
  DirectSolver(const SolverOptions& opt, std::string name) : opt_(opt) { info_.method = std::move(name); }

  void factorize(const SparseMatrix& A) override {
    if (!try_factorize(A))
      throw SolverError(info_.method + ": factorization failed (" + failure(backend_) + ", n = " +
                        std::to_string(A.rows()) + ", " + std::to_string(A.nonZeros()) + " nonzeros)");
  }

  bool try_factorize(const SparseMatrix& A) {
    la_detail::check_matrix(A, info_.method);
    Stopwatch sw;
    A_ = A;
    A_.makeCompressed();
    configure(backend_);
    compute(backend_, A_);
    info_.setup_seconds = sw.seconds();
    ok_ = backend_.info() == Eigen::Success;
    return ok_;
  }

  Vector solve(const Vector& b) override {
    if (!ok_) throw SolverError(info_.method + ": solve() without successful factorize()");
    la_detail::check_rhs(A_, b, info_.method);
    Stopwatch sw;
    Vector x = backend_.solve(b);
    if (backend_.info() != Eigen::Success) throw SolverError(info_.method + ": solve failed");
    info_.residual = la_detail::check_direct_solution(A_, x, b, opt_.max_backward_error, info_.method);
    info_.seconds = sw.seconds();
    return x;
  }

  SolveInfo info() const override { return info_; }

 private:
  static void configure(Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower>& s) {
    s.cholmod().print = 0;  // "not positive definite" is reported through SolverError instead
  }
  void compute(Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower>& s, const SparseMatrix& A) { s.compute(A); }
  static std::string failure(const Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower>&) {
    return "matrix singular or not positive definite";
  }

  SolverOptions opt_;
  SparseMatrix A_;
  Backend backend_;
  SolveInfo info_;
  bool ok_ = false;
};

using Cholmod = DirectSolver<Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower>>;

}  // namespace

std::unique_ptr<LinearSolver> make_cholmod_solver(const SolverOptions& opt) {
  return std::make_unique<Cholmod>(opt, "cholmod");
}

bool try_cholmod_factorize(LinearSolver& s, const SparseMatrix& A) {
  auto* c = dynamic_cast<Cholmod*>(&s);
  if (!c) throw std::invalid_argument("try_cholmod_factorize: not a cholmod solver");
  return c->try_factorize(A);
}

}  // namespace fracfsi
