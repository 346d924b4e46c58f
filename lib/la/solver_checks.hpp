// Helpers shared by the la/ backends (not part of the public interface).
#pragma once

#include <chrono>
#include <string>

#include "la/types.hpp"

namespace fracfsi::la_detail {

// Throws SolverError unless A is square and finite; `who` prefixes the message.
void check_matrix(const SparseMatrix& A, const std::string& who);
void check_rhs(const SparseMatrix& A, const Vector& b, const std::string& who);
// |b - A x| / |b| (|b| = 0 -> |b - A x|).
double relative_residual(const SparseMatrix& A, const Vector& x, const Vector& b);
// Normwise backward error |b - A x|_inf / (|A|_inf |x|_inf + |b|_inf) (Higham, Accuracy and
// Stability of Numerical Algorithms, 2nd ed., Thm. 7.1).
double backward_error(const SparseMatrix& A, const Vector& x, const Vector& b);
// Symmetric to rounding (|A - A^T|_F <= 1e-12 |A|_F) with a positive diagonal: a Cholesky candidate.
bool looks_spd(const SparseMatrix& A);
// Throws SolverError if x has NaN/Inf.
void check_finite(const Vector& x, const std::string& who);
// A direct solve's result: finite, backward error <= max_backward_error (SolverError otherwise);
// returns the relative residual |b - A x| / |b|.
double check_direct_solution(const SparseMatrix& A, const Vector& x, const Vector& b, double max_backward_error,
                             const std::string& who);

class Stopwatch {
 public:
  Stopwatch() : t0_(std::chrono::steady_clock::now()) {}
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }
 private:
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace fracfsi::la_detail
