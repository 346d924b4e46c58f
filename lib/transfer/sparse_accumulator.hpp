// Accumulates (row, col, value) contributions into a CSR matrix with bounded memory: triplets
// are compressed into the running sum whenever the buffer fills (duplicates summed).
#pragma once

#include <Eigen/Sparse>
#include <vector>

#include "io/operator_io.hpp"
#include "mesh/mesh.hpp"

namespace fracfsi {

class SparseAccumulator {
 public:
  SparseAccumulator(Index rows, Index cols, size_t buffer = size_t(1) << 22)
      : sum_(rows, cols), cap_(buffer) {
    buf_.reserve(cap_);
  }
  void add(Index r, Index c, double v) {
    buf_.emplace_back(r, c, v);
    if (buf_.size() >= cap_) flush();
  }
  CsrMatrix finish() {
    flush();
    sum_.makeCompressed();
    return std::move(sum_);
  }

 private:
  void flush() {
    if (buf_.empty()) return;
    CsrMatrix part(sum_.rows(), sum_.cols());
    part.setFromTriplets(buf_.begin(), buf_.end());
    sum_ = sum_.nonZeros() == 0 ? part : CsrMatrix(sum_ + part);
    buf_.clear();
  }
  CsrMatrix sum_;
  std::vector<Eigen::Triplet<double, Index>> buf_;
  size_t cap_;
};

}  // namespace fracfsi
