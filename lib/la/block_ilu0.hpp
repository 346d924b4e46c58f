// Node-block ILU(0) preconditioner (Saad, Iterative Methods for Sparse Linear Systems, 2nd ed.
// 2003, Sec. 10.3 ILU(0) and Sec. 10.7 block ILU): the dofs of a node (interleaved, dof = node *
// block_size + comp) form a dense block; the block pattern of A is kept (no fill), L is unit lower
// and U upper in block form, the inverses of U's diagonal blocks are stored. A singular pivot
// block (e.g. a dof no element touches) is shifted by its norm times the identity.
//
// It has the preconditioner interface of Eigen's iterative solvers (analyzePattern, factorize,
// compute, solve, info), so Eigen::GMRES<SparseMatrix, BlockIlu0> works; set_block_size() first
// (through solver.preconditioner()).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "la/types.hpp"

namespace fracfsi {

class BlockIlu0 {
 public:
  using Index = Eigen::Index;
  using StorageIndex = int;
  enum { ColsAtCompileTime = Eigen::Dynamic, MaxColsAtCompileTime = Eigen::Dynamic };

  BlockIlu0() = default;
  explicit BlockIlu0(int block_size) : bs_(block_size) {}

  void set_block_size(int block_size) { bs_ = block_size; }
  int block_size() const { return bs_; }

  // Block pattern of A; throws SolverError if the size is not a multiple of the block size.
  BlockIlu0& analyzePattern(const Eigen::Ref<const SparseMatrix>& A);
  // Values of A on the pattern, then the IKJ block elimination.
  BlockIlu0& factorize(const Eigen::Ref<const SparseMatrix>& A);
  BlockIlu0& compute(const Eigen::Ref<const SparseMatrix>& A) { return analyzePattern(A).factorize(A); }

  // z = (LU)^-1 r
  void apply(const Vector& r, Vector& z) const;
  Vector solve(const Vector& r) const {
    Vector z;
    apply(r, z);
    return z;
  }
  Eigen::ComputationInfo info() const { return factorized_ ? Eigen::Success : Eigen::InvalidInput; }
  Index rows() const { return nb_ * bs_; }
  Index cols() const { return nb_ * bs_; }
  int shifted_blocks() const { return shifted_; }

 private:
  Index find(Index bi, Index bj) const;
  void scatter_values(const Eigen::Ref<const SparseMatrix>& A);
  void eliminate_row(Index i, std::vector<Index>& pos);
  void invert_pivot(Index i);

  int bs_ = 1;
  Index nb_ = 0;
  std::vector<Index> ptr_, diag_;  // block rows: ptr_ (CSR), diag_ the diagonal block's position
  std::vector<int> col_;           // block columns, sorted per row
  std::vector<double> val_, inv_;  // row-major bs x bs blocks: L and U in place; D^-1
  int shifted_ = 0;
  bool factorized_ = false;
};

}  // namespace fracfsi
