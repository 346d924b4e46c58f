// Sparse linear-algebra types shared by fe/ and la/.
// SparseMatrix is column-major (Eigen's default, what CHOLMOD/UMFPACK take without conversion)
// with int indices.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace fracfsi {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
using Vector = Eigen::VectorXd;

}  // namespace fracfsi
