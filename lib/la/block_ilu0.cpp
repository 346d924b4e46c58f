#include "la/block_ilu0.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>

#include "base/error.hpp"

namespace fracfsi {

namespace {

using BlockMap = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;
using ConstBlockMap = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;

}  // namespace

BlockIlu0& BlockIlu0::analyzePattern(const Eigen::Ref<const SparseMatrix>& A) {
  const int bs = bs_;
  const Index n = A.rows();
  factorized_ = false;
  if (bs < 1 || n % bs)
    throw SolverError("gmres-bilu0: matrix size " + std::to_string(n) + " is not a multiple of " + std::to_string(bs));
  nb_ = n / bs;
  // Block pattern (rows), sorted, with the diagonal block.
  std::vector<std::vector<int>> rows(static_cast<size_t>(nb_));
  for (int j = 0; j < A.outerSize(); ++j)
    for (Eigen::Ref<const SparseMatrix>::InnerIterator it(A, j); it; ++it)
      rows[size_t(it.row() / bs)].push_back(int(j / bs));
  ptr_.assign(size_t(nb_) + 1, 0);
  for (Index i = 0; i < nb_; ++i) {
    auto& r = rows[size_t(i)];
    r.push_back(int(i));
    std::sort(r.begin(), r.end());
    r.erase(std::unique(r.begin(), r.end()), r.end());
    ptr_[size_t(i) + 1] = ptr_[size_t(i)] + Index(r.size());
  }
  col_.resize(size_t(ptr_.back()));
  diag_.resize(size_t(nb_));
  for (Index i = 0; i < nb_; ++i) {
    const auto& r = rows[size_t(i)];
    std::copy(r.begin(), r.end(), col_.begin() + ptr_[size_t(i)]);
    diag_[size_t(i)] = ptr_[size_t(i)] + Index(std::lower_bound(r.begin(), r.end(), int(i)) - r.begin());
    std::vector<int>().swap(rows[size_t(i)]);
  }
  return *this;
}

BlockIlu0& BlockIlu0::factorize(const Eigen::Ref<const SparseMatrix>& A) {
  if (A.rows() != rows() || ptr_.empty())
    throw SolverError("gmres-bilu0: factorize() without analyzePattern() of a matrix of this size");
  scatter_values(A);
  inv_.assign(size_t(nb_) * size_t(bs_) * size_t(bs_), 0.0);
  shifted_ = 0;
  // IKJ block ILU(0) (Saad 2003, Algorithm 10.4 in block form).
  std::vector<Index> pos(static_cast<size_t>(nb_), -1);
  for (Index i = 0; i < nb_; ++i) {
    for (Index p = ptr_[size_t(i)]; p < ptr_[size_t(i) + 1]; ++p) pos[size_t(col_[size_t(p)])] = p;
    eliminate_row(i, pos);
    invert_pivot(i);
    for (Index p = ptr_[size_t(i)]; p < ptr_[size_t(i) + 1]; ++p) pos[size_t(col_[size_t(p)])] = -1;
  }
  factorized_ = true;
  return *this;
}

void BlockIlu0::scatter_values(const Eigen::Ref<const SparseMatrix>& A) {
  const int bs = bs_;
  const size_t b2 = size_t(bs) * size_t(bs);
  val_.assign(size_t(ptr_.back()) * b2, 0.0);
  for (int j = 0; j < A.outerSize(); ++j)
    for (Eigen::Ref<const SparseMatrix>::InnerIterator it(A, j); it; ++it) {
      const Index k = find(it.row() / bs, j / bs);
      if (k >= ptr_[size_t(it.row() / bs) + 1] || col_[size_t(k)] != j / bs)
        throw SolverError("gmres-bilu0: the matrix has an entry outside the analysed pattern");
      val_[size_t(k) * b2 + size_t(it.row() % bs) * size_t(bs) + size_t(j % bs)] += it.value();
    }
}

// Row i of the elimination: A_ik <- A_ik D_k^-1 for the blocks left of the diagonal, and
// A_ij -= A_ik U_kj on the pattern of row i (pos: column -> position in row i, or -1).
void BlockIlu0::eliminate_row(Index i, std::vector<Index>& pos) {
  const int bs = bs_;
  const size_t b2 = size_t(bs) * size_t(bs);
  Eigen::MatrixXd L(bs, bs);
  for (Index p = ptr_[size_t(i)]; p < diag_[size_t(i)]; ++p) {
    const Index k = col_[size_t(p)];
    BlockMap Aik(&val_[size_t(p) * b2], bs, bs);
    L = Aik * ConstBlockMap(&inv_[size_t(k) * b2], bs, bs);
    Aik = L;
    for (Index q = diag_[size_t(k)] + 1; q < ptr_[size_t(k) + 1]; ++q) {
      const Index pj = pos[size_t(col_[size_t(q)])];
      if (pj < 0) continue;
      BlockMap(&val_[size_t(pj) * b2], bs, bs).noalias() -= L * ConstBlockMap(&val_[size_t(q) * b2], bs, bs);
    }
  }
}

void BlockIlu0::invert_pivot(Index i) {
  const int bs = bs_;
  const size_t b2 = size_t(bs) * size_t(bs);
  Eigen::MatrixXd Dii = ConstBlockMap(&val_[size_t(diag_[size_t(i)]) * b2], bs, bs);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(Dii);
  if (!lu.isInvertible() || !std::isfinite(Dii.norm())) {
    // Zero pivot block (e.g. a pressure dof no element touches): shift it.
    const double s = std::max(Dii.norm(), 1e-300);
    Dii += s * Eigen::MatrixXd::Identity(bs, bs);
    lu.compute(Dii);
    ++shifted_;
  }
  BlockMap(&inv_[size_t(i) * b2], bs, bs) = lu.inverse();
}

void BlockIlu0::apply(const Vector& r, Vector& z) const {
  const int bs = bs_;
  const size_t b2 = size_t(bs) * size_t(bs);
  z = r;
  Eigen::VectorXd acc(bs);
  for (Index i = 0; i < nb_; ++i) {  // L y = r (unit lower)
    acc = z.segment(i * bs, bs);
    for (Index p = ptr_[size_t(i)]; p < diag_[size_t(i)]; ++p)
      acc.noalias() -= ConstBlockMap(&val_[size_t(p) * b2], bs, bs) * z.segment(Index(col_[size_t(p)]) * bs, bs);
    z.segment(i * bs, bs) = acc;
  }
  for (Index i = nb_ - 1; i >= 0; --i) {  // U z = y
    acc = z.segment(i * bs, bs);
    for (Index p = diag_[size_t(i)] + 1; p < ptr_[size_t(i) + 1]; ++p)
      acc.noalias() -= ConstBlockMap(&val_[size_t(p) * b2], bs, bs) * z.segment(Index(col_[size_t(p)]) * bs, bs);
    z.segment(i * bs, bs) = ConstBlockMap(&inv_[size_t(i) * b2], bs, bs) * acc;
  }
}

BlockIlu0::Index BlockIlu0::find(Index bi, Index bj) const {
  const auto b = col_.begin() + ptr_[size_t(bi)], e = col_.begin() + ptr_[size_t(bi) + 1];
  return Index(std::lower_bound(b, e, int(bj)) - col_.begin());
}

}  // namespace fracfsi
