// SparseAccumulator (the row merge of B and D in lib/transfer/volume_transfer.cpp): blocked adds
// of random "cells" against a dense sum, without and with streaming rows (stream_rows), the
// cells in row order and shuffled (rows then complete out of order and must wait), untouched rows
// empty. Each (row, column) gets at most one value per cell, so every way sums in cell order and
// the results are bitwise equal to the dense reference.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <random>
#include <vector>

#include "transfer/sparse_accumulator.hpp"

using namespace fracfsi;

namespace {

struct Cell {
  std::vector<Index> rows, cols;
  std::vector<double> vals;  // row k, column j at k * cols.size() + j
};

std::vector<Cell> random_cells(Index nrows, Index ncols, int ncells, unsigned seed) {
  std::mt19937 gen(seed);
  std::vector<Index> all_rows(std::size_t(nrows - 5));  // the last 5 rows: in no cell
  for (std::size_t r = 0; r < all_rows.size(); ++r) all_rows[r] = Index(r);
  std::uniform_real_distribution<double> val(-1.0, 1.0);
  std::vector<Cell> cells(static_cast<std::size_t>(ncells));
  for (int c = 0; c < ncells; ++c) {
    Cell& e = cells[std::size_t(c)];
    // nearby rows (a cell's nodes) and nearby columns, as in a mesh; rows distinct, columns distinct
    const Index r0 = Index(gen() % (all_rows.size() - 8)), c0 = Index(gen() % std::size_t(ncols - 40));
    const int nr = 3 + int(gen() % 6), nc = 1 + int(gen() % 30);
    std::vector<Index> rs(16), cs(40);
    for (Index k = 0; k < 16; ++k) rs[std::size_t(k)] = std::min<Index>(r0 + k, Index(all_rows.size()) - 1);
    for (Index k = 0; k < 40; ++k) cs[std::size_t(k)] = c0 + k;
    std::shuffle(cs.begin(), cs.end(), gen);
    rs.erase(std::unique(rs.begin(), rs.end()), rs.end());
    std::shuffle(rs.begin(), rs.end(), gen);
    e.rows.assign(rs.begin(), rs.begin() + std::min<std::size_t>(std::size_t(nr), rs.size()));
    e.cols.assign(cs.begin(), cs.begin() + nc);
    for (std::size_t k = 0; k < e.rows.size() * e.cols.size(); ++k) e.vals.push_back(val(gen));
  }
  return cells;
}

CsrMatrix accumulate(const std::vector<Cell>& cells, Index nrows, Index ncols, bool stream) {
  SparseAccumulator acc(nrows, ncols);
  if (stream) {
    std::vector<int> blocks(std::size_t(nrows), 0);
    for (const Cell& e : cells)
      for (Index r : e.rows) ++blocks[std::size_t(r)];
    acc.stream_rows(blocks);
  }
  for (const Cell& e : cells) {
    acc.block_begin(e.rows.data(), int(e.rows.size()));
    for (std::size_t j = 0; j < e.cols.size(); ++j) {
      double* col = acc.block_column(e.cols[j]);
      for (std::size_t k = 0; k < e.rows.size(); ++k) col[k] += e.vals[k * e.cols.size() + j];
    }
    acc.block_end();
  }
  return acc.finish();
}

Eigen::MatrixXd dense(const std::vector<Cell>& cells, Index nrows, Index ncols) {
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(nrows, ncols);
  for (const Cell& e : cells)
    for (std::size_t k = 0; k < e.rows.size(); ++k)
      for (std::size_t j = 0; j < e.cols.size(); ++j) m(e.rows[k], e.cols[j]) += e.vals[k * e.cols.size() + j];
  return m;
}

void expect_equal(const CsrMatrix& a, const std::vector<Cell>& cells, Index nrows, Index ncols) {
  const Eigen::MatrixXd ref = dense(cells, nrows, ncols);
  ASSERT_EQ(a.rows(), nrows);
  ASSERT_EQ(a.cols(), ncols);
  ASSERT_TRUE(a.isCompressed());
  std::vector<bool> touched(std::size_t(nrows * ncols), false);
  for (const Cell& e : cells)
    for (Index r : e.rows)
      for (Index c : e.cols) touched[std::size_t(r * ncols + c)] = true;
  for (Index r = 0; r < nrows; ++r) {
    Index last = -1, n = 0;
    for (CsrMatrix::InnerIterator it(a, r); it; ++it, ++n) {
      EXPECT_GT(it.col(), last) << "row " << r << ": columns not sorted or repeated";
      last = it.col();
      EXPECT_EQ(it.value(), ref(r, it.col())) << "row " << r << " col " << it.col();
    }
    Index expected = 0;
    for (Index c = 0; c < ncols; ++c) expected += touched[std::size_t(r * ncols + c)];
    EXPECT_EQ(n, expected) << "row " << r;
  }
}

}  // namespace

TEST(SparseAccumulator, BlocksMatchDenseSum) {
  const Index nr = 300, nc = 500;
  const auto cells = random_cells(nr, nc, 400, 1);
  expect_equal(accumulate(cells, nr, nc, false), cells, nr, nc);
}

TEST(SparseAccumulator, StreamedRowsInOrder) {
  const Index nr = 300, nc = 500;
  auto cells = random_cells(nr, nc, 400, 2);
  std::sort(cells.begin(), cells.end(), [](const Cell& a, const Cell& b) {
    return *std::min_element(a.rows.begin(), a.rows.end()) < *std::min_element(b.rows.begin(), b.rows.end());
  });
  const CsrMatrix s = accumulate(cells, nr, nc, true);
  expect_equal(s, cells, nr, nc);
  const CsrMatrix u = accumulate(cells, nr, nc, false);
  ASSERT_EQ(s.nonZeros(), u.nonZeros());
  for (Index k = 0; k < s.nonZeros(); ++k) EXPECT_EQ(s.valuePtr()[k], u.valuePtr()[k]);
}

TEST(SparseAccumulator, StreamedRowsOutOfOrder) {
  const Index nr = 300, nc = 500;
  auto cells = random_cells(nr, nc, 400, 3);
  std::reverse(cells.begin(), cells.end());  // the last rows complete first
  expect_equal(accumulate(cells, nr, nc, true), cells, nr, nc);
  std::shuffle(cells.begin(), cells.end(), std::mt19937(4));
  expect_equal(accumulate(cells, nr, nc, true), cells, nr, nc);
}

TEST(SparseAccumulator, StreamedLargeGrowsCapacity) {
  // many rows: the CSR arrays are reallocated while rows stream out (extrapolated capacity)
  const Index nr = 20000, nc = 20000;
  auto cells = random_cells(nr, nc, 30000, 5);
  std::sort(cells.begin(), cells.end(), [](const Cell& a, const Cell& b) { return a.rows[0] < b.rows[0]; });
  const CsrMatrix s = accumulate(cells, nr, nc, true);
  const CsrMatrix u = accumulate(cells, nr, nc, false);
  ASSERT_EQ(s.nonZeros(), u.nonZeros());
  for (Index r = 0; r <= nr; ++r) ASSERT_EQ(s.outerIndexPtr()[r], u.outerIndexPtr()[r]);
  for (Index k = 0; k < s.nonZeros(); ++k) {
    ASSERT_EQ(s.innerIndexPtr()[k], u.innerIndexPtr()[k]);
    ASSERT_EQ(s.valuePtr()[k], u.valuePtr()[k]);
  }
}
