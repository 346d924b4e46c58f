#include "la/linear_solver.hpp"

#include <cmath>
#include <map>
#include <stdexcept>

#include "base/error.hpp"
#include "la/direct_solvers.hpp"
#include "la/iterative_solvers.hpp"
#include "la/petsc_solver.hpp"
#include "la/solver_checks.hpp"

namespace fracfsi {

namespace {

// "auto": Cholesky when it looks SPD and the factorization succeeds, otherwise LU.
class AutoSolver : public LinearSolver {
 public:
  explicit AutoSolver(const SolverOptions& opt) : opt_(opt) {}

  void factorize(const SparseMatrix& A) override {
    la_detail::check_matrix(A, "auto");
    if (la_detail::looks_spd(A)) {
      auto c = make_cholmod_solver(opt_);
      if (try_cholmod_factorize(*c, A)) {
        set(std::move(c), "auto(cholmod)");
        return;
      }
    }
    auto u = make_umfpack_solver(opt_);
    u->factorize(A);
    set(std::move(u), "auto(umfpack)");
  }

  Vector solve(const Vector& b) override {
    if (!impl_) throw SolverError("auto: solve() without factorize()");
    return impl_->solve(b);
  }

  SolveInfo info() const override {
    SolveInfo i = impl_ ? impl_->info() : SolveInfo{};
    i.method = method_;
    return i;
  }

 private:
  void set(std::unique_ptr<LinearSolver> s, const char* method) {
    impl_ = std::move(s);
    method_ = method;
  }
  SolverOptions opt_;
  std::unique_ptr<LinearSolver> impl_;
  std::string method_ = "auto";
};

std::map<std::string, SolverFactory>& registered_kinds() {
  static std::map<std::string, SolverFactory> kinds;
  return kinds;
}

std::vector<std::string> builtin_kinds() {
  std::vector<std::string> k = {"auto", "cholmod", "umfpack", "cg", "cg-jacobi", "bicgstab", "gmres"};
  if (have_petsc_solver()) k.push_back("petsc"), k.push_back("fieldsplit");
  return k;
}

}  // namespace

std::vector<std::string> solver_kinds() {
  std::vector<std::string> k = builtin_kinds();
  for (const auto& r : registered_kinds()) k.push_back(r.first);
  return k;
}

void register_solver_kind(const std::string& kind, SolverFactory make) {
  for (const auto& k : builtin_kinds())
    if (k == kind) throw std::invalid_argument("register_solver_kind: '" + kind + "' is a built-in kind");
  registered_kinds()[kind] = std::move(make);
}

std::unique_ptr<LinearSolver> make_solver(const std::string& kind, const SolverOptions& opt) {
  if (kind == "auto") return std::make_unique<AutoSolver>(opt);
  if (kind == "cholmod") return make_cholmod_solver(opt);
  if (kind == "umfpack") return make_umfpack_solver(opt);
  if (kind == "cg") return make_cg_solver(opt, true);
  if (kind == "cg-jacobi") return make_cg_solver(opt, false);
  if (kind == "bicgstab") return make_bicgstab_solver(opt);
  if (kind == "gmres") return make_gmres_solver(opt);
  if (kind == "petsc" && have_petsc_solver()) return make_petsc_solver(opt);
  if (kind == "fieldsplit" && have_petsc_solver()) return make_petsc_fieldsplit_solver(opt);
  if (auto r = registered_kinds().find(kind); r != registered_kinds().end()) return r->second(opt);
  std::string known;
  for (const auto& k : solver_kinds()) known += (known.empty() ? "" : ", ") + k;
  throw std::invalid_argument("make_solver: unknown solver kind '" + kind + "' (known: " + known + ")");
}

Vector solve_linear(const SparseMatrix& A, const Vector& b, const std::string& kind, SolveInfo* info) {
  auto s = make_solver(kind);
  s->factorize(A);
  Vector x = s->solve(b);
  if (info) *info = s->info();
  return x;
}

}  // namespace fracfsi
