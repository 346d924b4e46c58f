// Accumulates (row, col, value) contributions into a CSR matrix: one short list of (col, value)
// per row, duplicates summed on the fly (a linear scan: the rows of the transfer operators hold a
// few dozen entries), sorted into CSR once at the end. No triplet buffer, no repeated sparse sums:
// the assembly loop stays in cache (bench/transfer).
#pragma once

#include <Eigen/Sparse>
#include <algorithm>
#include <utility>
#include <vector>

#include "io/operator_io.hpp"
#include "mesh/mesh.hpp"

namespace fracfsi {

class SparseAccumulator {
 public:
  SparseAccumulator(Index rows, Index cols) : rows_(std::size_t(rows)), cols_(cols) {}
  void add(Index r, Index c, double v) {
    auto& row = rows_[std::size_t(r)];
    for (auto& e : row)
      if (e.first == c) {
        e.second += v;
        return;
      }
    row.emplace_back(c, v);
  }
  // Blocked adds for the rows of one cell: block_begin(rows), block_add(k, c, v) for row rows[k],
  // block_end() merges the block into those rows with column marks: per row O(row length + block
  // columns) instead of a scan of the row per entry (bench/transfer: the rows of B hold ~100 entries).
  static constexpr int kMaxBlockRows = 8;
  void block_begin(const Index* rows, int nr) {
    if (bpos_.empty()) bpos_.assign(std::size_t(cols_), -1), rpos_.assign(std::size_t(cols_), -1);
    nr_ = nr;
    std::copy(rows, rows + nr, brows_);
    bcols_.clear();
    bvals_.clear();
  }
  // The block's values of column c (kMaxBlockRows entries, row k at [k]; 0 when new).
  double* block_column(Index c) {
    int& p = bpos_[std::size_t(c)];
    if (p < 0) {
      p = int(bcols_.size());
      bcols_.push_back(c);
      bvals_.resize(bvals_.size() + kMaxBlockRows, 0.0);
    }
    return bvals_.data() + std::size_t(p) * kMaxBlockRows;
  }
  void block_add(int k, Index c, double v) { block_column(c)[k] += v; }
  void block_end() {
    for (Index c : bcols_) bpos_[std::size_t(c)] = -1;
    for (int k = 0; k < nr_; ++k) {
      auto& row = rows_[std::size_t(brows_[k])];
      if (row.empty()) row.reserve(2 * bcols_.size());
      for (std::size_t e = 0; e < row.size(); ++e) rpos_[std::size_t(row[e].first)] = int(e);
      for (std::size_t j = 0; j < bcols_.size(); ++j) {
        const Index c = bcols_[j];
        const double v = bvals_[j * kMaxBlockRows + std::size_t(k)];
        int& p = rpos_[std::size_t(c)];
        if (p >= 0) {
          row[std::size_t(p)].second += v;
        } else {
          p = int(row.size());
          row.emplace_back(c, v);
        }
      }
      for (const auto& e : row) rpos_[std::size_t(e.first)] = -1;
    }
  }
  CsrMatrix finish() {
    std::size_t nnz = 0;
    for (const auto& row : rows_) nnz += row.size();
    CsrMatrix m(Index(rows_.size()), cols_);  // filled in place: no second copy of the arrays
    m.resizeNonZeros(Index(nnz));
    auto* outer = m.outerIndexPtr();
    auto* inner = m.innerIndexPtr();
    double* values = m.valuePtr();
    std::size_t k = 0;
    outer[0] = 0;
    for (std::size_t r = 0; r < rows_.size(); ++r) {
      auto& row = rows_[r];
      std::sort(row.begin(), row.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      for (const auto& [c, v] : row) {
        inner[k] = c;
        values[k++] = v;
      }
      outer[r + 1] = decltype(outer[0])(k);
      std::vector<std::pair<Index, double>>().swap(row);
    }
    return m;
  }

 private:
  std::vector<std::vector<std::pair<Index, double>>> rows_;
  Index cols_;
  // block state: column -> block column / row position marks (-1 = none), the block itself
  std::vector<int> bpos_, rpos_;
  Index brows_[kMaxBlockRows] = {};
  int nr_ = 0;
  std::vector<Index> bcols_;
  std::vector<double> bvals_;  // block column j, row k at j * kMaxBlockRows + k
};

}  // namespace fracfsi
