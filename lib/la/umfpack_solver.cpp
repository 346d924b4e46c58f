// "umfpack": sparse LU through UMFPACK's C interface (umfpack_dl_*, SuiteSparse), so that the
// symbolic analysis is kept while the pattern does not change (Newton steps, coupling iterations),
// the fill-reducing ordering is chosen, and the factors' memory is estimated before they are built.
//
// Ordering (Davis, UMFPACK User Guide 5.7, "UMFPACK_ORDERING"): the default AMD on A+A' fills 3D
// stabilised Stokes systems badly (18^3 hex box, 27k unknowns: 46M nonzeros in L+U, 60 s);
// UMFPACK_ORDERING_CHOLMOD tries AMD and takes METIS nested dissection where the fill is high
// (the same box: 27M nonzeros, 7 s).
#include <suitesparse/umfpack.h>

#include <algorithm>
#include <string>
#include <vector>

#include "base/error.hpp"
#include "base/memory_limit.hpp"
#include "base/resources.hpp"
#include "la/direct_solvers.hpp"
#include "la/solver_checks.hpp"

namespace fracfsi {

namespace {

using la_detail::Stopwatch;
using Long = SuiteSparse_long;

int ordering_code(const std::string& o) {
  if (o == "auto") return UMFPACK_ORDERING_CHOLMOD;
  if (o == "amd") return UMFPACK_ORDERING_AMD;
  if (o == "metis") return UMFPACK_ORDERING_METIS;
  throw UsageError("unknown direct-solver ordering '" + o + "' (auto, amd, metis)");
}

std::string status_text(int status) {
  switch (status) {
    case UMFPACK_WARNING_singular_matrix: return "matrix singular: an exactly zero pivot";
    case UMFPACK_ERROR_out_of_memory: return "out of memory";
    case UMFPACK_ERROR_invalid_matrix: return "invalid matrix";
    default: return "UMFPACK status " + std::to_string(status);
  }
}

class UmfpackSolver : public LinearSolver {
 public:
  explicit UmfpackSolver(const SolverOptions& opt) : opt_(opt) {
    info_.method = "umfpack";
    umfpack_dl_defaults(control_);
    control_[UMFPACK_PRL] = 0;
    control_[UMFPACK_ORDERING] = ordering_code(opt.ordering);
  }
  ~UmfpackSolver() override { release(); }
  UmfpackSolver(const UmfpackSolver&) = delete;
  UmfpackSolver& operator=(const UmfpackSolver&) = delete;

  void factorize(const SparseMatrix& A) override {
    la_detail::check_matrix(A, info_.method);
    Stopwatch sw;
    A_ = A;
    A_.makeCompressed();
    if (!same_pattern()) analyse();
    check_memory();
    if (numeric_) umfpack_dl_free_numeric(&numeric_);
    const int st = umfpack_dl_numeric(Ap_.data(), Ai_.data(), A_.valuePtr(), symbolic_, &numeric_, control_, info_arr_);
    if (st != UMFPACK_OK) {
      if (numeric_) umfpack_dl_free_numeric(&numeric_);
      throw SolverError(info_.method + ": factorization failed (" + status_text(st) + ", n = " +
                        std::to_string(A_.rows()) + ", " + std::to_string(A_.nonZeros()) + " nonzeros)");
    }

    info_.factor_nonzeros = std::int64_t(info_arr_[UMFPACK_LNZ] + info_arr_[UMFPACK_UNZ]);
    info_.setup_seconds = sw.seconds();
  }

  Vector solve(const Vector& b) override {
    if (!numeric_) throw SolverError(info_.method + ": solve() without successful factorize()");
    la_detail::check_rhs(A_, b, info_.method);
    Stopwatch sw;
    Vector x(b.size());
    const int st = umfpack_dl_solve(UMFPACK_A, Ap_.data(), Ai_.data(), A_.valuePtr(), x.data(), b.data(), numeric_,
                                    control_, info_arr_);
    if (st != UMFPACK_OK) throw SolverError(info_.method + ": solve failed (" + status_text(st) + ")");
    info_.residual = la_detail::check_direct_solution(A_, x, b, opt_.max_backward_error, info_.method);
    info_.seconds = sw.seconds();
    return x;
  }

