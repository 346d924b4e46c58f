#include "transfer/cell_evaluator.hpp"

#include <Eigen/Dense>

#include "fe/quadrature.hpp"

namespace fracfsi {

void CellEvaluator::reinit(CellType type, const NodeCoords& X) {
  type_ = type;
  X_ = X;
  nn_ = nodes_per_cell(type);
  sdim_ = int(X.cols());
  cdim_ = cell_dim(type);
  x0_.setZero();
  x0_.head(sdim_) = X.row(0).transpose();
  // Affine iff the isoparametric map equals its linearisation at node 0 on every node.
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  Jacobian J = jacobian(type, X, c);
  affine_ = is_simplex(type) || type == CellType::Line;
  if (!affine_) {
    const Points ref = reference_nodes(type);
    double h = 0, err = 0;
    for (int a = 0; a < nn_; ++a) {
      Eigen::VectorXd lin = X.row(0).transpose() + J * ref.row(a).head(cdim_).transpose();
      err = std::max(err, (lin - X.row(a).transpose()).norm());
      h = std::max(h, (X.row(a) - X.row(0)).norm());
    }
    affine_ = err <= 1e-13 * h;
  }
  if (affine_) {
    Jacobian Ji = jacobian_inverse(J);  // cdim x sdim
    Jinv_.setZero();
    Jinv_.block(0, 0, cdim_, sdim_) = Ji;
  }
}

Eigen::Vector3d CellEvaluator::reference(const Eigen::Vector3d& x) const {
  if (affine_) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d.head(sdim_) = x.head(sdim_) - x0_.head(sdim_);
    return Jinv_ * d;
  }
  return map_to_reference(type_, X_, x).xi;
}

Eigen::MatrixXd dual_coefficients(CellType type, const NodeCoords& X, int order) {
  const int nn = nodes_per_cell(type);
  const QuadratureRule q = rule(type, order);
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(nn, nn);
  ShapeVector N;
  NodeMatrix dN;
  for (Index p = 0; p < q.size(); ++p) {
    const Eigen::Vector3d xi = q.points.row(p).transpose();
    shape_values(type, xi, N);
    shape_gradients(type, xi, dN);
    const double w = q.weights(p) * std::abs(jacobian_determinant(jacobian(X, dN.topRows(nn))));
    M += w * N.head(nn) * N.head(nn).transpose();
  }
  const Eigen::VectorXd d = M.rowwise().sum();
  return d.asDiagonal() * M.inverse();
}

}  // namespace fracfsi
