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

 private:
  std::map<Index, Line> lines_;
  bool closed_ = true;
  void require_closed(const char* who) const;
};

}  // namespace fracfsi
