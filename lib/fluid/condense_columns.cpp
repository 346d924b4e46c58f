#include "fluid/condense_columns.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace fracfsi {

namespace {

// Column-wise sparse accumulator: values by row, the rows touched (in the order first touched).
struct Accumulator {
  std::vector<double> value;
  std::vector<char> mask;
  std::vector<int> rows;
  explicit Accumulator(Index n) : value(size_t(n), 0.0), mask(size_t(n), 0) {}
  // As Eigen's conservative product: the first contribution is assigned, the others added.
  void add(int i, double v) {
    if (!mask[size_t(i)]) mask[size_t(i)] = 1, value[size_t(i)] = v, rows.push_back(i);
    else value[size_t(i)] += v;
  }
  void clear() {
    for (int i : rows) mask[size_t(i)] = 0;
    rows.clear();
  }
};

}  // namespace

double condense_columns(const DofConstraints& c, SparseMatrix& A, Vector& b) {
  if (c.masterless()) return c.condense(A, b, true);  // already in place
  const Index n = A.rows();
  if (A.cols() != n || b.size() != n) throw std::invalid_argument("condense_columns: size mismatch");
  const auto& lines = c.lines();
  std::vector<const DofConstraints::Line*> line(size_t(n), nullptr);
  for (const auto& [d, l] : lines) {
    if (d < 0 || d >= n) throw std::out_of_range("condense_columns: dof " + std::to_string(d) + " out of range");
    line[size_t(d)] = &l;
  }
  // s: the mean |diagonal| of the free rows (as DofConstraints::condense).
  double sum = 0;
  Index count = 0;
  for (int j = 0; j < A.outerSize(); ++j) {
    if (line[size_t(j)]) continue;
    for (SparseMatrix::InnerIterator it(A, j); it; ++it)
      if (it.row() == j && it.value() != 0) sum += std::abs(it.value()), ++count;
  }
  const double s = count > 0 && sum > 0 ? sum / double(count) : 1.0;
  b = c.condense_vector(b);

  // Column j of P (rows ascending): (j, 1) if j is free, and (d, w) for every line d with master j.
  std::vector<Index> pstart(size_t(n) + 1, 0);
  for (Index j = 0; j < n; ++j)
    if (!line[size_t(j)]) ++pstart[size_t(j) + 1];
  for (const auto& [d, l] : lines)
    for (const auto& [m, w] : l.entries) ++pstart[size_t(m) + 1];
  for (Index j = 0; j < n; ++j) pstart[size_t(j) + 1] += pstart[size_t(j)];
  std::vector<std::pair<int, double>> pcol(static_cast<size_t>(pstart[size_t(n)]));
  {
    std::vector<Index> fill(pstart.begin(), pstart.end() - 1);
    for (Index k = 0; k < n; ++k) {  // k ascending: every column's rows come out sorted
      if (!line[size_t(k)]) pcol[size_t(fill[size_t(k)]++)] = {int(k), 1.0};
      else
        for (const auto& [m, w] : line[size_t(k)]->entries) pcol[size_t(fill[size_t(m)]++)] = {int(k), w};
    }
  }

  // Column j of the result: (A P)(:, j) = sum_k A(:, k) P(k, j), then P^T (A P)(:, j) = sum_k (row k
  // of P)^T (A P)(k, j), k ascending in both; pass 0 counts, pass 1 fills.
  Accumulator ap(n), r(n);
  auto column = [&](Index j) {
    ap.clear(), r.clear();
    for (Index e = pstart[size_t(j)]; e < pstart[size_t(j) + 1]; ++e) {
      const auto [k, y] = pcol[size_t(e)];
      for (SparseMatrix::InnerIterator it(A, k); it; ++it) ap.add(int(it.row()), it.value() * y);
    }
    std::sort(ap.rows.begin(), ap.rows.end());
    for (int k : ap.rows) {
      const double y = ap.value[size_t(k)];
      if (!line[size_t(k)]) r.add(k, 1.0 * y);
      else
        for (const auto& [m, w] : line[size_t(k)]->entries) r.add(int(m), w * y);
    }
    if (line[size_t(j)]) r.add(int(j), s);  // + s I_c (row and column j are otherwise empty)
    std::sort(r.rows.begin(), r.rows.end());
  };
  std::vector<int> outer(size_t(n) + 1, 0);
  for (Index j = 0; j < n; ++j) {
    column(j);
    outer[size_t(j) + 1] = outer[size_t(j)] + int(r.rows.size());
    if (Index(outer[size_t(j) + 1]) > std::numeric_limits<int>::max() / 2)
      throw std::length_error("condense_columns: matrix too large for 32-bit indices");
  }
  SparseMatrix R(n, n);
  R.resizeNonZeros(outer[size_t(n)]);
  std::copy(outer.begin(), outer.end(), R.outerIndexPtr());
  for (Index j = 0; j < n; ++j) {
    column(j);
    Index q = outer[size_t(j)];
    for (int i : r.rows) R.innerIndexPtr()[q] = i, R.valuePtr()[q++] = r.value[size_t(i)];
  }
  A.swap(R);
  return s;
}

}  // namespace fracfsi
