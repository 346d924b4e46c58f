#include "la/solver_checks.hpp"

#include <cmath>

#include "base/error.hpp"

namespace fracfsi::la_detail {

void check_matrix(const SparseMatrix& A, const std::string& who) {
  if (A.rows() != A.cols())
    throw SolverError(who + ": matrix is not square (" + std::to_string(A.rows()) + " x " +
                      std::to_string(A.cols()) + ")");
  if (A.rows() == 0) throw SolverError(who + ": empty matrix");
  for (int k = 0; k < A.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(A, k); it; ++it)
      if (!std::isfinite(it.value()))
        throw SolverError(who + ": matrix entry (" + std::to_string(it.row()) + ", " +
                          std::to_string(it.col()) + ") is not finite");
}

void check_rhs(const SparseMatrix& A, const Vector& b, const std::string& who) {
  if (b.size() != A.rows())
    throw SolverError(who + ": right-hand side has size " + std::to_string(b.size()) +
                      ", matrix has " + std::to_string(A.rows()) + " rows");
  if (!b.allFinite()) throw SolverError(who + ": right-hand side is not finite");
}

bool looks_spd(const SparseMatrix& A) {
  if (A.rows() != A.cols()) return false;
  for (Eigen::Index i = 0; i < A.rows(); ++i)
    if (!(A.coeff(i, i) > 0)) return false;
  const SparseMatrix At = A.transpose();
  return (A - At).norm() <= 1e-12 * A.norm();
}

double relative_residual(const SparseMatrix& A, const Vector& x, const Vector& b) {
  const double r = (b - A * x).norm(), nb = b.norm();
  return nb > 0 ? r / nb : r;
}

double backward_error(const SparseMatrix& A, const Vector& x, const Vector& b) {
  Vector rowsum = Vector::Zero(A.rows());
  for (int k = 0; k < A.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(A, k); it; ++it) rowsum[it.row()] += std::abs(it.value());
  const double denom = rowsum.maxCoeff() * x.lpNorm<Eigen::Infinity>() + b.lpNorm<Eigen::Infinity>();
  const double r = (b - A * x).lpNorm<Eigen::Infinity>();
  return denom > 0 ? r / denom : r;
}

void check_finite(const Vector& x, const std::string& who) {
  if (!x.allFinite()) throw SolverError(who + ": solution is not finite (singular matrix?)");
}

double check_direct_solution(const SparseMatrix& A, const Vector& x, const Vector& b, double max_backward_error,
                             const std::string& who) {
  check_finite(x, who);
  const double be = backward_error(A, x, b);
  if (!(be <= max_backward_error))
    throw SolverError(who + ": inaccurate solution, backward error " + std::to_string(be) +
                      " (matrix singular or nearly so)");
  return relative_residual(A, x, b);
}

}  // namespace fracfsi::la_detail
