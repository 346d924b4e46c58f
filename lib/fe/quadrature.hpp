// Gauss quadrature on the reference cells (the same cells as lagrange.hpp):
//   Vertex: the point 0, weight 1
//   Line [0,1], Quadrilateral [0,1]^2, Hexahedron [0,1]^3: tensor Gauss-Legendre
//   Triangle {x,y >= 0, x+y <= 1}, Tetrahedron {x,y,z >= 0, x+y+z <= 1}: collapsed (Duffy) tensor
//     Gauss-Jacobi rules, Karniadakis & Sherwin, Spectral/hp Element Methods (2005), Sec. 4.1.1.
// `order` is the polynomial degree integrated exactly: every polynomial of total degree <= order
// (tensor rules also integrate degree <= order in each variable separately). Weights are positive,
// points are interior and the weights sum to the reference measure (1, 1, 1/2, 1, 1/6, 1).
// Simplex rules can be mapped affinely onto any physical simplex (weights times |det J|).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "mesh/mesh.hpp"

namespace fracfsi {

constexpr int kMaxQuadratureOrder = 41;

struct QuadratureRule {
  CellType type = CellType::Line;
  int order = 0;
  Points points;            // n x 3 reference coordinates; components beyond cell_dim(type) are 0
  Eigen::VectorXd weights;  // n
  Index size() const { return weights.size(); }
};

// Rule of degree `order` (0 <= order <= kMaxQuadratureOrder, else std::invalid_argument).
QuadratureRule rule(CellType type, int order);

double reference_measure(CellType type);

// n-point Gauss-Jacobi rule on [0,1] for the weight (1-t)^alpha (alpha = 0: Gauss-Legendre),
// exact for degree 2n-1; Golub-Welsch eigenvalue method (Golub & Welsch, Math. Comp. 23, 1969).
void gauss_jacobi(int n, int alpha, std::vector<double>& points, std::vector<double>& weights);

}  // namespace fracfsi
