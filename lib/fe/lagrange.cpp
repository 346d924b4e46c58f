#include "fe/lagrange.hpp"

#include <stdexcept>

namespace fracfsi {

void shape_values(CellType type, const Eigen::Vector3d& p, ShapeVector& N) {
  const double x = p[0], y = p[1], z = p[2];
  switch (type) {
    case CellType::Vertex:
      N.resize(1);
      N << 1.0;
      return;
    case CellType::Line:
      N.resize(2);
      N << 1 - x, x;
      return;
    case CellType::Triangle:
      N.resize(3);
      N << 1 - x - y, x, y;
      return;
    case CellType::Tetrahedron:
      N.resize(4);
      N << 1 - x - y - z, x, y, z;
      return;
    case CellType::Quadrilateral:
      N.resize(4);
      N << (1 - x) * (1 - y), x * (1 - y), x * y, (1 - x) * y;
      return;
    case CellType::Hexahedron:
      N.resize(8);
      N << (1 - x) * (1 - y) * (1 - z), x * (1 - y) * (1 - z), x * y * (1 - z), (1 - x) * y * (1 - z),
          (1 - x) * (1 - y) * z, x * (1 - y) * z, x * y * z, (1 - x) * y * z;
      return;
  }
  throw std::invalid_argument("shape_values: unknown cell type");
}

void shape_gradients(CellType type, const Eigen::Vector3d& p, NodeMatrix& G) {
  const double x = p[0], y = p[1], z = p[2];
  switch (type) {
    case CellType::Vertex:
      G.resize(1, 0);
      return;
    case CellType::Line:
      G.resize(2, 1);
      G << -1, 1;
      return;
    case CellType::Triangle:
      G.resize(3, 2);
      G << -1, -1, 1, 0, 0, 1;
      return;
    case CellType::Tetrahedron:
      G.resize(4, 3);
      G << -1, -1, -1, 1, 0, 0, 0, 1, 0, 0, 0, 1;
      return;
    case CellType::Quadrilateral:
      G.resize(4, 2);
      G << -(1 - y), -(1 - x),  //
          (1 - y), -x,          //
          y, x,                 //
          -y, (1 - x);
      return;
    case CellType::Hexahedron:
      G.resize(8, 3);
      G << -(1 - y) * (1 - z), -(1 - x) * (1 - z), -(1 - x) * (1 - y),  //
          (1 - y) * (1 - z), -x * (1 - z), -x * (1 - y),                //
          y * (1 - z), x * (1 - z), -x * y,                             //
          -y * (1 - z), (1 - x) * (1 - z), -(1 - x) * y,                //
          -(1 - y) * z, -(1 - x) * z, (1 - x) * (1 - y),                //
          (1 - y) * z, -x * z, x * (1 - y),                             //
          y * z, x * z, x * y,                                          //
          -y * z, (1 - x) * z, (1 - x) * y;
      return;
  }
  throw std::invalid_argument("shape_gradients: unknown cell type");
}

ShapeVector shape_values(CellType type, const Eigen::Vector3d& xi) {
  ShapeVector N;
  shape_values(type, xi, N);
  return N;
}

NodeMatrix shape_gradients(CellType type, const Eigen::Vector3d& xi) {
  NodeMatrix G;
  shape_gradients(type, xi, G);
  return G;
}

Points reference_nodes(CellType type) {
  Points P = Points::Zero(nodes_per_cell(type), 3);
  switch (type) {
    case CellType::Vertex: break;
    case CellType::Line: P(1, 0) = 1; break;
    case CellType::Triangle: P(1, 0) = 1; P(2, 1) = 1; break;
    case CellType::Tetrahedron: P(1, 0) = 1; P(2, 1) = 1; P(3, 2) = 1; break;
    case CellType::Quadrilateral: P << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0; break;
    case CellType::Hexahedron:
      P << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1;
      break;
  }
  return P;
}

Eigen::Vector3d reference_centroid(CellType type) {
  return reference_nodes(type).colwise().mean().transpose();
}

bool reference_contains(CellType type, const Eigen::Vector3d& p, double tol) {
  const int d = cell_dim(type);
  for (int k = 0; k < d; ++k)
    if (p[k] < -tol) return false;
  if (is_simplex(type)) {
    double s = 0;
    for (int k = 0; k < d; ++k) s += p[k];
    return s <= 1 + tol;
  }
  for (int k = 0; k < d; ++k)
    if (p[k] > 1 + tol) return false;
  return true;
}

bool is_simplex(CellType type) {
  return type == CellType::Vertex || type == CellType::Line || type == CellType::Triangle ||
         type == CellType::Tetrahedron;
}

}  // namespace fracfsi
