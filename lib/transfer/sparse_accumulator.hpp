// Accumulates (row, col, value) contributions into a CSR matrix: one short list of (col, value)
// per row, duplicates summed on the fly (a linear scan: the rows of the transfer operators hold a
// few dozen entries), sorted into CSR row by row. No triplet buffer, no repeated sparse sums: the
// assembly loop stays in cache (bench/transfer). With stream_rows(), each row goes to the CSR
// arrays as soon as its last block is merged and the rows before it are out: only the rows of the
// front are alive (freed row memory is reused; docs/transfer.md, "Assembly loop").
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
  SparseAccumulator(Index rows, Index cols) : rows_(std::size_t(rows)), cols_(cols), out_(rows, cols) {}
  // Streaming: blocks[r] = how many block_begin/block_end calls will name row r. A row is
  // written to CSR once its count reaches 0 and every row before it is written; add() must not
  // touch a written row. Without it, all rows are written by finish().
  void stream_rows(std::vector<int> blocks) {
    blocks_ = std::move(blocks);
    left_ = blocks_;
    for (int b : blocks_) blocks_all_ += std::size_t(b);
    emit_ready();
  }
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
      if (!left_.empty()) --left_[std::size_t(brows_[k])];
    }
    if (!left_.empty()) emit_ready();
  }
  CsrMatrix finish() {
    std::size_t rest = 0;  // the rows still here: their exact size
    for (std::size_t r = next_; r < rows_.size(); ++r) rest += rows_[r].size();
    auto& d = out_.data();
    d.reserve(Index(rest));  // no-op when the capacity suffices
    while (next_ < rows_.size()) emit(next_++);
    CsrMatrix m;
    m.swap(out_);
    return m;
  }

 private:
  // Writes row r (sorted) after the last written row and frees its list.
  void emit(std::size_t r) {
    auto& row = rows_[r];
    std::sort(row.begin(), row.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    auto& d = out_.data();
    const std::size_t s = std::size_t(d.size()), need = s + row.size();
    if (!blocks_.empty()) blocks_out_ += std::size_t(blocks_[r]);
    if (need > std::size_t(d.allocatedSize())) {
      // Streaming: the entries per block of the written rows extrapolated to all blocks, +1/4, at
      // least twice the size. A large array is mapped, not touched: the unused tail costs no memory.
      const double est = blocks_out_ > 0 ? 1.25 * double(need) * double(blocks_all_) / double(blocks_out_) : 0;
      d.reserve(Index(std::max(2 * need, std::size_t(est)) - s));
    }
    d.resize(Index(need));
    auto* inner = d.indexPtr() + s;
    double* values = d.valuePtr() + s;
    for (const auto& [c, v] : row) *inner++ = c, *values++ = v;
    out_.outerIndexPtr()[r + 1] = std::int64_t(need);
    std::vector<std::pair<Index, double>>().swap(row);
  }
  void emit_ready() {
    while (next_ < rows_.size() && left_[next_] <= 0) emit(next_++);
  }

  std::vector<std::vector<std::pair<Index, double>>> rows_;
  Index cols_;
  CsrMatrix out_;                // rows [0, next_) written
  std::size_t next_ = 0;
  // streaming (empty: not streaming): blocks per row, still to come per row, all, of written rows
  std::vector<int> blocks_, left_;
  std::size_t blocks_all_ = 0, blocks_out_ = 0;
  // block state: column -> block column / row position marks (-1 = none), the block itself
  std::vector<int> bpos_, rpos_;
  Index brows_[kMaxBlockRows] = {};
  int nr_ = 0;
  std::vector<Index> bcols_;
  std::vector<double> bvals_;  // block column j, row k at j * kMaxBlockRows + k
};

}  // namespace fracfsi
