// Sparsity pattern of an FE matrix from element connectivity, and scatter of element matrices
// into it. Dofs are interleaved: dof = node * components + comp (local: a * components + comp).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "la/types.hpp"
#include "mesh/mesh.hpp"

namespace fracfsi {

// Some rows of one cell or facet block.
struct ElementSet {
  const CellBlock* block = nullptr;
  std::vector<Index> rows;
};

// Compressed, sorted, column-major pattern (all values 0) of size (num_nodes*components)^2 coupling
// every pair of dofs of nodes that share an element; includes every diagonal entry of used nodes.
// With node_masters (size num_nodes; empty lists for free nodes), node p of an element stands for p
// and its master nodes: the pattern of P^T A P for constraints eliminated element by element
// (DofConstraints::add_condensed_element_matrix).
SparseMatrix sparsity_pattern(Index num_nodes, int components, const std::vector<ElementSet>& sets,
                              const std::vector<std::vector<Index>>* node_masters = nullptr);

// Global dofs of element `row` of `block`, local order a * components + comp.
void element_dofs(const CellBlock& block, Index row, int components, std::vector<Index>& dofs);

// A(dofs[i], dofs[j]) += Ke(i, j). Every entry must be in A's compressed pattern (else std::logic_error).
void add_element_matrix(SparseMatrix& A, const std::vector<Index>& dofs, const Eigen::MatrixXd& Ke);
void add_element_vector(Vector& b, const std::vector<Index>& dofs, const Eigen::VectorXd& Fe);

}  // namespace fracfsi
