#include "fe/sparsity.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace fracfsi {

SparseMatrix sparsity_pattern(Index num_nodes, int components, const std::vector<ElementSet>& sets,
                              const std::vector<std::vector<Index>>* node_masters) {
  if (components < 1) throw std::invalid_argument("sparsity_pattern: components must be >= 1");
  if (node_masters && Index(node_masters->size()) != num_nodes)
    throw std::invalid_argument("sparsity_pattern: node_masters must have one list per node");
  // f(q) for every node q an element's node p stands for: p itself and its masters
  auto for_node = [&](Index p, auto&& f) {
    if (p < 0 || p >= num_nodes) throw std::out_of_range("sparsity_pattern: node id out of range");
    f(p);
    if (node_masters)
      for (Index m : (*node_masters)[size_t(p)]) f(m);
  };
  // node -> elements (CSR), elements numbered consecutively over the sets
  std::vector<Index> count(num_nodes + 1, 0);
  for (const ElementSet& s : sets)
    for (Index r : s.rows)
      for (Index a = 0; a < s.block->conn.cols(); ++a) for_node(s.block->conn(r, a), [&](Index q) { ++count[q + 1]; });
  for (Index p = 0; p < num_nodes; ++p) count[p + 1] += count[p];
  std::vector<std::pair<int, Index>> elems(count[num_nodes]);  // (set, row)
  std::vector<Index> fill(count.begin(), count.end() - 1);
  for (int k = 0; k < static_cast<int>(sets.size()); ++k)
    for (Index r : sets[k].rows)
      for (Index a = 0; a < sets[k].block->conn.cols(); ++a)
        for_node(sets[k].block->conn(r, a), [&](Index q) { elems[fill[q]++] = {k, r}; });

  // neighbours of each node (sorted, unique)
  std::vector<Index> nbr_start(num_nodes + 1, 0), nbr;
  std::vector<Index> tmp;
  for (Index p = 0; p < num_nodes; ++p) {
    tmp.clear();
    for (Index e = count[p]; e < count[p + 1]; ++e) {
      const CellBlock& b = *sets[elems[e].first].block;
      for (Index a = 0; a < b.conn.cols(); ++a) for_node(b.conn(elems[e].second, a), [&](Index q) { tmp.push_back(q); });
    }
    std::sort(tmp.begin(), tmp.end());
    tmp.erase(std::unique(tmp.begin(), tmp.end()), tmp.end());
    nbr.insert(nbr.end(), tmp.begin(), tmp.end());
    nbr_start[p + 1] = static_cast<Index>(nbr.size());
  }

  const Index c = components, n = num_nodes * c;
  const Index nnz = static_cast<Index>(nbr.size()) * c * c;
  if (n > std::numeric_limits<int>::max() || nnz > std::numeric_limits<int>::max())
    throw std::length_error("sparsity_pattern: matrix too large for 32-bit indices");
  SparseMatrix A(n, n);
  A.resizeNonZeros(nnz);
  int* outer = A.outerIndexPtr();
  int* inner = A.innerIndexPtr();
  double* val = A.valuePtr();
  Index k = 0;
  outer[0] = 0;
  for (Index p = 0; p < num_nodes; ++p)
    for (Index cj = 0; cj < c; ++cj) {
      for (Index m = nbr_start[p]; m < nbr_start[p + 1]; ++m)
        for (Index ci = 0; ci < c; ++ci) {
          inner[k] = static_cast<int>(nbr[m] * c + ci);
          val[k] = 0.0;
          ++k;
        }
      outer[p * c + cj + 1] = static_cast<int>(k);
    }
  return A;
}

void element_dofs(const CellBlock& block, Index row, int components, std::vector<Index>& dofs) {
  const Index nn = block.conn.cols();
  dofs.resize(nn * components);
  for (Index a = 0; a < nn; ++a)
    for (int c = 0; c < components; ++c) dofs[a * components + c] = block.conn(row, a) * components + c;
}

void add_element_matrix(SparseMatrix& A, const std::vector<Index>& dofs, const Eigen::MatrixXd& Ke) {
  if (!A.isCompressed()) throw std::logic_error("add_element_matrix: matrix must be compressed");
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  double* val = A.valuePtr();
  const Index n = static_cast<Index>(dofs.size());
  for (Index j = 0; j < n; ++j) {
    const int* begin = inner + outer[dofs[j]];
    const int* end = inner + outer[dofs[j] + 1];
    for (Index i = 0; i < n; ++i) {
      const int* it = std::lower_bound(begin, end, static_cast<int>(dofs[i]));
      if (it == end || *it != dofs[i]) throw std::logic_error("add_element_matrix: entry not in the sparsity pattern");
      val[it - inner] += Ke(i, j);
    }
  }
}

void add_element_vector(Vector& b, const std::vector<Index>& dofs, const Eigen::VectorXd& Fe) {
  for (size_t i = 0; i < dofs.size(); ++i) b[dofs[i]] += Fe[static_cast<Index>(i)];
}

}  // namespace fracfsi
