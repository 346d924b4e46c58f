#include "fe/dirichlet.hpp"

#include <algorithm>
#include <stdexcept>

#include "base/error.hpp"
#include "mesh/lookup.hpp"

namespace fracfsi {

std::vector<Index> boundary_nodes(const Mesh& mesh, const std::string& boundary) {
  return boundary_nodes(mesh, std::vector<std::string>{boundary});
}

std::vector<Index> boundary_nodes(const Mesh& mesh, const std::vector<std::string>& boundaries) {
  std::vector<Index> nodes;
  for (const std::string& name : boundaries) {
    for (Index id : boundary_facets(mesh, name)) {
      const auto [b, r] = mesh.locate_facet(id);
      const Connectivity& c = mesh.facets[b].conn;
      for (Index a = 0; a < c.cols(); ++a) nodes.push_back(c(r, a));
    }
  }
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  return nodes;
}

void DirichletBC::add(const Mesh& mesh, const std::string& boundary, const ScalarFunction& g, int components,
                      int comp) {
  add_nodes(mesh, boundary_nodes(mesh, boundary), g, components, comp);
}

void DirichletBC::add_nodes(const Mesh& mesh, const std::vector<Index>& nodes, const ScalarFunction& g,
                            int components, int comp) {
  if (comp < 0 || comp >= components) throw std::invalid_argument("DirichletBC: comp out of range");
  for (Index p : nodes) {
    Eigen::Vector3d x = mesh.points.row(p).transpose();
    if (mesh.dim == 2) x.z() = 0;
    set(p * components + comp, g(x));
  }
}

void DirichletBC::add_vector(const Mesh& mesh, const std::string& boundary, const VectorFunction& g, int components) {
  if (components < 1 || components > 3) throw std::invalid_argument("DirichletBC: 1..3 components");
  for (Index p : boundary_nodes(mesh, boundary)) {
    Eigen::Vector3d x = mesh.points.row(p).transpose();
    if (mesh.dim == 2) x.z() = 0;
    const Eigen::Vector3d v = g(x);
    for (int c = 0; c < components; ++c) set(p * components + c, v[c]);
  }
}

std::vector<Index> DirichletBC::dofs() const {
  std::vector<Index> d;
  d.reserve(values_.size());
  for (const auto& [k, v] : values_) d.push_back(k);
  return d;
}

namespace {

// fixed[i] = index into g (or -1), g = prescribed values
void flags(Index n, const DirichletBC& bc, std::vector<char>& fixed, Vector& g) {
  fixed.assign(n, 0);
  g = Vector::Zero(n);
  for (const auto& [d, v] : bc.values()) {
    if (d < 0 || d >= n) throw std::out_of_range("apply_dirichlet: dof " + std::to_string(d) + " out of range");
    fixed[d] = 1;
    g[d] = v;
  }
}

}  // namespace

void apply_dirichlet_rhs(const SparseMatrix& A, Vector& b, const DirichletBC& bc, double diagonal) {
  if (A.rows() != A.cols() || b.size() != A.rows()) throw std::invalid_argument("apply_dirichlet: size mismatch");
  std::vector<char> fixed;
  Vector g;
  flags(A.rows(), bc, fixed, g);
  for (int j = 0; j < A.outerSize(); ++j) {
    if (!fixed[j]) continue;
    for (SparseMatrix::InnerIterator it(A, j); it; ++it)
      if (!fixed[it.row()]) b[it.row()] -= it.value() * g[j];
  }
  for (const auto& [d, v] : bc.values()) b[d] = diagonal * v;
}

void apply_dirichlet(SparseMatrix& A, Vector& b, const DirichletBC& bc, double diagonal) {
  apply_dirichlet_rhs(A, b, bc, diagonal);
  std::vector<char> fixed, has_diag(A.rows(), 0);
  Vector g;
  flags(A.rows(), bc, fixed, g);
  for (int j = 0; j < A.outerSize(); ++j)
    for (SparseMatrix::InnerIterator it(A, j); it; ++it) {
      const Index i = it.row();
      if (!fixed[i] && !fixed[j]) continue;
      if (i == j) {
        it.valueRef() = diagonal;
        has_diag[i] = 1;
      } else {
        it.valueRef() = 0.0;
      }
    }
  for (const auto& [d, v] : bc.values())
    if (!has_diag[d]) A.coeffRef(d, d) = diagonal;
  A.makeCompressed();
}

}  // namespace fracfsi
