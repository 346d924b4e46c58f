#include "fe/element_values.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "base/error.hpp"

namespace fracfsi {

ElementValues::ElementValues(const Mesh& mesh, const CellBlock& block, int order)
    : mesh_(&mesh), block_(&block), rule_(rule(block.type, order)), nn_(nodes_per_cell(block.type)) {
  init();
}

ElementValues::ElementValues(const Mesh& mesh, const CellBlock& block, QuadratureRule custom)
    : mesh_(&mesh), block_(&block), rule_(std::move(custom)), nn_(nodes_per_cell(block.type)) {
  if (rule_.points.rows() != rule_.weights.size())
    throw std::invalid_argument("ElementValues: custom rule points and weights differ in size");
  init();
}

void ElementValues::init() {
  const Mesh& mesh = *mesh_;
  const CellBlock& block = *block_;
  const int cd = cell_dim(block.type);
  if (mesh.dim != 2 && mesh.dim != 3) throw std::invalid_argument("ElementValues: mesh.dim must be 2 or 3");
  if (cd == mesh.dim)
    facet_ = false;
  else if (cd == mesh.dim - 1)
    facet_ = true;
  else
    throw std::invalid_argument(std::string("ElementValues: ") + cell_type_name(block.type) +
                                " block in a " + std::to_string(mesh.dim) + "D mesh");
  if (block.conn.cols() != nn_) throw std::invalid_argument("ElementValues: connectivity width mismatch");
  affine_ = is_simplex(block.type);
  const int nq = num_points();
  N_.resize(nq, nn_);
  dNref_.resize(nq);
  ShapeVector N;
  for (int q = 0; q < nq; ++q) {
    const Eigen::Vector3d xi = rule_.points.row(q).transpose();
    fracfsi::shape_values(block.type, xi, N);
    N_.row(q) = N.transpose();
    fracfsi::shape_gradients(block.type, xi, dNref_[q]);
  }
  x_.resize(nq);
  JxW_.resize(nq);
  J_.resize(nq);
  if (facet_)
    n_.resize(nq);
  else
    dN_.resize(nq);
}

void ElementValues::reinit(Index row) {
  row_ = row;
  X_ = cell_coordinates(*mesh_, *block_, row);
  const int nq = num_points();
  const int sdim = mesh_->dim;
  for (int q = 0; q < nq; ++q) {
    x_[q].setZero();
    for (int i = 0; i < sdim; ++i) x_[q][i] = N_.row(q).dot(X_.col(i));
    if (q == 0 || !affine_) J_[q] = fracfsi::jacobian(X_, dNref_[q]);
    else J_[q] = J_[0];
    const double det = jacobian_determinant(J_[q]);
    if (facet_) {
      if (!(det > 0))
        throw InputError("facet " + std::to_string(row) + " of the " + cell_type_name(block_->type) +
                         " block is degenerate");
      const Jacobian& J = J_[q];
      if (sdim == 2) n_[q] << J(1, 0), -J(0, 0), 0;
      else n_[q] = Eigen::Vector3d(J.col(0)).cross(Eigen::Vector3d(J.col(1)));
      n_[q] /= det;
    } else {
      if (!(det > 0))
        throw InputError("element " + std::to_string(row) + " of the " + cell_type_name(block_->type) +
                         " block is degenerate or inverted (det J = " + std::to_string(det) + ")");
      if (q == 0 || !affine_) dN_[q] = dNref_[q] * jacobian_inverse(J_[q]);
      else dN_[q] = dN_[0];
    }
    JxW_[q] = rule_.weights[q] * std::abs(det);
  }
}

double ElementValues::value(const Vector& u, int q, int components, int comp) const {
  double v = 0;
  for (int a = 0; a < nn_; ++a) v += N_(q, a) * u[node(a) * components + comp];
  return v;
}

Eigen::Vector3d ElementValues::gradient(const Vector& u, int q, int components, int comp) const {
  if (facet_) throw std::logic_error("ElementValues::gradient: not available on facets");
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  for (int a = 0; a < nn_; ++a) {
    const double ua = u[node(a) * components + comp];
    for (int i = 0; i < dim(); ++i) g[i] += ua * dN_[q](a, i);
  }
  return g;
}

}  // namespace fracfsi
