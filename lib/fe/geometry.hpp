// Geometry of one cell or facet: the isoparametric P1/Q1 map x(xi) = sum_a X_a N_a(xi) from the
// reference cells of lagrange.hpp, its Jacobian, inverse map, facet normals and measures.
// Physical coordinates have sdim = mesh.dim components (2D meshes: x,y of Mesh::points, z ignored);
// physical points are returned as Eigen::Vector3d with z = 0 in 2D.
// A cell of dimension sdim has a square Jacobian; a facet (dimension sdim-1) a sdim x (sdim-1) one.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "fe/lagrange.hpp"
#include "mesh/mesh.hpp"

namespace fracfsi {

using NodeCoords = NodeMatrix;  // nodes x sdim
using Jacobian = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 3, 3>;  // sdim x cell_dim

// Node coordinates of row `row` of block `b` (a cell or facet block of m): nodes x m.dim.
NodeCoords cell_coordinates(const Mesh& m, const CellBlock& b, Index row);

Eigen::Vector3d map_to_physical(CellType type, const NodeCoords& X, const Eigen::Vector3d& xi);
// J_ik = dx_i/dxi_k = sum_a X_ai dN_a/dxi_k.
Jacobian jacobian(CellType type, const NodeCoords& X, const Eigen::Vector3d& xi);
inline Jacobian jacobian(const NodeCoords& X, const NodeMatrix& dN_ref) { return X.transpose() * dN_ref; }
// Square J: det J (sign = orientation). sdim > cell_dim: sqrt(det(J^T J)) >= 0 (surface/line element).
double jacobian_determinant(const Jacobian& J);
// Square J: J^-1. Otherwise the pseudo-inverse (J^T J)^-1 J^T (cell_dim x sdim).
Jacobian jacobian_inverse(const Jacobian& J);

struct ReferencePoint {
  Eigen::Vector3d xi = Eigen::Vector3d::Zero();
  bool converged = false;
  int iterations = 0;
  double residual = 0;  // |x - x(xi)|: 0 up to rounding for cells; the distance to the surface for facets
};
// Inverse map x -> xi: exact (one step) for simplices, Newton from the reference centroid for Q1
// (Gauss-Newton, i.e. closest point, for facets). Stops when the update is < tol in reference units.
// Points outside the cell are mapped too; test with reference_contains(type, r.xi).
ReferencePoint map_to_reference(CellType type, const NodeCoords& X, const Eigen::Vector3d& x,
                                double tol = 1e-13, int max_iterations = 50);

// Unit normal of a facet (Line in 2D; Triangle/Quadrilateral in 3D) at xi, oriented by the
// right-hand rule of the node order: 2D (t_y, -t_x) with t = dx/dxi; 3D dx/dxi_0 x dx/dxi_1.
// Outward for facets numbered counter-clockwise seen from outside (box.cpp, gmsh boundaries).
Eigen::Vector3d facet_normal(CellType type, const NodeCoords& X, const Eigen::Vector3d& xi);
// The same, flipped if needed to point away from `interior` (e.g. the adjacent cell's centroid).
Eigen::Vector3d outward_normal(CellType type, const NodeCoords& X, const Eigen::Vector3d& xi,
                               const Eigen::Vector3d& interior);

// Length / area / volume of the cell or facet (exact for P1 and Q1).
double element_measure(CellType type, const NodeCoords& X);
// Vertex average (z = 0 in 2D).
Eigen::Vector3d vertex_centroid(const NodeCoords& X);

// Smallest det J over the nodes of a full-dimensional cell; <= 0 means degenerate or inverted
// (for P1 and bilinear Q1 this is the minimum over the cell).
double min_corner_determinant(CellType type, const NodeCoords& X);
// Global ids of the cells (blocks of dimension m.dim) with min_corner_determinant <= 0.
std::vector<Index> inverted_cells(const Mesh& m);

}  // namespace fracfsi
