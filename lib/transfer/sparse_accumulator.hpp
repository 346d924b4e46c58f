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
  CsrMatrix finish() {
    std::vector<std::int64_t> outer(rows_.size() + 1, 0), inner;
    std::vector<double> values;
    std::size_t nnz = 0;
    for (const auto& row : rows_) nnz += row.size();
    inner.reserve(nnz);
    values.reserve(nnz);
    for (std::size_t r = 0; r < rows_.size(); ++r) {
      auto& row = rows_[r];
      std::sort(row.begin(), row.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      for (const auto& [c, v] : row) {
        inner.push_back(std::int64_t(c));
        values.push_back(v);
      }
      outer[r + 1] = std::int64_t(inner.size());
      std::vector<std::pair<Index, double>>().swap(row);
    }
    const Eigen::Map<const CsrMatrix> m(Index(rows_.size()), cols_, std::int64_t(nnz), outer.data(), inner.data(),
                                        values.data());
    return CsrMatrix(m);
  }

 private:
  std::vector<std::vector<std::pair<Index, double>>> rows_;
  Index cols_;
};

}  // namespace fracfsi
