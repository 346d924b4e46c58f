// Dense 2-norm condition number of the free block of a condensed system (cut_slot_case.hpp).
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "la/types.hpp"
#include "mesh/mesh.hpp"

namespace fracfsi::test {

inline double free_block_condition(const SparseMatrix& A) {
  const Index n = A.rows();
  std::vector<Index> offdiag(size_t(n), 0);
  for (int j = 0; j < A.outerSize(); ++j)
    for (SparseMatrix::InnerIterator it(A, j); it; ++it)
      if (it.row() != j && it.value() != 0) ++offdiag[size_t(it.row())];
  std::vector<Index> keep, pos(size_t(n), -1);
  for (Index i = 0; i < n; ++i)
    if (offdiag[size_t(i)]) pos[size_t(i)] = Index(keep.size()), keep.push_back(i);
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(Index(keep.size()), Index(keep.size()));
  for (int j = 0; j < A.outerSize(); ++j)
    for (SparseMatrix::InnerIterator it(A, j); it; ++it)
      if (pos[size_t(it.row())] >= 0 && pos[size_t(j)] >= 0) D(pos[size_t(it.row())], pos[size_t(j)]) = it.value();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(D);
  const Eigen::VectorXd& sv = svd.singularValues();
  return sv[0] / sv[sv.size() - 1];
}

}  // namespace fracfsi::test
