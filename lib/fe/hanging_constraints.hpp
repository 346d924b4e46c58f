// Linear dof constraints x_c = sum_k w_k x_{m_k} + g_c, eliminated from any assembled system:
// hanging nodes of locally refined meshes (Mesh::constraints, docs/hdf5-layout.md), Dirichlet
// values (no masters) and slip conditions (masters on the same node) in one set.
//
// With x = P y + g (P: identity on free dofs, the weights in constrained rows, 0 in constrained
// columns), A x = b becomes the condensed system of the same size
//   (P^T A P + s I_c) y = P^T (b - A g),
// whose constrained rows are s * y_c = 0 (s: a diagonal scale, the mean |diagonal| of free rows);
// distribute() then sets x_c from the masters. Chains (a master that is itself constrained) are
// resolved by close(). Dofs are interleaved as in assembly.hpp: dof = node * components + comp.
#pragma once

#include <map>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "la/types.hpp"
#include "mesh/mesh.hpp"

namespace fracfsi {

class DofConstraints {
 public:
  struct Line {
    std::vector<std::pair<Index, double>> entries;  // (master dof, weight)
    double inhomogeneity = 0;
  };

  // Adds x_dof = sum entries + inhomogeneity. Returns false (and changes nothing) if the dof is
  // already constrained and !overwrite.
  bool add_line(Index dof, std::vector<std::pair<Index, double>> entries, double inhomogeneity = 0,
                bool overwrite = false);
  // Mesh::constraints (hanging nodes) for components [first, first + count) of `components` per node.
  void add_mesh_constraints(const Mesh& mesh, int components, int first = 0, int count = -1);

  // Resolves chains so that no master is constrained (InputError on a cycle). Must precede use.
  void close();

  bool empty() const { return lines_.empty(); }
  Index size() const { return static_cast<Index>(lines_.size()); }
  bool is_constrained(Index dof) const { return lines_.count(dof) > 0; }
  const std::map<Index, Line>& lines() const { return lines_; }
  // True when every line has no masters (pure Dirichlet: the cheap path).
  bool masterless() const;

  // Condenses A x = b in place (A square, n = A.rows()). homogeneous = true ignores g (Newton
  // increments). Returns the diagonal scale s used for the constrained rows.
  double condense(SparseMatrix& A, Vector& b, bool homogeneous = false) const;
  // Only the vector part: P^T r (for residual norms consistent with condense).
  Vector condense_vector(const Vector& r) const;
  // x_c = sum w x_m (+ g unless homogeneous) for every constrained dof.
  void distribute(Vector& x, bool homogeneous = false) const;

  // Element-wise condensation for distributed assembly, homogeneous (deal.II's AffineConstraints::
  // distribute_local_to_global): A += P_e^T Ke P_e, plus, for every constrained dof of the element,
  // the mean |diagonal| of Ke over its free dofs on A's diagonal, so that the sum over the elements
  // is P^T A P + S_c with S_c > 0 whatever the partition. A's pattern: sparsity_pattern with
  // node_masters(); a missing entry is std::logic_error.
  void add_condensed_element_matrix(SparseMatrix& A, const std::vector<Index>& dofs, const Eigen::MatrixXd& Ke) const;
  // For each of num_nodes nodes (dof = node * components + comp), the master nodes of its dofs' lines.
  std::vector<std::vector<Index>> node_masters(Index num_nodes, int components) const;

 private:
  std::map<Index, Line> lines_;
  std::vector<char> constrained_;  // flag by dof up to the largest constrained one (close())
  bool closed_ = true;
  void require_closed(const char* who) const;
};

}  // namespace fracfsi
