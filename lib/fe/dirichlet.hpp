// Dirichlet conditions by symmetric elimination: for prescribed dofs D with values g,
//   b -= A(:, D) g;  A(D, :) = A(:, D) = 0;  A(d, d) = diagonal;  b(D) = diagonal * g,
// so an SPD matrix stays SPD and the solution has x(D) = g exactly.
// Dofs are interleaved as in assembly.hpp: dof = node * components + comp.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "fe/functions.hpp"
#include "la/types.hpp"
#include "mesh/mesh.hpp"

namespace fracfsi {

// Sorted unique mesh nodes on the facets of the named boundaries (InputError if one is unknown).
std::vector<Index> boundary_nodes(const Mesh& mesh, const std::string& boundary);
std::vector<Index> boundary_nodes(const Mesh& mesh, const std::vector<std::string>& boundaries);

// Prescribed dof values; setting a dof again overwrites it.
class DirichletBC {
 public:
  void set(Index dof, double value) { values_[dof] = value; }
  // u_comp = g(x) on the nodes of a boundary (or given nodes), comp < components.
  void add(const Mesh& mesh, const std::string& boundary, const ScalarFunction& g, int components = 1, int comp = 0);
  void add_nodes(const Mesh& mesh, const std::vector<Index>& nodes, const ScalarFunction& g, int components = 1,
                 int comp = 0);
  // All components: u_c = g(x)_c, c < components (<= 3).
  void add_vector(const Mesh& mesh, const std::string& boundary, const VectorFunction& g, int components);

  const std::map<Index, double>& values() const { return values_; }
  std::vector<Index> dofs() const;
  Index size() const { return static_cast<Index>(values_.size()); }
  bool empty() const { return values_.empty(); }

 private:
  std::map<Index, double> values_;
};

// Eliminates the conditions from A x = b in place (A square, compressed or not; a missing diagonal
// entry is inserted). Zeroed entries stay in the pattern.
void apply_dirichlet(SparseMatrix& A, Vector& b, const DirichletBC& bc, double diagonal = 1.0);
// Only the right-hand-side part, with the ORIGINAL (not eliminated) A: for a new b with an already
// eliminated matrix (time stepping, changed boundary values).
void apply_dirichlet_rhs(const SparseMatrix& A_original, Vector& b, const DirichletBC& bc, double diagonal = 1.0);

}  // namespace fracfsi
