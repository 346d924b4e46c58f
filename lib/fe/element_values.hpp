// Quadrature-point data of one cell or facet of a block: physical points, JxW, shape values,
// physical shape gradients (cells) and unit normals (facets). Built once per block, refilled per
// row by reinit(); what element kernels (assembly.hpp) receive.
// A block of dimension mesh.dim is a cell block, of dimension mesh.dim-1 a facet block.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "fe/geometry.hpp"
#include "fe/quadrature.hpp"
#include "la/types.hpp"
#include "mesh/mesh.hpp"

namespace fracfsi {

class ElementValues {
 public:
  ElementValues(const Mesh& mesh, const CellBlock& block, int order);
  // A custom rule on the reference cell (cut-cell quadrature, docs/fluid.md "Cut cells"): points in
  // reference coordinates, weights in reference measure (JxW = weight * |det J|).
  ElementValues(const Mesh& mesh, const CellBlock& block, QuadratureRule custom);

  // Throws InputError if a cell has det J <= 0 (a facet: zero area) at a quadrature point.
  void reinit(Index row);

  const Mesh& mesh() const { return *mesh_; }
  const CellBlock& block() const { return *block_; }
  CellType type() const { return block_->type; }
  int dim() const { return mesh_->dim; }  // spatial dimension
  int num_nodes() const { return nn_; }
  int num_points() const { return static_cast<int>(rule_.size()); }
  bool is_facet() const { return facet_; }
  Index row() const { return row_; }
  Index node(int a) const { return block_->conn(row_, a); }  // global node of local node a
  const NodeCoords& coordinates() const { return X_; }
  const QuadratureRule& quadrature() const { return rule_; }

  const Eigen::Vector3d& point(int q) const { return x_[q]; }  // physical, z = 0 in 2D
  double JxW(int q) const { return JxW_[q]; }                 // weight * |det J| (facets: ds)
  double N(int q, int a) const { return N_(q, a); }
  const Eigen::MatrixXd& shape_values() const { return N_; }  // num_points x num_nodes
  // Physical gradients, num_nodes x dim (row a = grad N_a); cells only.
  const NodeMatrix& grad(int q) const { return dN_[q]; }
  const Jacobian& jacobian(int q) const { return J_[q]; }
  // Unit normal (facet_normal orientation); facets only.
  const Eigen::Vector3d& normal(int q) const { return n_[q]; }

  // FE function u (global, interleaved: dof = node * components + comp) at quadrature point q.
  double value(const Vector& u, int q, int components = 1, int comp = 0) const;
  Eigen::Vector3d gradient(const Vector& u, int q, int components = 1, int comp = 0) const;

 private:
  const Mesh* mesh_;
  const CellBlock* block_;
  QuadratureRule rule_;
  int nn_;
  bool facet_;
  bool affine_;
  Index row_ = -1;
  Eigen::MatrixXd N_;                 // reference = physical shape values
  std::vector<NodeMatrix> dNref_;     // reference gradients per point
  NodeCoords X_;
  std::vector<Eigen::Vector3d> x_;
  std::vector<double> JxW_;
  std::vector<NodeMatrix> dN_;
  std::vector<Jacobian> J_;
  std::vector<Eigen::Vector3d> n_;
  void init();
};

}  // namespace fracfsi