  SolveInfo info() const override { return info_; }

  // The numeric factors and the copy of A go; the symbolic analysis stays for the next factorize.
  void free_preconditioner() override {
    if (numeric_) umfpack_dl_free_numeric(&numeric_);
    numeric_ = nullptr;
    SparseMatrix().swap(A_);
  }

 private:
  // The pattern of A_ equals the analysed one: keep the symbolic factorization.
  bool same_pattern() const {
    if (!symbolic_ || Ap_.size() != size_t(A_.outerSize()) + 1) return false;
    return std::equal(Ap_.begin(), Ap_.end(), A_.outerIndexPtr()) &&
           std::equal(Ai_.begin(), Ai_.end(), A_.innerIndexPtr());
  }

  void analyse() {
    release();
    Ap_.assign(A_.outerIndexPtr(), A_.outerIndexPtr() + A_.outerSize() + 1);
    Ai_.assign(A_.innerIndexPtr(), A_.innerIndexPtr() + A_.nonZeros());
    const int st = umfpack_dl_symbolic(A_.rows(), A_.cols(), Ap_.data(), Ai_.data(), A_.valuePtr(), &symbolic_,
                                       control_, info_arr_);
    if (st != UMFPACK_OK) {
      symbolic_ = nullptr;
      throw SolverError(info_.method + ": symbolic analysis failed (" + status_text(st) + ")");
    }
    ++info_.symbolic_analyses;
    // The predicted nonzeros of L and U at 8 bytes of value and 8 of index each, with a margin for
    // the frontal work space. The symmetric strategy (the stabilised fluid systems: a nonzero
    // diagonal) pivots on the diagonal of the ordered A + A': its count without off-diagonal pivots,
    // UMFPACK_SYMMETRIC_LUNZ, is the estimate (18^3 Stokes box: 34.0 M predicted, 27.5 M in the
    // factors; the bound LNZ_ESTIMATE + UNZ_ESTIMATE says 143 M, 5x too many, and refused the
    // 36^3 box at 77.6 GiB). Otherwise the bound under the symbolic's column order.
    const bool symmetric = info_arr_[UMFPACK_STRATEGY_USED] == UMFPACK_STRATEGY_SYMMETRIC &&
                           info_arr_[UMFPACK_SYMMETRIC_LUNZ] > 0;
    const double nz = symmetric ? info_arr_[UMFPACK_SYMMETRIC_LUNZ]
                                : info_arr_[UMFPACK_LNZ_ESTIMATE] + info_arr_[UMFPACK_UNZ_ESTIMATE];
    estimate_bytes_ = std::int64_t(1.25 * 16.0 * nz);
    info_.memory_estimate_bytes = estimate_bytes_;
  }

  // Refuse a factorization that does not fit (the kernel's OOM killer would end the run).
  void check_memory() const {
    const MemoryLimit lim = memory_limit();
    if (lim.bytes > 0 && estimate_bytes_ > lim.bytes)
      throw FactorMemoryError(info_.method + ": the LU factors need about " + human_bytes(estimate_bytes_) +
                        " (UMFPACK's symbolic estimate), more than the " + human_bytes(lim.bytes) +
                        " available (" + lim.source + "); use an iterative --linear-solver");
  }

  void release() {
    if (numeric_) umfpack_dl_free_numeric(&numeric_);
    if (symbolic_) umfpack_dl_free_symbolic(&symbolic_);
    numeric_ = symbolic_ = nullptr;
  }

  SolverOptions opt_;
  SparseMatrix A_;
  std::vector<Long> Ap_, Ai_;  // UMFPACK's long-index copy of the pattern of A_
  double control_[UMFPACK_CONTROL];
  double info_arr_[UMFPACK_INFO];
  void* symbolic_ = nullptr;
  void* numeric_ = nullptr;
  std::int64_t estimate_bytes_ = 0;
  SolveInfo info_;
};

}  // namespace

std::unique_ptr<LinearSolver> make_umfpack_solver(const SolverOptions& opt) {
  return std::make_unique<UmfpackSolver>(opt);
}

}  // namespace fracfsi
