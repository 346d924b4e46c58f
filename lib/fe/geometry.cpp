#include "fe/geometry.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <string>

#include "fe/quadrature.hpp"

namespace fracfsi {

namespace {
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, 3, 1>;
}  // namespace

NodeCoords cell_coordinates(const Mesh& m, const CellBlock& b, Index row) {
  const int nn = static_cast<int>(b.conn.cols());
  if (nn > kMaxCellNodes) throw std::invalid_argument("cell_coordinates: too many nodes per cell");
  NodeCoords X(nn, m.dim);
  for (int a = 0; a < nn; ++a) {
    const Index p = b.conn(row, a);
    for (int i = 0; i < m.dim; ++i) X(a, i) = m.points(p, i);
  }
  return X;
}

Eigen::Vector3d map_to_physical(CellType type, const NodeCoords& X, const Eigen::Vector3d& xi) {
  ShapeVector N;
  shape_values(type, xi, N);
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  for (int i = 0; i < X.cols(); ++i) x[i] = N.dot(X.col(i));
  return x;
}

Jacobian jacobian(CellType type, const NodeCoords& X, const Eigen::Vector3d& xi) {
  NodeMatrix dN;
  shape_gradients(type, xi, dN);
  return jacobian(X, dN);
}

double jacobian_determinant(const Jacobian& J) {
  if (J.rows() == J.cols()) {
    switch (J.rows()) {
      case 0: return 1.0;
      case 1: return J(0, 0);
      case 2: return J(0, 0) * J(1, 1) - J(0, 1) * J(1, 0);
      case 3: return Eigen::Matrix3d(J).determinant();
    }
  }
  if (J.cols() == 0) return 1.0;
  if (J.cols() == 1) return J.col(0).norm();
  if (J.cols() == 2 && J.rows() == 3) return Eigen::Vector3d(J.col(0)).cross(Eigen::Vector3d(J.col(1))).norm();
  throw std::invalid_argument("jacobian_determinant: bad Jacobian shape");
}

Jacobian jacobian_inverse(const Jacobian& J) {
  if (J.rows() == J.cols()) {
    switch (J.rows()) {
      case 1: return Jacobian::Constant(1, 1, 1.0 / J(0, 0));
      case 2: return Eigen::Matrix2d(J).inverse();
      case 3: return Eigen::Matrix3d(J).inverse();
    }
    throw std::invalid_argument("jacobian_inverse: bad Jacobian shape");
  }
  const Jacobian JtJ = J.transpose() * J;
  return jacobian_inverse(JtJ) * J.transpose();
}

ReferencePoint map_to_reference(CellType type, const NodeCoords& X, const Eigen::Vector3d& x,
                                double tol, int max_iterations) {
  const int sdim = static_cast<int>(X.cols());
  ReferencePoint r;
  r.xi = reference_centroid(type);
  const bool affine = is_simplex(type);
  for (int it = 0; it < max_iterations; ++it) {
    const Eigen::Vector3d xr = x - map_to_physical(type, X, r.xi);
    SmallVector res(sdim);
    for (int i = 0; i < sdim; ++i) res[i] = xr[i];
    const SmallVector d = jacobian_inverse(jacobian(type, X, r.xi)) * res;
    for (int k = 0; k < d.size(); ++k) r.xi[k] += d[k];
    r.iterations = it + 1;
    if (!d.allFinite()) break;
    if (affine || d.lpNorm<Eigen::Infinity>() < tol) {
      r.converged = true;
      break;
    }
  }
  const Eigen::Vector3d xr = x - map_to_physical(type, X, r.xi);
  double r2 = 0;
  for (int i = 0; i < sdim; ++i) r2 += xr[i] * xr[i];
  r.residual = std::sqrt(r2);
  return r;
}

Eigen::Vector3d facet_normal(CellType type, const NodeCoords& X, const Eigen::Vector3d& xi) {
  const Jacobian J = jacobian(type, X, xi);
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  if (J.rows() == 2 && J.cols() == 1) {
    n << J(1, 0), -J(0, 0), 0;
  } else if (J.rows() == 3 && J.cols() == 2) {
    n = Eigen::Vector3d(J.col(0)).cross(Eigen::Vector3d(J.col(1)));
  } else {
    throw std::invalid_argument(std::string("facet_normal: ") + cell_type_name(type) +
                                " is not a facet in " + std::to_string(J.rows()) + "D");
  }
  const double len = n.norm();
  if (!(len > 0)) throw std::invalid_argument("facet_normal: degenerate facet");
  return n / len;
}

Eigen::Vector3d outward_normal(CellType type, const NodeCoords& X, const Eigen::Vector3d& xi,
                               const Eigen::Vector3d& interior) {
  const Eigen::Vector3d n = facet_normal(type, X, xi);
  return n.dot(map_to_physical(type, X, xi) - interior) >= 0 ? n : Eigen::Vector3d(-n);
}

double element_measure(CellType type, const NodeCoords& X) {
  // det J is constant for P1 and of degree <= 2 per variable for Q1 (abs() is harmless unless inverted)
  const QuadratureRule q = rule(type, 3);
  double m = 0;
  for (Index k = 0; k < q.size(); ++k)
    m += q.weights[k] * std::abs(jacobian_determinant(jacobian(type, X, q.points.row(k).transpose())));
  return m;
}

Eigen::Vector3d vertex_centroid(const NodeCoords& X) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int i = 0; i < X.cols(); ++i) c[i] = X.col(i).mean();
  return c;
}

double min_corner_determinant(CellType type, const NodeCoords& X) {
  if (cell_dim(type) != X.cols())
    throw std::invalid_argument("min_corner_determinant: needs a full-dimensional cell");
  const Points P = reference_nodes(type);
  double dmin = INFINITY;
  const Index ncorner = is_simplex(type) ? 1 : P.rows();  // simplices: det J is constant
  for (Index a = 0; a < ncorner; ++a)
    dmin = std::min(dmin, jacobian_determinant(jacobian(type, X, P.row(a).transpose())));
  return dmin;
}

std::vector<Index> inverted_cells(const Mesh& m) {
  std::vector<Index> bad;
  Index offset = 0;
  for (const CellBlock& b : m.cells) {
    if (cell_dim(b.type) == m.dim)
      for (Index r = 0; r < b.size(); ++r)
        if (!(min_corner_determinant(b.type, cell_coordinates(m, b, r)) > 0)) bad.push_back(offset + r);
    offset += b.size();
  }
  return bad;
}

}  // namespace fracfsi
