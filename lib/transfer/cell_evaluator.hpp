// Shape values of one P1/Q1 cell or facet at physical points, for the transfer hot loops:
// affine cells (simplices, parallelograms, parallelepipeds) invert their map once per cell;
// other Q1 cells fall back to Newton (fe/geometry.hpp map_to_reference).
#pragma once

#include <Eigen/Core>

#include "fe/geometry.hpp"
#include "fe/lagrange.hpp"
#include "mesh/mesh.hpp"

namespace fracfsi {

class CellEvaluator {
 public:
  // `X`: node coordinates (nodes x sdim). Facets (cell_dim < sdim) use the closest-point map.
  void reinit(CellType type, const NodeCoords& X);
  CellType type() const { return type_; }
  int num_nodes() const { return nn_; }
  bool affine() const { return affine_; }
  // Reference coordinates of x (the closest point for facets).
  Eigen::Vector3d reference(const Eigen::Vector3d& x) const;
  void values(const Eigen::Vector3d& x, ShapeVector& N) const { shape_values(type_, reference(x), N); }
  // Affine cells: reference(x) = inverse_jacobian() * (x - origin()) (zero outside cdim x sdim).
  const Eigen::Vector3d& origin() const { return x0_; }
  const Eigen::Matrix3d& inverse_jacobian() const { return Jinv_; }

 private:
  CellType type_ = CellType::Triangle;
  int nn_ = 0, sdim_ = 0, cdim_ = 0;
  bool affine_ = false;
  NodeCoords X_;
  Eigen::Vector3d x0_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d Jinv_ = Eigen::Matrix3d::Zero();  // cdim x sdim block used (pseudo-inverse for facets)
};

// Biorthogonal (dual) basis of one cell (Wohlmuth 2000): psi_k = sum_j A_kj phi_j with
// int_E psi_k phi_j = delta_kj int_E phi_j, i.e. A = diag(M 1) M^-1 with the cell mass matrix M
// of the whole cell. Built from the whole cell, it is well defined whatever part of the cell an
// intersection covers (docs/transfer.md).
Eigen::MatrixXd dual_coefficients(CellType type, const NodeCoords& X, int order);

}  // namespace fracfsi
