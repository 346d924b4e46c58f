// Reference P1 (Line, Triangle, Tetrahedron) and Q1 (Line, Quadrilateral, Hexahedron) Lagrange
// shape functions; node order = gmsh/VTK as in mesh.hpp and box.cpp.
// Reference cells (the same as quadrature.hpp):
//   Line [0,1]:               N = (1-x, x)
//   Triangle, unit simplex:   nodes (0,0),(1,0),(0,1);           N = (1-x-y, x, y)
//   Tetrahedron, unit simplex: nodes (0,0,0),(1,0,0),(0,1,0),(0,0,1)
//   Quadrilateral [0,1]^2:    nodes (0,0),(1,0),(1,1),(0,1)
//   Hexahedron [0,1]^3:       nodes (0,0,0),(1,0,0),(1,1,0),(0,1,0), then the same at z = 1
//   Vertex:                   N = (1)
// Reference points are Eigen::Vector3d with components beyond cell_dim(type) ignored.
#pragma once

#include <Eigen/Core>

#include "mesh/mesh.hpp"

namespace fracfsi {

constexpr int kMaxCellNodes = 8;

// Small matrices with heap-free storage: rows = nodes (<= 8), cols = dimensions (<= 3).
using NodeMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxCellNodes, 3>;
using ShapeVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxCellNodes, 1>;

// N_a(xi), a = 0..nodes_per_cell(type)-1.
void shape_values(CellType type, const Eigen::Vector3d& xi, ShapeVector& N);
// dN_a/dxi_k as an nodes_per_cell(type) x cell_dim(type) matrix (row a = reference gradient of N_a).
void shape_gradients(CellType type, const Eigen::Vector3d& xi, NodeMatrix& dN);

ShapeVector shape_values(CellType type, const Eigen::Vector3d& xi);
NodeMatrix shape_gradients(CellType type, const Eigen::Vector3d& xi);

// Reference coordinates of the nodes: nodes_per_cell(type) x 3.
Points reference_nodes(CellType type);
// Vertex average of the reference cell.
Eigen::Vector3d reference_centroid(CellType type);
// Is xi in the closed reference cell, up to tol?
bool reference_contains(CellType type, const Eigen::Vector3d& xi, double tol = 1e-12);

// True for Line/Triangle/Tetrahedron/Vertex (affine map from the reference cell).
bool is_simplex(CellType type);

}  // namespace fracfsi
