#include "fluid/block_ilu_gmres.hpp"

#include <functional>
#include <stdexcept>

#include "base/error.hpp"
#include "la/iterative_solvers.hpp"
#include "la/petsc_solver.hpp"

namespace fracfsi {

std::unique_ptr<LinearSolver> make_block_ilu_gmres(const SolverOptions& opt, int block_size) {
  SolverOptions o = opt;
  o.block_size = block_size;
  return make_block_ilu_gmres_solver(o);
}

namespace {

// "auto" on a direct kind: the LU, unless its factors would not fit the memory limit (predicted by
// the symbolic analysis, la/umfpack_solver.cpp); then the iterative kind, for the rest of the run.
class DirectOrIterative : public LinearSolver {
 public:
  DirectOrIterative(std::unique_ptr<LinearSolver> direct, std::function<std::unique_ptr<LinearSolver>()> iterative)
      : impl_(std::move(direct)), iterative_(std::move(iterative)) {}
  void factorize(const SparseMatrix& A) override {
    try {
      impl_->factorize(A);
    } catch (const FactorMemoryError& e) {
      if (switched_) throw;
      impl_ = iterative_();
      switched_ = true;
      reason_ = e.what();
      impl_->factorize(A);
    }
  }
  Vector solve(const Vector& b) override { return impl_->solve(b); }
  void free_preconditioner() override { impl_->free_preconditioner(); }
  SolveInfo info() const override {
    SolveInfo i = impl_->info();
    if (switched_) i.method += " (auto: " + reason_ + ")";
    return i;
  }

 private:
  std::unique_ptr<LinearSolver> impl_;
  std::function<std::unique_ptr<LinearSolver>()> iterative_;
  bool switched_ = false;
  std::string reason_;
};

}  // namespace

std::string auto_iterative_kind() { return have_petsc_solver() ? "fieldsplit" : "gmres-bilu0"; }

std::unique_ptr<LinearSolver> make_fluid_linear_solver(const std::string& kind, int dim, long num_nodes,
                                                      const SolverOptions& opt, std::string* chosen, bool coupled,
                                                      bool cut) {
  std::string k = kind;
  if (k == "auto") {  // the measured table of docs/fluid.md, "Linear solvers"
    const bool lu_first = coupled || cut;
    const std::string iterative = lu_first ? "gmres-bilu0" : auto_iterative_kind();
    const long limit = lu_first ? kAutoCoupledIterativeNodeLimit : kAutoIterativeNodeLimit;
    k = (dim == 2 || num_nodes <= limit) ? "umfpack" : iterative;
    if (k == "umfpack") {
      if (chosen) *chosen = k;
      return std::make_unique<DirectOrIterative>(make_solver(k, opt), [=] {
        return make_fluid_linear_solver(iterative, dim, num_nodes, opt);
      });
    }
  }
  if (chosen) *chosen = k == "fieldsplit" ? k + " (PETSc " + fieldsplit_options() + ")" : k;
  if (k == "gmres-bilu0") return make_block_ilu_gmres(opt, dim + 1);
  if (k == "petsc" || k == "fieldsplit") {  // rows split by whole nodes, the (d+1) x (d+1) node blocks known to PETSc
    SolverOptions o = opt;
    o.block_size = dim + 1;
    return make_solver(k, o);
  }
  try {
    return make_solver(k, opt);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("option '--linear-solver': ") + e.what() + " or gmres-bilu0");
  }
}

}  // namespace fracfsi
