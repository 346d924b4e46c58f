// DofConstraints::condense (fe/hanging_constraints.hpp) for the homogeneous case, computed column by
// column: (P^T A P + s I_c) y = P^T b without the sparse products' temporaries (Eigen's A * P and
// P^T (A P) each hold their result twice while sorting it: about five copies of the matrix at once,
// the peak of a cut-cell solve on a refined mesh, docs/fluid.md "Cut cells"). Here only A and the
// result are alive. The arithmetic is the products': every entry is summed in the same order (over
// the inner index k of each product, ascending), so the result is the same matrix, bit for bit.
#pragma once

#include "fe/hanging_constraints.hpp"
#include "la/types.hpp"

namespace fracfsi {

// As c.condense(A, b, true): A (square, column-major) is replaced by the condensed matrix, b by P^T b;
// returns the diagonal scale s of the constrained rows.
double condense_columns(const DofConstraints& c, SparseMatrix& A, Vector& b);

}  // namespace fracfsi
